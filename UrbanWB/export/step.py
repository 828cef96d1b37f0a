"""STEP AP214 with names and colours, through OCC's XCAF writer (the OCP wheel): one named
product per building (its source id), an assembly of named parts at level 3 and for
buildings with parts, colours on solids and faces. FreeCAD 0.20's headless Import.export
writes no colours (fixed upstream only in FreeCAD PR #10895), hence OCP. Millimetres.

IGES and BREP come from FreeCAD's Part; `nurbs=True` converts every shape with toNurbs()
first, for tools that want B-spline surfaces only."""

import io
import os
import re
import tempfile

import FreeCAD  # noqa: F401  (before Part)
import Part

from ..cad.known import planar_by_note
from ..cad.solids import is_planar
from .step_congruent import (  # noqa: F401  (here since before they had a module of their own)
    congruent_copies,
    congruent_instances,
)
from .step_direct import DirectStepWriter, NotPlain, _x2
from .step_geometry import renumbered, share_geometry_in_file
from .step_plan import StepPlan


def _nurbs(shape, nurbs):
    return shape.toNurbs() if nurbs else shape


def occ_shape(shape, instances=False):
    """The FreeCAD shape as an OCP TopoDS_Shape (through a BREP string: two OCC builds).
    instances=True: a compound keeps its children's shared geometry (the location goes
    down onto each child instead of into a copy)."""
    from OCP.BRep import BRep_Builder
    from OCP.BRepTools import BRepTools
    from OCP.TopoDS import TopoDS_Shape

    out = TopoDS_Shape()
    BRepTools.Read_s(out, io.BytesIO(shape.exportBrepToString().encode()), BRep_Builder())
    loc = out.Location()
    if loc.IsIdentity():
        return out
    if instances:
        from OCP.TopLoc import TopLoc_Location
        from OCP.TopoDS import TopoDS_Compound, TopoDS_Iterator

        comp, builder = TopoDS_Compound(), BRep_Builder()
        builder.MakeCompound(comp)
        it = TopoDS_Iterator(out.Located(TopLoc_Location()))
        while it.More():
            builder.Add(comp, it.Value().Moved(loc))
            it.Next()
        return comp
    # XCAF turns a located shape into an instance, and its colour into a per-context style
    # that readers drop: bake the location into the geometry
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
    from OCP.TopLoc import TopLoc_Location

    return BRepBuilderAPI_Transform(
        out.Located(TopLoc_Location()), loc.Transformation(), True
    ).Shape()


def _faces(occ):
    """Faces in FreeCAD's order (TopExp::MapShapes, as TopoShape.Faces: explorer order,
    each face once)."""
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer

    out, seen = [], {}
    exp = TopExp_Explorer(occ, TopAbs_FACE)
    while exp.More():
        f = exp.Current()
        same = seen.setdefault(hash(f), [])
        if not any(f.IsSame(g) for g in same):
            same.append(f)
            out.append(f)
        exp.Next()
    return out


