"""The public API: the toolbar commands, the batch (`python -m UrbanWB`) and FreeCADCmd scripts
all call these functions. Works headless; view providers are added only when the GUI is up.

    import UrbanWB.api as urban
    report = urban.generate("city.osm", "out/")             # files, as the batch does
    city, report = urban.import_footprints("city.osm", doc)  # into an open document

A facade (as Draft.py is): the functions live in the modules named below.
"""

from .core.options import DEFAULT_TIMEOUT_S, RunOptions
from .errors import UrbanError
from .formats import DEFAULT_FORMATS, FORMATS
from .make import make_building, make_city, make_piece_boxes, make_pieces, make_roads
from .objects.queries import city_buildings, city_roads, is_building
from .run.chunks import default_jobs
from .run.document import Hooks, Outcomes, build_into, doc_name, store_report
from .run.pipeline import generate, import_footprints
from .run.plan import plan_file

KNOWN_FORMATS = tuple(FORMATS)

__all__ = [
    "generate",
    "import_footprints",
    "plan_file",
    "UrbanError",
    "make_city",
    "make_building",
    "make_roads",
    "make_pieces",
    "make_piece_boxes",
    "build_into",
    "Outcomes",
    "Hooks",
    "store_report",
    "city_buildings",
    "city_roads",
    "is_building",
    "RunOptions",
    "doc_name",
    "default_jobs",
    "DEFAULT_FORMATS",
    "KNOWN_FORMATS",
    "DEFAULT_TIMEOUT_S",
]
