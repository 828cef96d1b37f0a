"""CityJSON 1.x/2.0 footprints: the GroundSurface of each Building and BuildingPart, or the
2-D outline of its surfaces where no ground is labelled."""

import json
import os

import numpy as np

from ..core.crs import CRSError, parse_crs
from ..core.model import ROLE_BUILDING, ROLE_PART, ReadResult, SourceFeature
from .errors import InputError
from .geometry import gap_tolerance, union_2d

_BUILDING_TYPES = {"Building": ROLE_BUILDING, "BuildingPart": ROLE_PART}


def _surfaces(geom):
    """Yield (surface boundary rings, semantic type or None) of a CityJSON geometry."""
    b = geom.get("boundaries", [])
    sem = geom.get("semantics") or {}
    kinds = [s.get("type") for s in sem.get("surfaces", [])]
    vals = sem.get("values")
    t = geom.get("type")
    if t in ("MultiSurface", "CompositeSurface"):
        shells, vals = [b], [vals] if vals is not None else None
    elif t == "Solid":
        shells = b
    elif t in ("MultiSolid", "CompositeSolid"):
        shells = [s for solid in b for s in solid]
        vals = [v for sv in vals for v in sv] if vals else None
    else:
        return
    for i, shell in enumerate(shells):
        for j, surface in enumerate(shell):
            kind = None
            if vals:
                idx = vals[i][j] if i < len(vals) and vals[i] is not None else None
                kind = kinds[idx] if idx is not None and idx < len(kinds) else None
            yield surface, kind


MAX_BYTES = 512 * 2**20  # read whole by json.load: a file this big needs about 2x in memory


def read_cityjson(path, crs=None):
    size = os.path.getsize(path)
    if size > MAX_BYTES:
        raise InputError(
            f"{path} is {size / 2**20:.0f} MiB, more than the {MAX_BYTES // 2**20} MiB a CityJSON "
            "file is read whole to; split it (cjio subset, or CityJSONSeq) and run the parts"
        )
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"broken JSON in {path}: {e}") from None
    except RecursionError:
        raise InputError(f"{path}: JSON nested too deeply to read") from None
    if not isinstance(data, dict):
        raise InputError(f"{path} is not CityJSON")
    if data.get("type") != "CityJSON":
        raise InputError(f"{path} is not CityJSON")
    srs = crs or (data.get("metadata") or {}).get("referenceSystem")
    if not srs:
        raise InputError(f"{path} states no metadata.referenceSystem; pass --crs EPSG:N")
    try:
        tol = gap_tolerance(parse_crs(srs))
    except CRSError as e:
        raise InputError(f"{path}: {e}") from None
    try:
        verts = np.asarray(data.get("vertices", []), dtype=float).reshape(-1, 3)
        tr = data.get("transform")
        if tr and len(verts):
            verts = verts * np.asarray(tr["scale"]) + np.asarray(tr["translate"])
    except (ValueError, TypeError, KeyError) as e:
        raise InputError(f"{path}: vertices or transform are not numbers ({e})") from None
    objects = data.get("CityObjects") or {}
    if not isinstance(objects, dict):
        raise InputError(f"{path}: CityObjects is not an object")
    features = []
    for oid, obj in objects.items():
        try:
            features.append(_feature(str(oid), obj, verts, tol))
        except (ValueError, TypeError, KeyError, IndexError, AttributeError) as e:
            features.append(
                SourceFeature(
                    id=str(oid),
                    polygons=[],
                    attrs={},
                    role=ROLE_BUILDING,
                    fail_reason=f"malformed CityJSON object ({e})",
                )
            )
    if not features:
        raise InputError(f"{path}: no city objects")
    return ReadResult(features=features, crs=srs, format="cityjson", mapping="cityjson")


def _feature(oid, obj, verts, tol):
    """One CityObject as a SourceFeature; raises on a malformed one (the caller fails it)."""
    if not isinstance(obj, dict):
        raise TypeError("not an object")
    kind = obj.get("type")
    role = _BUILDING_TYPES.get(kind)
    attrs = dict(obj.get("attributes") or {})
    if role is None:
        return SourceFeature(
            id=oid,
            polygons=[],
            attrs=attrs,
            role="other",
            skip_reason=f"CityJSON {kind} is not a building",
        )
    parents = obj.get("parents") or []
    geoms = sorted(obj.get("geometry") or [], key=lambda g: str(g.get("lod")), reverse=True)
    polygons, ground_z, source = [], None, None
    for geom in geoms[:1]:
        ground, other = [], []
        for surface, sk in _surfaces(geom):
            for r in surface:  # numpy would wrap a negative index round to the end
                if any(not isinstance(i, int) or i < 0 or i >= len(verts) for i in r):
                    raise IndexError(f"vertex index out of range 0..{len(verts) - 1}")
            rings = [verts[r][:, :2].tolist() for r in surface if len(r) >= 3]
            if rings:
                (ground if sk == "GroundSurface" else other).append(rings)
                if sk == "GroundSurface":
                    z = float(min(verts[r][:, 2].min() for r in surface if len(r)))
                    ground_z = z if ground_z is None else min(ground_z, z)
        use = ground or other
        source = "GroundSurface" if ground else f"lod{geom.get('lod')} outline"
        polygons = union_2d(use, tol)
    children = obj.get("children") or []
    feature = SourceFeature(
        id=oid,
        polygons=polygons,
        attrs=attrs,
        role=role,
        parent_id=parents[0] if parents else None,
        ground_z=ground_z,
    )
    if source:
        feature.attrs["_footprint_source"] = source
    if not polygons and not children:
        feature.fail_reason = "no geometry"
    return feature
