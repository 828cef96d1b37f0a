"""What the level-3 builder knows of the solids it made, kept with those very solids: each
wall bay's and corner joint's prism and the walls' plan rings. The IFC writer worked them
out again from the B-rep (prism_of over a facade's hundreds of faces, the ground faces of
every bay): a third of its time, and the IFC was the longest stage of a level-3 batch.

A note holds only for the solid it was made for: found by shared geometry (isPartner, the
same TShape: a placed copy gets its prototype's prism moved) and the same orientation, so a
solid the user edits, rebuilds or reverses is a new shape and worked out from its B-rep as
before. Workers send their notes with the BREP (notes_of) and the parent puts them on the
solids it reads back (remember_notes), as it does the volumes."""

import dataclasses
from collections import OrderedDict

import FreeCAD

from .solids import SharedMemo

KEPT = 100_000  # geometries noted (a level-3 building has a few dozen distinct bays)
RINGS_KEPT = 20_000  # wall sets noted (one per level-3 building)

_PRISMS = SharedMemo(KEPT)  # solid -> (its placement, its orientation, its Prism)
_RINGS = OrderedDict()  # (first solid's hashCode, count) -> [(solids, rings)]


def moved_prism(prism, place):
    """The prism under a placement (mm): origin and axes move, the profile stays."""
    o = place.multVec(FreeCAD.Vector(*prism.origin) * 1000.0) / 1000.0
    x = place.Rotation.multVec(FreeCAD.Vector(*prism.x_axis))
    z = place.Rotation.multVec(FreeCAD.Vector(*prism.z_axis))
    return dataclasses.replace(
        prism, origin=(o.x, o.y, o.z), x_axis=(x.x, x.y, x.z), z_axis=(z.x, z.y, z.z)
    )


class _Forget:
    """Drops every note when a document closes: the notes pin their solids, which a GUI
    session that opens and closes cities would otherwise keep (up to KEPT of them). The
    documents still open lose theirs too; their exports then work from the B-rep."""

    def slotDeletedDocument(self, doc):  # noqa: N802, ARG002 - FreeCAD's observer protocol
        clear()


_forget = None


def clear():
    global _PRISMS
    _PRISMS = SharedMemo(KEPT)
    _RINGS.clear()


def remember_prism(solid, prism):
    """Note that `solid` (as it is placed now) is `prism` (faces.Prism, metres)."""
    global _forget
    if _forget is None:
        _forget = _Forget()
        FreeCAD.addDocumentObserver(_forget)
    _PRISMS.add(solid, (solid.Placement, solid.Orientation, prism))


def known_prism(solid):
    """(placement, prism) noted for this solid or a placed copy of it, or None: the prism
    is in that placement's frame (moved_prism by solid.Placement x placement⁻¹)."""
    o = solid.Orientation
    known = _PRISMS.find(solid, lambda v: v[1] == o)
    return None if known is None else (known[0], known[2])


def prism_now(solid):
    """The noted prism of `solid` where it is now, or None."""
    known = known_prism(solid)
    if known is None:
        return None
    place, prism = known
    return moved_prism(prism, solid.Placement.multiply(place.inverse()))


def planar_by_note(solid):
    """The solid is noted as a prism of straight edges: all its faces are planes."""
    known = known_prism(solid)
    if known is None:
        return False
    p = known[1]
    return all(
        h.kind == "segments" and all(len(g.points) == 2 for g in h.segments)
        for h in [p.outer] + p.holes
    )


def _rings_key(solids):
    return solids[0].hashCode(), len(solids)


def remember_rings(solids, rings):
    """Note the plan rings (core rings_of: [(polygon, z0, z1)] metres) of these wall solids."""
    key = _rings_key(solids)
    _RINGS.setdefault(key, []).insert(0, (list(solids), rings))
    _RINGS.move_to_end(key)
    while len(_RINGS) > RINGS_KEPT:
        _RINGS.popitem(last=False)


def known_rings(solids):
    """The rings noted for exactly these solids (each the same shape, placed and oriented
    as it was), or None."""
    if not solids:
        return None
    for known, rings in _RINGS.get(_rings_key(solids), ()):
        if len(known) == len(solids) and all(
            k.isEqual(s) and k.Orientation == s.Orientation for k, s in zip(known, solids)
        ):
            return rings
    return None


def notes_of(parts):
    """What a worker sends of its notes on a compound's solids, by part and solid index:
    {"prisms": [(part, solid, prism in that solid's frame)], one per shared geometry,
    "rings": [(part, rings)]}, or None where nothing is noted. A part whose first solid has
    no note is taken to have none (the builder notes walls, which start with a noted bay or
    joint; the panes and frames, a building's most solids, need not each be looked up)."""
    prisms, rings, sent = [], [], SharedMemo(1024)
    for pi, part in enumerate(parts):
        solids = part.Solids
        if not solids or known_prism(solids[0]) is None:
            continue
        for si, s in enumerate(solids):
            if sent.find(s) is None and known_prism(s) is not None:
                sent.add(s, True)
                prisms.append((pi, si, prism_now(s)))
        r = known_rings(solids)
        if r is not None:
            rings.append((pi, r))
    return {"prisms": prisms, "rings": rings} if prisms or rings else None


def forget_notes(parts):
    """Drop the notes on a compound's solids (a worker's, once they are sent)."""
    for part in parts:
        solids = part.Solids
        if solids and known_prism(solids[0]) is not None:
            for s in solids:
                _PRISMS.discard(s)
            _RINGS.pop(_rings_key(solids), None)


def remember_notes(parts, notes):
    """Put a worker's notes (notes_of) on the solids of the compound read back from its BREP
    (the same parts and solids in the same order; placed copies still share geometry)."""
    if not notes:
        return
    solids = [p.Solids for p in parts]
    for pi, si, prism in notes["prisms"]:
        remember_prism(solids[pi][si], prism)
    for pi, rings in notes["rings"]:
        remember_rings(solids[pi], rings)
