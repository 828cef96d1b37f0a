"""The City object: a Site-like group holding the buildings and the georeference.

Local coordinates in the document are metres (millimetres in FreeCAD) from the origin
(OriginEasting, OriginNorthing, OriginHeight) in the CRS named by `CRS` and the heights'
`VerticalCRS`; exports add the origin back.
"""

from .properties import READ_ONLY, Proxy, ensure


class City(Proxy):
    def set_properties(self, obj):
        g = "Georeference"
        ensure(
            obj, "App::PropertyString", "CRS", g, "Projected CRS of the local frame (EPSG:N or WKT)"
        )
        ensure(obj, "App::PropertyString", "CRSName", g, "Name of the CRS", mode=READ_ONLY)
        ensure(obj, "App::PropertyString", "SourceCRS", g, "CRS of the input file")
        ensure(obj, "App::PropertyFloat", "OriginEasting", g, "Easting of the local origin, metres")
        ensure(
            obj, "App::PropertyFloat", "OriginNorthing", g, "Northing of the local origin, metres"
        )
        ensure(
            obj,
            "App::PropertyFloat",
            "OriginHeight",
            g,
            "Height of local z = 0 in VerticalCRS, metres (a Building stands at its Elevation "
            "above it)",
        )
        ensure(
            obj,
            "App::PropertyString",
            "VerticalCRS",
            g,
            "Vertical CRS of the heights (EPSG:N; empty where the data do not say)",
        )
        g = "Source"
        ensure(obj, "App::PropertyString", "SourceFile", g, "Input file")
        ensure(obj, "App::PropertyString", "SourceFormat", g, "Input format")
        ensure(obj, "App::PropertyString", "Mapping", g, "Attribute mapping used")
        ensure(
            obj, "App::PropertyString", "ReportFile", g, "report.json of the run", mode=READ_ONLY
        )
        ensure(
            obj,
            "App::PropertyString",
            "RunReport",
            g,
            "The last run's report (JSON: summary and every building that is not simply built)",
            mode=READ_ONLY,
        )

    def execute(self, obj):
        pass
