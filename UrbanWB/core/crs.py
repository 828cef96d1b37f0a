"""Coordinate reference systems: parse what files say, pick a metric target, keep a local origin.

Readers hand over coordinates with x = easting/longitude and y = northing/latitude whatever
the CRS's own axis order, so every transformer here uses ``always_xy=True``.
"""

import math
import re
from functools import lru_cache

import numpy as np
from pyproj import CRS, Transformer
from pyproj.aoi import AreaOfInterest
from pyproj.database import query_crs_info, query_utm_crs_info

from .model import Georeference


class CRSError(ValueError):
    """A CRS that cannot be understood or used."""


_EPSG_PATTERNS = (
    re.compile(r"^EPSG:+(\d+)$", re.I),
    re.compile(r"opengis\.net/def/crs/EPSG/\d+(?:\.\d+)*/(\d+)", re.I),
    re.compile(r"^urn:ogc:def:crs:EPSG:[\d.]*:(\d+)$", re.I),
    re.compile(r"^urn:x-ogc:def:crs:EPSG:[\d.]*:(\d+)$", re.I),
)
# Names used in German AdV and Japanese GSI files that are not EPSG URIs.
_KNOWN_NAMES = {
    "urn:adv:crs:etrs89_utm32": 25832,
    "urn:adv:crs:etrs89_utm33": 25833,
    "urn:adv:crs:etrs89_utm31": 25831,
    "fguuid:jgd2011.bl": 6668,
    "fguuid:jgd2000.bl": 4612,
}


def parse_crs(text):
    """A pyproj CRS (2-D) from 'EPSG:N', an OGC URI/URN, an AdV or GSI name, or WKT."""
    if text is None:
        raise CRSError("no CRS given")
    if isinstance(text, CRS):
        return horizontal(text)
    raw = str(text).strip()
    for pattern in _EPSG_PATTERNS:
        m = pattern.search(raw)
        if m:
            return _from_epsg(int(m.group(1)), raw)
    low = raw.lower()
    for prefix, code in _KNOWN_NAMES.items():
        if low.startswith(prefix):
            return _from_epsg(code, raw)
    try:
        return horizontal(CRS.from_user_input(raw))
    except Exception:
        raise CRSError(f"unknown CRS {raw!r}") from None


# The height systems AdV srsNames name after the horizontal CRS
# (urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016: DHHN2016 normal heights, geoid GCG2016).
_ADV_HEIGHTS = {"de_dhhn2016_nh": 7837, "de_dhhn12_nh": 7699, "de_dhhn92_nh": 5783}
EGM96_HEIGHT = "EPSG:5773"  # OSM's ele=* (the wiki: metres above the EGM96 geoid)


def vertical_of(text):
    """'EPSG:N' of the height system a CRS text names (the vertical part of a compound CRS,
    or an AdV '*DE_DHHN2016_NH' suffix), else None: a 2-D CRS says nothing of heights, and a
    geographic 3-D CRS's are ellipsoidal, which no vertical CRS code describes."""
    if text is None:
        return None
    raw = str(text).strip()
    for part in raw.lower().split("*")[1:]:
        if part in _ADV_HEIGHTS:
            return f"EPSG:{_ADV_HEIGHTS[part]}"
    try:
        crs = CRS.from_user_input(raw)
    except Exception:
        for pattern in _EPSG_PATTERNS:
            m = pattern.search(raw)
            if m:
                try:
                    crs = CRS.from_epsg(int(m.group(1)))
                    break
                except Exception:
                    return None
        else:
            return None
    for sub in crs.sub_crs_list if crs.is_compound else (crs,):
        if sub.is_vertical:  # (pyproj says a compound CRS is vertical too)
            return crs_label(sub)
    return None


@lru_cache(maxsize=None)
def compound_label(horizontal, vertical):
    """The CRS of plan and height together: the EPSG code of the registered compound of the
    two where there is one (JGD2011 / Japan Plane Rectangular CS IX + JGD2011 (vertical)
    height is EPSG:10170), else PROJ's 'EPSG:h+v' (ETRS89 / UTM 32N + DHHN2016 has no code)."""
    if not vertical:
        return horizontal
    h, v = CRS.from_user_input(horizontal), CRS.from_user_input(vertical)
    name = f"{h.name} + {v.name}"
    for info in query_crs_info(pj_types="COMPOUND_CRS"):
        if info.name == name:
            subs = CRS.from_authority(info.auth_name, info.code).sub_crs_list
            if len(subs) == 2 and subs[0].equals(h) and subs[1].equals(v):
                return f"{info.auth_name}:{info.code}"
    hc, vc = h.to_authority(), v.to_authority()
    if hc and vc and hc[0] == vc[0]:
        return f"{hc[0]}:{hc[1]}+{vc[1]}"
    return name


def ogc_url(label):
    """The OGC URL of an 'EPSG:N' label (CityJSON's referenceSystem), else None."""
    m = re.match(r"^EPSG:(\d+)$", label or "")
    return f"https://www.opengis.net/def/crs/EPSG/0/{m.group(1)}" if m else None


def _from_epsg(code, raw):
    try:
        return horizontal(CRS.from_epsg(code))
    except Exception:
        raise CRSError(f"unknown CRS {raw!r} (EPSG:{code})") from None


