"""One colour rule for a Building's faces, shared by the 3-D view and the exports: at
level 3 each named part has its colour (walls and slabs the wall colour, glass the window
colour, frames the frame colour, the roof the roof colour); below it upward faces are roof."""

# The colours a Building has where neither its attributes nor its parameter set give one
# (the Building's properties, the records the exporters read and the preview).
WALL = (0.85, 0.82, 0.76)
ROOF = (0.6, 0.3, 0.25)
WINDOW = (0.56, 0.70, 0.79)
FRAME = (0.95, 0.95, 0.95)
UNKNOWN = (0.8, 0.8, 0.8)  # a level-3 part without a colour property of its own

PART_COLOUR_PROPS = {
    "Walls": "BuildingColour",
    "Glass": "WindowColour",
    "WindowFrames": "FrameColour",
    "Roof": "RoofColour",
    "Slabs": "BuildingColour",
}


def _rgb(obj, prop, default):
    return tuple(getattr(obj, prop))[:3] if prop in obj.PropertiesList else default


def part_colours(obj):
    """[(part name, rgb, sub-shape)] of a level-3 building, else None."""
    names = list(getattr(obj, "PartNames", []) or [])
    subs = obj.Shape.SubShapes if not obj.Shape.isNull() else []
    if len(names) < 2 or len(names) != len(subs):
        return None
    return [
        (n, _rgb(obj, PART_COLOUR_PROPS.get(n, "BuildingColour"), UNKNOWN), s)
        for n, s in zip(names, subs)
    ]


def face_colours(obj, up_threshold=0.3):
    """One rgb per face of obj.Shape, in obj.Shape.Faces order."""
    parts = part_colours(obj)
    if parts is not None:
        return [rgb for _, rgb, sub in parts for _ in sub.Faces]
    wall = _rgb(obj, "BuildingColour", WALL)
    roof = _rgb(obj, "RoofColour", ROOF)
    out = []
    from ..cad.brep.faces import outward_normal  # here: this module imports without Part

    for face in obj.Shape.Faces:
        try:
            up = outward_normal(face)[2] > up_threshold
        except Exception:  # degenerate or unusual surfaces: call it wall
            up = False
        out.append(roof if up else wall)
    return out
