"""The Road document object: a centre line with a width, built as a slab at ground level
(its top at z = 0 of the local frame). Editing Width or Centreline and recomputing rebuilds it."""

from shapely import wkt

from ..cad.solids import prism
from .properties import READ_ONLY, Proxy, ensure


class Road(Proxy):
    """Proxy of Part::FeaturePython road slabs (class path released with the roads)."""

    def set_properties(self, obj):
        g = "Road"
        ensure(obj, "App::PropertyString", "SourceId", g, "Id of the input way (way/123)")
        ensure(obj, "App::PropertyString", "Highway", g, "OSM highway class")
        ensure(obj, "App::PropertyString", "Centreline", g, "Centre line as WKT, local metres")
        ensure(obj, "App::PropertyLength", "Width", g, "Carriageway width", 5000.0)
        ensure(
            obj, "App::PropertyString", "WidthFrom", g, "width, lanes or default", mode=READ_ONLY
        )
        ensure(obj, "App::PropertyLength", "Thickness", g, "Slab thickness below ground", 200.0)
        ensure(obj, "App::PropertyMap", "SourceAttributes", "Source", "Tags of the input way")
        ensure(obj, "App::PropertyColor", "Colour", "Appearance", "Road colour", (0.45, 0.45, 0.47))

    def execute(self, obj):
        line = wkt.loads(obj.Centreline)
        outline = line.buffer(obj.Width.Value / 2000.0, cap_style="flat", join_style="round")
        obj.Shape = prism(outline, -obj.Thickness.Value / 1000.0, 0.0)


def is_road(obj):
    return (
        obj is not None and "Highway" in obj.PropertiesList and "Centreline" in obj.PropertiesList
    )
