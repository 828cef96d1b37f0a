"""What a STEP model of buildings holds, before any writer makes it: per building a product,
per level-3 part a product of its own, each part's solids as placed copies of the model's
prototypes (step_congruent), a prototype's uses counted over the whole model. The writers
(step.StepWriter through OCC's XCAF, step_direct.DirectStepWriter as text) make the
products once every building is added: `_assembly`, `_simple` and `_instanced` are theirs."""

from ..cad.solids import is_planar as _planar
from ..objects.colours import face_colours, part_colours
from .step_congruent import congruent_copies
from .step_geometry import CONGRUENT, INSTANCED


def _revolved(shape):
    return any(f.Surface.__class__.__name__ == "SurfaceOfRevolution" for f in shape.Faces)


def _for_step(shape, nurbs):
    """The shape as STEP gets it. Revolved faces trimmed by a drum's walls (domes, onions)
    come back from STEP as unorientable shells (OCC 7.6 and 7.8 alike), so solids with them
    go as exact rational B-splines instead."""
    return shape.toNurbs() if nurbs or _revolved(shape) else shape


class _Prototype:
    """A solid others in the model are placed copies of: how often it is placed, by which
    parts, and its label once made."""

    def __init__(self, solid, kind):
        self.solid, self.kind = solid, kind  # the solid kept: ids stay unique while it lives
        self.uses, self.owners, self.label = 0, set(), None


class StepPlan:
    def __init__(self):
        self.curved = False  # any face not planar: then the file keeps its p-curves
        self.planar = False  # the building being added is known to be planar
        self.groups = {}  # (kind of part, colour) -> congruent_copies' prototypes
        self.entries = {}  # id(prototype solid) -> _Prototype
        self.roots = []  # what makes each building's product, in the order added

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
        for_step = (lambda shape, nurbs: shape) if planar else _for_step  # noqa: ARG005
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
