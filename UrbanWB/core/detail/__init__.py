"""Level 3: walls, glass, windows and slabs planned from the footprint's contours."""

# The named solids of a level-3 building, in the order its compound holds them.
PART_NAMES = ("Walls", "Glass", "WindowFrames", "Roof", "Slabs")


def part_names(detail, shape):
    """PartNames for a built shape: the level-3 names when the shape is their compound."""
    if (
        detail >= 3
        and shape is not None
        and not shape.isNull()
        and len(shape.SubShapes) == len(PART_NAMES)
    ):
        return list(PART_NAMES)
    return []