class StepWriter(StepPlan):
    """The model through OCC's XCAF document: labels, names and colours, written by
    STEPCAFControl_Writer (then step_geometry's text pass shares what it repeats)."""

    def __init__(self):
        from OCP.TCollection import TCollection_ExtendedString
        from OCP.TDocStd import TDocStd_Document
        from OCP.XCAFApp import XCAFApp_Application
        from OCP.XCAFDoc import XCAFDoc_DocumentTool

        self.doc = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
        XCAFApp_Application.GetApplication_s().InitDocument(self.doc)
        self.shapes = XCAFDoc_DocumentTool.ShapeTool_s(self.doc.Main())
        self.colours = XCAFDoc_DocumentTool.ColorTool_s(self.doc.Main())
        super().__init__()

    def _note_surfaces(self, shape):
        if not self.curved and not self.planar:
            self.curved = not _planar(shape)

    def _name(self, label, text):
        from OCP.TCollection import TCollection_ExtendedString
        from OCP.TDataStd import TDataStd_Name

        # isMultiByte: the str is UTF-8, not one byte a character (which wrote 日 as 3 letters)
        TDataStd_Name.Set_s(label, TCollection_ExtendedString(text, True))

    def _colour(self, label, rgb, surface=True):
        from OCP.Quantity import Quantity_Color, Quantity_TypeOfColor
        from OCP.XCAFDoc import XCAFDoc_ColorType

        c = Quantity_Color(
            float(rgb[0]), float(rgb[1]), float(rgb[2]), Quantity_TypeOfColor.Quantity_TOC_sRGB
        )  # the file keeps our numbers
        self.colours.SetColor(
            label,
            c,
            XCAFDoc_ColorType.XCAFDoc_ColorSurf if surface else XCAFDoc_ColorType.XCAFDoc_ColorGen,
        )

    def _simple(self, shape, name, rgbs):
        """A simple shape label, coloured face by face (one colour: the whole shape)."""
        self._note_surfaces(shape)
        occ = occ_shape(shape)
        label = self.shapes.AddShape(occ, False)
        self._name(label, name)
        if len(set(rgbs)) <= 1:
            if rgbs:
                self._colour(label, rgbs[0])
            return label
        main = max(set(rgbs), key=rgbs.count)
        self._colour(label, main)
        for face, rgb in zip(_faces(occ), rgbs):
            if rgb != main:
                sub = self.shapes.AddSubShape(label, face)
                if not sub.IsNull():
                    self._colour(sub, rgb)
        return label

    def _instanced(self, pairs, name, rgb):
        """A part given as placed copies of prototypes (congruent_copies: a building's
        window panes or frames, one prototype a window size; the walls of repeating
        storeys), as an assembly: a prototype placed more than once in this model, here or
        in another building, is one B-rep with a placement a copy; the solids that occur
        once are one more part of the assembly (an instance of each would cost a product
        and a placement for nothing). Colour goes on the prototypes."""
        from OCP.BRep import BRep_Builder
        from OCP.TopLoc import TopLoc_Location
        from OCP.TopoDS import TopoDS_Compound, TopoDS_Iterator

        shape = Part.Compound([s for s, _ in pairs])
        self._note_surfaces(shape)
        occ = occ_shape(shape, instances=True)  # named: the iterator does not keep it alive
        children, it = [], TopoDS_Iterator(occ)
        while it.More():
            children.append(it.Value())
            it.Next()
        label = self.shapes.NewShape()
        self._name(label, name)
        once, builder = TopoDS_Compound(), BRep_Builder()
        builder.MakeCompound(once)
        singles = 0
        for (_, proto), child in zip(pairs, children):
            entry = self.entries[id(proto)]
            if entry.uses == 1:
                builder.Add(once, child)
                singles += 1
                continue
            if entry.label is None:  # the prototype's geometry, where it is not moved
                entry.label = self.shapes.AddShape(child.Located(TopLoc_Location()), False)
                # named as the part it is in (the text pass takes it for a copy by that),
                # or as the kind of part where buildings share it
                self._name(entry.label, name if len(entry.owners) == 1 else entry.kind)
                self._colour(entry.label, rgb)
            self.shapes.AddComponent(label, entry.label, child.Location())
        if singles:
            part = self.shapes.AddShape(once, False)
            self._name(part, name)
            self._colour(part, rgb)
            self.shapes.AddComponent(label, part, TopLoc_Location())
        return label

    def _assembly(self, name, children):
        from OCP.TopLoc import TopLoc_Location

        label = self.shapes.NewShape()
        self._name(label, name)
        for child in children:
            self.shapes.AddComponent(label, child(), TopLoc_Location())
        return label

    def write(self, path):
        from OCP.IFSelect import IFSelect_ReturnStatus
        from OCP.Interface import Interface_Static
        from OCP.STEPCAFControl import STEPCAFControl_Writer
        from OCP.STEPControl import STEPControl_Controller, STEPControl_StepModelType

        for made in self.roots:
            made()
        self.roots = []
        self.shapes.UpdateAssemblies()
        # the STEP statics exist only once the controller has defined them: before that
        # every SetXVal below fails, silently (and the p-curves were always written)
        STEPControl_Controller.Init_s()
        Interface_Static.SetCVal_s("write.step.schema", "AP214IS")
        Interface_Static.SetCVal_s("write.step.unit", "MM")
        # p-curves (each edge again in its faces' parameters) double a planar model's
        # entities; readers rebuild them exactly on planes. Kept where a face is curved.
        Interface_Static.SetIVal_s("write.surfacecurve.mode", 1 if self.curved else 0)
        w = STEPCAFControl_Writer()
        w.SetColorMode(True)
        w.SetNameMode(True)
        if not w.Transfer(self.doc, STEPControl_StepModelType.STEPControl_AsIs):
            raise RuntimeError("STEP transfer failed")
        if w.Write(path) != IFSelect_ReturnStatus.IFSelect_RetDone:
            raise RuntimeError(f"could not write {path}")
        encode_non_ascii(path)
        return path


