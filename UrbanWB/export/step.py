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

from ..cad.solids import is_planar as _planar
from ..objects.colours import face_colours, part_colours
from .step_geometry import CONGRUENT, INSTANCED, renumbered, share_geometry_in_file


def _revolved(shape):
    return any(f.Surface.__class__.__name__ == "SurfaceOfRevolution" for f in shape.Faces)


def _nurbs(shape, nurbs):
    return shape.toNurbs() if nurbs else shape


def _for_step(shape, nurbs):
    """The shape as STEP gets it. Revolved faces trimmed by a drum's walls (domes, onions)
    come back from STEP as unorientable shells (OCC 7.6 and 7.8 alike), so solids with them
    go as exact rational B-splines instead."""
    return shape.toNurbs() if nurbs or _revolved(shape) else shape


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


def _frames(solid, tol):
    """Candidate canonical frames of a planar solid: for each of its longest horizontal
    edges, both ways, the rotation about z that lays the edge along +x. Each is (angle,
    vertices turned by it, less their lowest corner, sorted)."""
    import math

    edges = [
        (e.Length, e.Vertexes[0].Point, e.Vertexes[-1].Point)
        for e in solid.Edges
        if len(e.Vertexes) == 2 and abs(e.Vertexes[0].Point.z - e.Vertexes[-1].Point.z) <= tol
    ]
    if not edges:
        return []
    longest = max(length for length, _, _ in edges)
    pts = [v.Point for v in solid.Vertexes]
    out, seen = [], set()
    for length, a, b in edges:
        if length < longest - tol:
            continue
        for d in (b - a, a - b):
            angle = math.atan2(d.y, d.x)
            key = round(angle, 9)
            if key in seen:
                continue
            seen.add(key)
            c, s = math.cos(-angle), math.sin(-angle)
            turned = [(c * p.x - s * p.y, s * p.x + c * p.y, p.z) for p in pts]
            low = [min(t[i] for t in turned) for i in range(3)]
            rel = sorted(
                (
                    (round(x - low[0], 3), round(y - low[1], 3), round(z - low[2], 3)),
                    (x - low[0], y - low[1], z - low[2]),
                )
                for x, y, z in turned
            )
            out.append((angle, low, rel))
        if len(out) >= 8:  # a regular polygon's many equal edges: enough to find a match
            break
    return out


def _same_points(a, b, tol):
    return len(a) == len(b) and all(
        p[0] == q[0] and max(abs(u - v) for u, v in zip(p[1], q[1])) <= tol for p, q in zip(a, b)
    )


def _placement(angle, low):
    """The motion that takes a canonical solid back to where its frame came from: the
    lowest corner back, then the rotation by `angle` about z."""
    import math

    rot = FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), math.degrees(angle))
    return FreeCAD.Placement(rot.multVec(FreeCAD.Vector(*low)), rot)


RECENT = 8  # solids congruent_instances asks a new one to be a copy of (isPartner)


def congruent_copies(solids, groups=None, tol=1e-4, compare=True):
    """[(solid, prototype)]: each of `solids` as a placed copy of a prototype, sharing its
    geometry (the prototype is the solid itself where it is the first of its kind). Two
    solids are the same when their counts, volume, height and face areas agree and their
    vertices, laid in a frame along one of their longest horizontal edges, agree within
    `tol` mm, up to a translation and a turn about the vertical (a wall piece repeats on
    every storey, on the opposite facade, all round a round tower, and in the next
    building); mirror images are not the same. Planar solids only (vertices say it all):
    compare=False takes only solids that share a recent one's geometry as copies.

    groups: {key: [(prototype, frame)]}, kept by the caller across calls to find copies in
    other buildings (one STEP model's); a new prototype is added to it."""
    groups = {} if groups is None else groups
    out = []
    recent = []  # (solid, its prototype, the matrix that places the prototype): the last few
    for s in solids:
        # a copy of a recent solid (the storeys of a wall, the slabs: one solid moved up,
        # the same geometry) is that one moved: no integrals and no vertex frames
        twin = next(
            (r for r in recent if s.isPartner(r[0]) and s.Orientation == r[0].Orientation), None
        )
        if twin is not None:
            given, proto, placed = twin
            if given is proto:
                out.append((s, proto))
            else:
                moved = s.Placement.toMatrix() * given.Placement.toMatrix().inverse()
                out.append((proto.transformed(moved * placed), proto))
            continue
        if not compare:
            out.append((s, s))
            recent = [(s, s, None)] + recent[: RECENT - 1]
            continue
        key = (
            len(s.Faces),
            len(s.Edges),
            round(s.Volume, 1),
            round(s.BoundBox.ZLength, 3),
            tuple(sorted(round(f.Area, 1) for f in s.Faces)),
        )
        frames = None
        for proto, pframe in groups.get(key, ()):
            frames = _frames(s, tol) if frames is None else frames
            match = next((f for f in frames if _same_points(f[2], pframe[2], tol)), None)
            if match is not None:
                # s = (its frame)^-1 . (proto's frame) . proto
                there = _placement(match[0], match[1])
                back = _placement(pframe[0], pframe[1]).inverse()
                placed = there.multiply(back).toMatrix()
                out.append((proto.transformed(placed), proto))
                recent = [(s, proto, placed)] + recent[: RECENT - 1]
                break
        else:
            frames = _frames(s, tol) if frames is None else frames
            if frames:
                groups.setdefault(key, []).append((s, frames[0]))
            out.append((s, s))
            recent = [(s, s, None)] + recent[: RECENT - 1]
    return out


