"""OpenStreetMap XML and PBF through pyosmium, with our own ring assembly.

We assemble rings ourselves instead of using osmium's area handler, because an incomplete
extract must be reported feature by feature: a way whose nodes lie outside the extract, or a
multipolygon with missing members, is `failed` with a reason while the rest of the file builds.
"""

import math
import os
import tempfile

from shapely.geometry import Point, Polygon

from ..core.model import ROLE_BUILDING, ROLE_OTHER, ROLE_PART, ReadResult, SourceFeature
from ..core.roads import RoadSource, is_road
from .errors import InputError
from .xml_safe import parse_tree


def _role(tags):
    b, p = tags.get("building"), tags.get("building:part")
    if b not in (None, "no"):
        return ROLE_BUILDING
    if p not in (None, "no"):
        return ROLE_PART
    return ROLE_OTHER


def _is_candidate(tags):
    return "building" in tags or "building:part" in tags


def _join_chains(chains):
    """Join node-id chains end to end into rings. Returns (closed rings, open chains)."""
    chains = [list(c) for c in chains if len(c) >= 2]
    closed, open_ = [], []
    while chains:
        cur = chains.pop(0)
        grown = True
        while cur[0] != cur[-1] and grown:
            grown = False
            for i, other in enumerate(chains):
                if other[0] == cur[-1]:
                    cur += other[1:]
                elif other[-1] == cur[-1]:
                    cur += other[-2::-1]
                elif other[-1] == cur[0]:
                    cur = other[:-1] + cur
                elif other[0] == cur[0]:
                    cur = other[:0:-1] + cur
                else:
                    continue
                chains.pop(i)
                grown = True
                break
        (closed if cur[0] == cur[-1] and len(cur) >= 4 else open_).append(cur)
    return closed, open_


def _valid_coordinate(text, limit):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return False
    return math.isfinite(v) and -limit <= v <= limit


def _without_bad_nodes(path, out):
    """Copy an OSM XML file to `out` without the nodes whose lat or lon is not a number in
    range (libosmium refuses the whole file for one lat="nan"). Returns {node id: why}."""
    tree = parse_tree(path)
    bad = {}
    for node in tree.getroot().iter("node"):
        lat, lon = node.get("lat"), node.get("lon")
        if not (_valid_coordinate(lat, 90.0) and _valid_coordinate(lon, 180.0)):
            bad[int(node.get("id", "0"))] = f"lat={lat!r} lon={lon!r}"
            node.getparent().remove(node)
    tree.write(out, xml_declaration=True, encoding="UTF-8")
    return bad


def read_osm(path):
    """Read an OSM file. Where libosmium refuses it for a node's coordinates, it is read
    again without those nodes; the ways that used them fail with the reason."""
    import osmium

    try:
        return _read_osm(path, osmium, {})
    except osmium.InvalidLocationError as e:
        if path.lower().endswith((".pbf", ".bz2", ".gz")):
            raise InputError(f"cannot read OSM file {path}: {e}") from None
    with tempfile.TemporaryDirectory(prefix="urbanwb-osm-") as tmp:
        clean = os.path.join(tmp, "clean.osm")
        bad = _without_bad_nodes(path, clean)
        result = _read_osm(clean, osmium, bad)
    shown = ", ".join(f"{k} ({v})" for k, v in list(bad.items())[:5])
    result.notes.append(f"{len(bad)} node(s) with invalid coordinates left out: {shown}")
    return result


def _read_osm(path, osmium, bad_nodes):  # noqa: C901
    nodes, ways, relations, repeated = {}, {}, [], {}
    try:
        for obj in osmium.FileProcessor(path):
            if obj.is_node():
                loc = obj.location
                if loc.valid():
                    nodes[obj.id] = (loc.lon, loc.lat)
            elif obj.is_way():
                tags = dict(obj.tags) if len(obj.tags) else None
                if obj.id in ways:
                    repeated[obj.id] = repeated.get(obj.id, 1) + 1
                ways[obj.id] = ([n.ref for n in obj.nodes], tags)
            elif obj.is_relation():
                tags = dict(obj.tags)
                if tags.get("type") in ("multipolygon", "building") or _is_candidate(tags):
                    members = [(m.type, m.ref, m.role) for m in obj.members]
                    relations.append((obj.id, tags, members))
    except RuntimeError as e:
        raise InputError(f"cannot read OSM file {path}: {e}") from None
    if not nodes and not ways:
        raise InputError(f"{path}: no OSM nodes or ways")

    features = []
    skip_ways = {}  # way id -> reason (outer ways that a relation builds)
    parent_of = {}  # part feature id -> building feature id, from type=building relations

    for rid, tags, members in relations:
        if tags.get("type") == "building":
            outline = [
                f"way/{ref}" if t == "w" else f"relation/{ref}"
                for t, ref, role in members
                if role == "outline"
            ]
            for t, ref, role in members:
                if role == "part" and outline:
                    parent_of[(f"way/{ref}" if t == "w" else f"relation/{ref}")] = outline[0]
            continue
        if tags.get("type") != "multipolygon":
            continue
        outer_ids = [ref for t, ref, role in members if t == "w" and role in ("outer", "")]
        ftags = tags
        if not _is_candidate(tags):
            # Old-style multipolygon: the building tags sit on the outer way.
            tagged = [
                ways[w][1]
                for w in outer_ids
                if w in ways and ways[w][1] and _is_candidate(ways[w][1])
            ]
            if len(tagged) != 1 or not [m for m in members if m[2] == "inner"]:
                continue
            ftags = {**tagged[0], **{k: v for k, v in tags.items() if k != "type"}}
        for w in outer_ids:
            if w in ways and ways[w][1] and _is_candidate(ways[w][1]):
                skip_ways[w] = f"outer ring of relation/{rid}, built there"
        features.append(_relation_feature(rid, ftags, members, ways, nodes))

    for wid, (refs, tags) in ways.items():
        if not tags or not _is_candidate(tags):
            continue
        fid = f"way/{wid}"
        role = _role(tags)
        if wid in skip_ways:
            features.append(
                SourceFeature(
                    id=fid, polygons=[], attrs=tags, role=role, skip_reason=skip_ways[wid]
                )
            )
            continue
        features.append(_way_feature(fid, refs, tags, nodes, bad_nodes))

    for f in features:
        if f.id in parent_of:
            f.parent_id = parent_of[f.id]
        if f.id.startswith("way/") and int(f.id[4:]) in repeated:
            f.warnings.append(
                f"the file has {repeated[int(f.id[4:])]} ways with this id; the last one is used"
            )
    roads = []
    for wid, (refs, tags) in ways.items():
        if tags and is_road(tags) and not _is_candidate(tags):
            coords, missing = _coords(refs, nodes)
            roads.append(
                RoadSource(
                    id=f"way/{wid}",
                    coords=coords,
                    attrs=tags,
                    fail_reason=(
                        f"{len(missing)} of its {len(refs)} nodes are not in the extract"
                        if missing
                        else None
                    ),
                )
            )
    n_ways_other = sum(1 for r, t in ways.values() if not (t and (_is_candidate(t) or is_road(t))))
    return ReadResult(
        features=features,
        crs="EPSG:4326",
        format="osm",
        mapping="osm",
        ignored={"osm_nodes": len(nodes), "osm_ways_other": n_ways_other},
        roads=roads,
    )


