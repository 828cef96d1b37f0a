"""The City group: the CRS and the local origin of its buildings."""

from ..objects import views
from ..objects.city import City


def make_city(doc, georeference, source_file="", source_format="", mapping="", name="City"):
    """A City group carrying the CRS and the local origin."""
    obj = doc.addObject("App::DocumentObjectGroupPython", name)
    City(obj)
    obj.CRS = georeference.crs
    obj.CRSName = georeference.crs_name
    obj.SourceCRS = georeference.source_crs
    obj.OriginEasting = georeference.origin_e
    obj.OriginNorthing = georeference.origin_n
    obj.OriginHeight = georeference.origin_h
    obj.VerticalCRS = georeference.vertical_crs
    obj.SourceFile = source_file
    obj.SourceFormat = source_format
    obj.Mapping = mapping
    views.attach(obj, "city")
    return obj
