"""One export: what a format's writer (formats.Format.writer) is given."""

import os
from dataclasses import dataclass
from typing import Any, Callable, List, Optional

from ..core.model import Georeference


@dataclass(frozen=True)
class ExportJob:
    buildings: List[Any]  # Building objects
    city: Any  # their City, for its georeference and source
    path: str
    nurbs: bool = False  # B-spline surfaces, for the formats of exact surfaces
    progress: Optional[Callable] = None  # progress(done, total)

    @property
    def georeference(self):
        return georeference_of(self.city)

    @property
    def source(self):
        """The input's file name, or None."""
        return os.path.basename(getattr(self.city, "SourceFile", "") or "") or None

    @property
    def mapping(self):
        return getattr(self.city, "Mapping", "") or None


def georeference_of(city):
    return Georeference(
        city.CRS,
        city.CRSName,
        city.OriginEasting,
        city.OriginNorthing,
        city.SourceCRS,
        getattr(city, "OriginHeight", 0.0),  # documents saved before heights had none
        getattr(city, "VerticalCRS", ""),
    )