def encode_non_ascii(path):
    """OCC writes a name's UTF-8 bytes as they are; STEP files are ASCII with \\X2\\ for the
    rest (a Japanese or Cyrillic building name came out as mojibake in other readers)."""
    with open(path, "rb") as f:
        data = f.read()
    if data.isascii():
        return
    text = re.sub(r"[^\x00-\x7f]+", _x2, data.decode("utf-8", errors="replace"))
    with open(path, "w", encoding="ascii", newline="") as f:
        f.write(text)


def _built(objects):
    objs = [o for o in objects if not o.Shape.isNull()]
    if not objs:
        raise ValueError("nothing to export: no built buildings")
    return objs


# buildings per STEP model: OCC holds a whole model in memory, so go in parts; buildings alike
# share prototypes within a model, so not too small (100 level-3 buildings' faces: 14,750 in
# one model a building, 11,735 in models of 20, 11,075 of 50, 10,817 of 100, which wrote 20 %
# slower)
CHUNK = 50


def _renumber(text, offset):
    """STEP entity references #n -> #(n + offset), outside quoted strings."""
    return renumbered(text, lambda n: n + offset)


def _last_id(body):
    """The highest entity number of a chunk: OCC numbers its entities 1..N in file order."""
    line = body[body.rfind("\n#") + 1 :] if "\n#" in body else body
    m = re.match(r"#(\d+)\s*=", line)
    return int(m.group(1)) if m else 0


def _data(text):
    """(header, data section body) of a STEP file written by OCC."""
    head, rest = text.split("\nDATA;\n", 1)
    body = rest.rsplit("\nENDSEC;", 1)[0]
    return head, body


def _planar(shape):
    return is_planar(shape, planar_by_note)


def step_order(objects):
    """(built buildings in the file's order, ids of the planar ones): those with curved
    faces together, so that the planar buildings' chunks go without p-curves
    (StepWriter.curved). The curved ones come first: they are the slow chunks, and the
    chunks at the back are the ones two processes share at the end (step_share)."""
    objs = _built(objects)
    flat = [_planar(o.Shape) for o in objs]
    planar = set(id(o) for o, f in zip(objs, flat) if f)
    return [o for o, f in zip(objs, flat) if not f] + [o for o, f in zip(objs, flat) if f], planar


def chunk_ranges(order, chunk=CHUNK):
    """(start, end) of each STEP model in step_order's list: `chunk` buildings each, and
    never a curved building with planar ones, whose model would then keep its p-curves
    (a third of a planar model's bytes)."""
    objs, planar = order
    curved = sum(id(o) not in planar for o in objs)
    return [
        (i, min(i + chunk, end))
        for start, end in ((0, curved), (curved, len(objs)))
        for i in range(start, end, chunk)
    ]


# why planar chunks went through OCC after all (NotPlain's message -> count): read by tests
# and the bench; a planar building the direct writer cannot write is a bug to look at
FELL_BACK = {}


