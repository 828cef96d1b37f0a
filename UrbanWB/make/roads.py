"""Road slabs from planned RoadSpecs."""

from ..objects import views
from ..objects.road import Road
from ..units import MM_PER_M
from .names import add_object, set_label


def make_roads(doc, road_specs, progress=None):
    """A "Roads" group of Road slabs, one per RoadSpec; None when there are none.
    `progress(done, total)` after each (a city has thousands)."""
    if not road_specs:
        return None
    group = doc.addObject("App::DocumentObjectGroup", "Roads")
    objs = []
    for spec in road_specs:
        obj = add_object(doc, "Part::FeaturePython", "Road")
        Road(obj)
        set_label(obj, f"{spec.highway} {spec.id}")
        obj.SourceId = spec.id
        obj.Highway = spec.highway
        obj.Centreline = spec.centreline_wkt
        obj.Width = spec.width_m * MM_PER_M
        obj.WidthFrom = spec.width_from
        obj.SourceAttributes = {str(k): str(v) for k, v in spec.attrs.items()}
        views.attach(obj, "road")
        obj.recompute()
        objs.append(obj)
        if progress is not None:
            progress(len(objs), len(road_specs))
    group.Group = objs
    return group
