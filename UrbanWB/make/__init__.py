"""The public make_* functions: document objects from planned specs. Headless-safe; view
providers are added only when the GUI is up (objects/views.py)."""

from .building import make_building
from .city import make_city
from .pieces import make_piece_boxes, make_pieces
from .roads import make_roads

__all__ = ["make_building", "make_city", "make_piece_boxes", "make_pieces", "make_roads"]