def horizontal(crs):
    """The 2-D part of a compound or 3-D CRS (PLATEAU's EPSG:6697 is lat, lon + height)."""
    if crs.is_compound:
        crs = crs.sub_crs_list[0]
    if len(crs.axis_info) > 2:
        crs = crs.to_2d()
    return crs


def crs_label(crs):
    """'EPSG:N' where the CRS has a code, else its WKT."""
    epsg = crs.to_epsg()
    return f"EPSG:{epsg}" if epsg else crs.to_wkt()


_PLAIN_UTM = re.compile(r"/ UTM zone \d+[NS]$")


def utm_for(lon, lat, datum="WGS 84"):
    """The UTM zone CRS of a point, for the data's datum where EPSG has one (easting first)."""
    aoi = AreaOfInterest(
        west_lon_degree=lon, south_lat_degree=lat, east_lon_degree=lon, north_lat_degree=lat
    )
    for name in dict.fromkeys((datum, "WGS 84")):
        infos = [
            i
            for i in query_utm_crs_info(datum_name=name, area_of_interest=aoi)
            if _PLAIN_UTM.search(i.name) and i.name.startswith(name + " /")
        ]
        if infos:
            return CRS.from_epsg(int(infos[0].code))
    zone = int((lon + 180.0) // 6.0) % 60 + 1
    return CRS.from_epsg((32600 if lat >= 0 else 32700) + zone)


def _utm_datum(src):
    """Datum names that have their own UTM CRSs in EPSG (ETRS89 for Europe and so on)."""
    name = src.name or ""
    for datum in ("ETRS89", "JGD2011", "JGD2000", "NAD83", "GDA2020", "GDA94", "SIRGAS 2000"):
        if datum.lower().replace(" ", "") in name.lower().replace(" ", ""):
            return datum
    return "WGS 84"


class Frame:
    """Source CRS -> metric target CRS -> local metres about an origin."""

    def __init__(self, source, target=None, sample_xy=None):
        self.source = parse_crs(source)
        if target is not None:
            self.target = parse_crs(target)
            if self.target.is_geographic:
                raise CRSError(
                    f"target CRS {crs_label(self.target)} is geographic; "
                    "give a projected (metric) CRS"
                )
        elif self.source.is_geographic:
            if sample_xy is None or len(sample_xy) == 0:
                raise CRSError("cannot pick a UTM zone without coordinates")
            lon, lat = np.nanmedian(np.asarray(sample_xy, dtype=float), axis=0)
            if not (-180 <= lon <= 180 and -90 <= lat <= 90):
                raise CRSError(
                    f"coordinates ({lon:g}, {lat:g}) are not longitude/latitude "
                    f"as {crs_label(self.source)} says"
                )
            self.target = utm_for(lon, lat, _utm_datum(self.source))
        else:
            self.target = self.source
        unit = self.target.axis_info[0].unit_name if self.target.axis_info else "metre"
        if unit not in ("metre", "meter"):
            raise CRSError(
                f"target CRS {crs_label(self.target)} is in {unit}, not metres; "
                "give a metric CRS with --target-crs"
            )
        self._to_target = None
        if not self.source.equals(self.target):
            self._to_target = Transformer.from_crs(self.source, self.target, always_xy=True)
        self.origin = (0.0, 0.0)
        self.origin_h = 0.0  # height (in `vertical`) of local z = 0: see core/ground.py
        self.vertical = None  # 'EPSG:N' of the heights, where the data says
        self.far = {}  # id -> why: features too far from the rest to build (core.plan)

    def project(self, xy):
        """(n, 2) source coordinates -> (n, 2) target coordinates (metres)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if self._to_target is None:
            return xy.copy()
        x, y = self._to_target.transform(xy[:, 0], xy[:, 1])
        return np.column_stack([x, y])

    def set_origin_from(self, projected_xy):
        """Origin = centre of the data's bounding box, rounded to whole metres."""
        pts = np.asarray(projected_xy, dtype=float).reshape(-1, 2)
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if len(pts) == 0:
            self.origin = (0.0, 0.0)
        else:
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            self.origin = (
                float(math.floor((lo[0] + hi[0]) / 2)),
                float(math.floor((lo[1] + hi[1]) / 2)),
            )

    def to_local(self, projected_xy):
        return np.asarray(projected_xy, dtype=float) - np.asarray(self.origin)

    def to_projected(self, local_xy):
        return np.asarray(local_xy, dtype=float) + np.asarray(self.origin)

    def georeference(self):
        return Georeference(
            crs=crs_label(self.target),
            crs_name=self.target.name,
            origin_e=self.origin[0],
            origin_n=self.origin[1],
            source_crs=crs_label(self.source),
            origin_h=self.origin_h,
            vertical_crs=self.vertical or "",
        )


def looks_geographic(xy):
    """True when every coordinate fits lon/lat ranges (for files that state no CRS)."""
    pts = np.asarray(xy, dtype=float).reshape(-1, 2)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    return len(pts) > 0 and bool(
        np.all(np.abs(pts[:, 0]) <= 180) and np.all(np.abs(pts[:, 1]) <= 90)
    )
