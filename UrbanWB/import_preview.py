"""What the Import panel shows before anything is built (pure core: no FreeCAD): the file's
format and CRS, its extent, the first features' attributes, and which field feeds which
parameter under a mapping."""

from .core.mapping import load_mapping
from .core.plan import _all_xy
from .readers import read_features


def preview(path, crs=None, mapping=None, layer=None, rows=5):
    read = read_features(path, crs=crs, layer=layer)
    mp = load_mapping(mapping or read.mapping)
    feats = [f for f in read.features if f.polygons or f.parent_id]
    first = feats[:rows]
    xy = _all_xy(read.features)
    fields = []
    for f in first:
        fields += [k for k in f.attrs if not k.startswith("_") and k not in fields]
    feeds = {}
    for parameter in mp.fields:
        for f in feats[:200]:
            name, raw = mp.lookup(f.attrs, parameter)
            if name is not None:
                feeds[parameter] = name
                break
    return {
        "format": read.format,
        "crs": read.crs or "",
        "mapping": mp.name,
        "features": len(read.features),
        "footprints": sum(1 for f in read.features if f.polygons),
        "bbox": [float(v) for v in (*xy.min(axis=0), *xy.max(axis=0))] if len(xy) else [],
        "fields": fields,
        "ids": [f.id for f in first],
        "rows": [{k: str(f.attrs.get(k, "")) for k in fields} for f in first],
        "feeds": feeds,
    }