def congruent_instances(shape, tol=1e-4):
    """`shape`'s solids as placed copies of as few prototypes as there are different
    solids (congruent_copies), as a compound whose copies share their prototype's
    geometry; None if no two solids are the same."""
    pairs = congruent_copies(shape.Solids, tol=tol)
    if len({id(p) for _, p in pairs}) == len(pairs):
        return None
    return Part.Compound([s for s, _ in pairs])


class _Prototype:
    """A solid others in the model are placed copies of: how often it is placed, by which
    parts, and its label once made."""

    def __init__(self, solid, kind):
        self.solid, self.kind = solid, kind  # the solid kept: ids stay unique while it lives
        self.uses, self.owners, self.label = 0, set(), None


class StepWriter:
    def __init__(self, name="City"):
        from OCP.TCollection import TCollection_ExtendedString
        from OCP.TDocStd import TDocStd_Document
        from OCP.XCAFApp import XCAFApp_Application
        from OCP.XCAFDoc import XCAFDoc_DocumentTool

        self.doc = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
        XCAFApp_Application.GetApplication_s().InitDocument(self.doc)
        self.shapes = XCAFDoc_DocumentTool.ShapeTool_s(self.doc.Main())
        self.colours = XCAFDoc_DocumentTool.ColorTool_s(self.doc.Main())
        self.curved = False  # any face not planar: then the file keeps its p-curves
        self.planar = False  # the building being added is known to be planar
        self.groups = {}  # (kind of part, colour) -> congruent_copies' prototypes
        self.entries = {}  # id(prototype solid) -> _Prototype
        self.roots = []  # what makes each building's label, in the order added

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

    def _copies(self, sub, kind, label, rgb, compare):
        """The part's solids as congruent_copies against this model's prototypes of that
        kind and colour, each use counted (a prototype's label is made once the whole
        model's uses are known: write)."""
        pairs = congruent_copies(
            sub.Solids, self.groups.setdefault((kind, rgb), {}), compare=compare
        )
        for _, proto in pairs:
            entry = self.entries.get(id(proto))
            if entry is None:
                entry = self.entries[id(proto)] = _Prototype(proto, kind)
            entry.uses += 1
            entry.owners.add(label)
        return pairs

    def _assembly(self, name, children):
        from OCP.TopLoc import TopLoc_Location

        label = self.shapes.NewShape()
        self._name(label, name)
        for child in children:
            self.shapes.AddComponent(label, child(), TopLoc_Location())
        return label

    def add(self, obj, nurbs=False, planar=False):
        """A Building object (and its parts) as one top-level product. planar=True: the
        caller knows all its faces are planar (the checks per part are skipped). The
        labels are made by write(), once every building's copies are known."""
        node = self._node(obj, nurbs, planar and not nurbs)

        def made(planar=planar and not nurbs):
            self.planar = planar
            return node()

        self.roots.append(made)

    def _node(self, obj, nurbs, planar):
        """What makes obj's label (a callable: labels wait for write)."""
        if obj.Parts:
            kids = [self._node(p, nurbs, planar) for p in obj.Parts if not p.Shape.isNull()]
            return lambda: self._assembly(obj.SourceId, kids)
        for_step = (lambda shape, nurbs: shape) if planar else _for_step
        parts = part_colours(obj)
        if parts:
            kids = []
            for name, rgb, sub in parts:
                if not sub.Solids:
                    continue
                label = f"{obj.SourceId} {name}"
                if name in CONGRUENT + INSTANCED and not nurbs:
                    compare = planar or _planar(sub)
                    if name in INSTANCED or compare:
                        pairs = self._copies(sub, name, label, rgb, compare)
                        kids.append(self._part(pairs, sub, label, rgb, for_step, nurbs))
                        continue
                kids.append(
                    lambda sub=sub, label=label, rgb=rgb: self._simple(
                        for_step(sub, nurbs), label, [rgb]
                    )
                )
            return lambda: self._assembly(obj.SourceId, kids)
        rgbs = [tuple(round(c, 4) for c in rgb) for rgb in face_colours(obj)]
        shape = for_step(obj.Shape, nurbs)
        if len(shape.Faces) != len(rgbs):
            rgbs = rgbs[:1]
        return lambda: self._simple(shape, obj.SourceId, rgbs)

    def _part(self, pairs, sub, label, rgb, for_step, nurbs):
        def make():
            if all(self.entries[id(p)].uses == 1 for _, p in pairs):  # nothing placed twice
                return self._simple(for_step(sub, nurbs), label, [rgb])
            return self._instanced(pairs, label, rgb)

        return make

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


def _x2(match):
    """A run of non-ASCII characters as ISO 10303-21 control directives: \\X2\\ with four hex
    digits a character (\\X4\\ with eight beyond the basic plane), closed by \\X0\\."""
    run = match.group(0)
    if all(ord(c) < 0x10000 for c in run):
        return "\\X2\\" + "".join(f"{ord(c):04X}" for c in run) + "\\X0\\"
    return "\\X4\\" + "".join(f"{ord(c):08X}" for c in run) + "\\X0\\"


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


def write_chunk(objs, planar, nurbs, path, progress=None):
    """One STEP model of a few buildings, through its own XCAF document."""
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