def write_chunk(objs, planar, nurbs, path, progress=None):
    """One STEP model of a few buildings: written as text where every building is planar
    (step_direct), else through its own XCAF document and the text pass."""
    if not nurbs and all(id(o) in planar for o in objs):
        try:
            w = DirectStepWriter()
            for obj in objs:
                w.add(obj, nurbs, True)
            w.write(path)
        except NotPlain as e:
            FELL_BACK[str(e)] = FELL_BACK.get(str(e), 0) + 1
        else:
            if progress:
                progress(len(objs))
            return path
    w = StepWriter()
    for obj in objs:
        w.add(obj, nurbs, id(obj) in planar)
        if progress:
            progress(1)
    w.write(path)
    share_geometry_in_file(path)
    return path


class _Joined:
    """The one file the chunk models are joined into: the first one's header, then each
    one's entities, numbers shifted past those before."""

    def __init__(self, out):
        self.out, self.offset, self.first = out, 0, True

    def append(self, part):
        with open(part, encoding="utf-8", errors="replace") as fh:
            head, body = _data(fh.read())
        if self.first:
            self.out.write(head + "\nDATA;\n")
            self.first = False
        body = _renumber(body, self.offset) if self.offset else body
        self.out.write(body.rstrip("\n") + "\n")
        self.offset = max(self.offset, _last_id(body))

    def close(self):
        self.out.write("ENDSEC;\nEND-ISO-10303-21;\n")


def export_step(objects, path, nurbs=False, progress=None, chunk=CHUNK, order=None, share=None):
    """STEP AP214 of Building objects, one named, coloured product per building. Written in
    chunks of `chunk` buildings, each through its own XCAF document and STEP model, and
    joined into one file (entity numbers shifted), so memory stays bounded. The buildings
    with curved faces come first, then the planar ones.

    order: step_order(objects), when worked out already. share (a ChunkShare made before
    the fork): another process takes chunks from the back (help_step) while this one takes
    them from the front, and this one joins theirs after its own."""
    order = order or step_order(objects)
    objs, planar = order
    ranges = chunk_ranges(order, chunk)
    mine = iter(share.front, None) if share is not None else range(len(ranges))
    with open(path, "w", encoding="utf-8") as out, tempfile.TemporaryDirectory() as tmp:
        joined = _Joined(out)
        for i in mine:
            joined.append(
                write_chunk(
                    objs[slice(*ranges[i])],
                    planar,
                    nurbs,
                    os.path.join(tmp, "part.step"),
                    progress,
                )
            )
        for part in share.helped() if share is not None else ():
            joined.append(part)
        joined.close()
    return path


def help_step(order, nurbs, share, chunk=CHUNK):
    """The other side of export_step(share=...): chunks from the back, each to the file the
    share names for it, until the two meet. Returns how many it wrote."""
    objs, planar = order
    ranges = chunk_ranges(order, chunk)
    done = 0
    while (j := share.back()) is not None:
        path = share.part(j)
        try:
            write_chunk(objs[slice(*ranges[j])], planar, nurbs, path + ".tmp")
            os.replace(path + ".tmp", path)
        except Exception as e:
            share.fail(j, f"{type(e).__name__}: {e}")
            raise
        done += 1
    return done


def export_iges(objects, path, nurbs=False):
    """IGES of the buildings' solids (one compound; IGES keeps no product names)."""
    shape = Part.makeCompound([_nurbs(o.Shape, nurbs) for o in _built(objects)])
    shape.exportIges(path)
    return path


def export_brep(objects, path, nurbs=False):
    """OCC BREP of the buildings' solids (one compound, in the objects' order)."""
    shape = Part.makeCompound([_nurbs(o.Shape, nurbs) for o in _built(objects)])
    shape.exportBrep(path)
    return path


def write_step(job):
    """formats.FORMATS' STEP writer: an ExportJob's buildings (export/job.py)."""
    return export_step(job.buildings, job.path, nurbs=job.nurbs, progress=job.progress)


def write_iges(job):
    return export_iges(job.buildings, job.path, nurbs=job.nurbs)


def write_brep(job):
    return export_brep(job.buildings, job.path, nurbs=job.nurbs)