def _coords(refs, nodes):
    missing = [r for r in refs if r not in nodes]
    return [nodes[r] for r in refs if r in nodes], missing


def _way_feature(fid, refs, tags, nodes, bad_nodes=None):
    role = _role(tags)
    if role == ROLE_OTHER:
        return SourceFeature(
            id=fid,
            polygons=[],
            attrs=tags,
            role=role,
            skip_reason=f"building={tags.get('building', tags.get('building:part'))}",
        )
    coords, missing = _coords(refs, nodes)
    invalid = sorted({r for r in missing if r in (bad_nodes or {})})
    if invalid:
        return SourceFeature(
            id=fid,
            polygons=[],
            attrs=tags,
            role=role,
            fail_reason=f"node {invalid[0]} has invalid coordinates ({bad_nodes[invalid[0]]})",
        )
    if missing:
        return SourceFeature(
            id=fid,
            polygons=[],
            attrs=tags,
            role=role,
            fail_reason=f"incomplete: {len(set(missing))} of {len(set(refs))} "
            "nodes are not in the extract",
        )
    warnings = []
    if len(refs) >= 2 and refs[0] != refs[-1]:
        warnings.append("way is not closed (first node is not the last)")
    return SourceFeature(id=fid, polygons=[[coords]], attrs=tags, role=role, warnings=warnings)


def _relation_feature(rid, tags, members, ways, nodes):
    fid = f"relation/{rid}"
    role = _role(tags)
    if role == ROLE_OTHER:
        return SourceFeature(
            id=fid,
            polygons=[],
            attrs=tags,
            role=role,
            skip_reason=f"building={tags.get('building', tags.get('building:part'))}",
        )
    warnings = []
    chains = {"outer": [], "inner": []}
    missing_ways = 0
    for t, ref, mrole in members:
        if t != "w":
            continue
        kind = "inner" if mrole == "inner" else "outer"
        if ref not in ways:
            missing_ways += 1
            continue
        chains[kind].append(ways[ref][0])
    if missing_ways:
        warnings.append(f"{missing_ways} member way(s) are not in the extract")
    rings = {}
    for kind in ("outer", "inner"):
        closed, open_ = _join_chains(chains[kind])
        if open_:
            warnings.append(f"{len(open_)} {kind} ring(s) do not close and were left out")
        good = []
        for ring in closed:
            coords, missing = _coords(ring, nodes)
            if missing:
                warnings.append(
                    f"an {kind} ring has {len(set(missing))} node(s) outside the "
                    "extract and was left out"
                )
            else:
                good.append(coords)
        rings[kind] = good
    if not rings["outer"]:
        return SourceFeature(
            id=fid,
            polygons=[],
            attrs=tags,
            role=role,
            warnings=warnings,
            fail_reason="incomplete multipolygon: no complete outer ring"
            + (f" ({'; '.join(warnings)})" if warnings else ""),
        )
    # Holes go to the outer ring that contains them; the repair step validates the result.
    outers = [Polygon(r) for r in rings["outer"]]
    polygons = [[r] for r in rings["outer"]]
    for hole in rings["inner"]:
        probe = Point(hole[0])
        idx = next((i for i, o in enumerate(outers) if o.buffer(1e-9).contains(probe)), None)
        if idx is None:
            warnings.append("an inner ring lies in no outer ring and was left out")
        else:
            polygons[idx].append(hole)
    return SourceFeature(id=fid, polygons=polygons, attrs=tags, role=role, warnings=warnings)
