"""The roof-type registry: every roof shape the project knows, with what it needs and how it
is built, in one place (after OSM2World's roof factory).

A RoofType says which family builds it and gives its defaults:
- `flat`: flat roofs (parapet and Box3 by the parameter set);
- `revolved`: domes, cones and onions, exact over round footprints, on a drum elsewhere,
  rising `rise_ratio` x the radius where no roof height is given;
- `pitched`: the method's box-and-wedge pieces on right-angled footprints (`pieces`:
  "wedge" or "profile", the cross-section run along the ridge), the straight skeleton on
  other footprints (`skeleton`), or always the skeleton (`skeleton_first`);
- `none`: known to OSM but not built yet (a flat roof, with the reason).
A type may instead bring its own `solid(params) -> Roofed` (cad/level2.Roofed): a plug-in
roof is one module that calls `register` plus its tests; the builders are not edited.

Pure data; the CAD side (cad/level2.py) walks it.
"""

from dataclasses import dataclass
from typing import Callable, Dict, Optional, Tuple

FAMILIES = ("flat", "revolved", "pitched", "none")


@dataclass(frozen=True)
class RoofType:
    name: str  # OSM roof:shape value
    family: str
    default_pitch_deg: Optional[float] = None  # where neither the input nor the set gives one
    pitch_from_set: bool = False  # the parameter set's roof gradient applies to it
    rise_ratio: Optional[float] = None  # revolved: rise / radius (minor semi-axis on ellipses)
    pieces: Optional[str] = None  # pitched: "wedge" or "profile" on the method's boxes
    skeleton: bool = False  # pitched: built from the straight skeleton on general footprints
    skeleton_first: bool = False  # pitched: from the skeleton on every footprint
    ifc: str = "NOTDEFINED"  # IfcRoofTypeEnum
    synonyms: Tuple[str, ...] = ()  # other spellings met in the data
    solid: Optional[Callable] = None  # plug-in builder: BuildParams -> cad.level2.Roofed

    def __post_init__(self):
        if self.family not in FAMILIES and self.solid is None:
            raise ValueError(f"roof type {self.name}: unknown family {self.family!r}")


_TYPES: Dict[str, RoofType] = {}
_SYNONYMS: Dict[str, str] = {}


def register(roof_type):
    """Add (or replace) a roof type; returns it."""
    _TYPES[roof_type.name] = roof_type
    for s in roof_type.synonyms:
        _SYNONYMS[s] = roof_type.name
    return roof_type


def unregister(name):
    rt = _TYPES.pop(name, None)
    if rt is not None:
        for s in rt.synonyms:
            _SYNONYMS.pop(s, None)


def get(name):
    """The RoofType of a canonical name, or None."""
    return _TYPES.get(name)


def names():
    """Every registered roof shape, in registration order (the RoofShape enumeration)."""
    return tuple(_TYPES)


def canonical(key):
    """The registered name for a spelling (synonyms resolved), or None."""
    key = _SYNONYMS.get(key, key)
    return key if key in _TYPES else None


def default_pitch(name):
    rt = _TYPES.get(name)
    if rt is None or rt.default_pitch_deg is None:
        raise ValueError(f"no default pitch for a {name!r} roof")
    return rt.default_pitch_deg


def with_pieces(kind=None):
    """Names of the types built on the method's pieces (of one kind: "wedge", "profile")."""
    return tuple(n for n, t in _TYPES.items() if t.pieces and (kind is None or t.pieces == kind))


def from_skeleton():
    return tuple(n for n, t in _TYPES.items() if t.skeleton or t.skeleton_first)


# The built-in types, in the order of the Building's RoofShape enumeration (saved documents
# keep that order). Pitches: the method's gradient for gables and hips, OSM2World's and
# common practice for the rest.
for _rt in (
    RoofType("flat", "flat", ifc="FLAT_ROOF", synonyms=("flat_roof", "none")),
    RoofType(
        "skillion",
        "pitched",
        15.0,
        pieces="wedge",
        skeleton=True,
        ifc="SHED_ROOF",
        synonyms=("shed", "lean_to", "lean-to", "mono-pitched", "monopitch"),
    ),
    RoofType(
        "gabled",
        "pitched",
        30.0,
        True,
        pieces="wedge",
        skeleton=True,
        ifc="GABLE_ROOF",
        synonyms=("pitched", "gable"),
    ),
    RoofType(
        "hipped",
        "pitched",
        30.0,
        True,
        pieces="wedge",
        skeleton=True,
        ifc="HIP_ROOF",
        synonyms=("hip",),
    ),
    RoofType(
        "half-hipped",
        "pitched",
        35.0,
        True,
        skeleton_first=True,
        ifc="HIPPED_GABLE_ROOF",
        synonyms=("half_hipped", "halfhipped"),
    ),
    RoofType(
        "pyramidal",
        "pitched",
        35.0,
        pieces="wedge",
        skeleton=True,
        ifc="HIP_ROOF",
        synonyms=("pyramid",),
    ),
    RoofType("mansard", "pitched", 50.0, pieces="profile", ifc="MANSARD_ROOF"),
    RoofType(
        "gambrel", "pitched", 45.0, pieces="profile", ifc="GAMBREL_ROOF", synonyms=("gambrel_roof",)
    ),
    RoofType("saltbox", "pitched", 35.0, pieces="profile", ifc="GABLE_ROOF"),
    RoofType("dome", "revolved", rise_ratio=1.0, ifc="DOME_ROOF", synonyms=("cupola",)),
    RoofType("onion", "revolved", rise_ratio=1.5, ifc="FREEFORM", synonyms=("onion_dome",)),
    RoofType("cone", "revolved", rise_ratio=1.0, ifc="FREEFORM", synonyms=("conical",)),
    # a barrel vault ("round" is also a footprint class; as a roof it is this profile)
    RoofType(
        "round", "pitched", 45.0, pieces="profile", ifc="BARREL_ROOF", synonyms=("arched", "barrel")
    ),
    RoofType("sawtooth", "none"),
    RoofType("butterfly", "none"),
    RoofType("side_hipped", "none"),
):
    register(_rt)
del _rt
