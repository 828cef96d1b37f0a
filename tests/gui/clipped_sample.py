"""A part of the Lavra sample for the GUI tests that drive every command on one city: the
monastery (buildings with parts, onion domes, hipped and gabled roofs) and the streets
round it, about a fifth of the sample. The whole sample (565 buildings) made the smoke test
run past its 10 minutes on a slow CI machine; the responsive-import test keeps it whole.

Cut as osmium's "complete" strategy would: a building, part or multipolygon is kept when its
centre is in the region, with every node and member way it has; a street when any of its
nodes is."""

import osmium

# the monastery's core (lon, lat, lon, lat: the level-3 box of the colour test)
BOX = (38.1265, 56.3078, 38.1345, 56.3128)
KEEP = ("building", "building:part", "highway")


class _Read(osmium.SimpleHandler):
    def __init__(self):
        super().__init__()
        self.nodes, self.ways, self.relations = {}, {}, {}

    def node(self, n):
        self.nodes[n.id] = (n.location.lon, n.location.lat)

    def way(self, w):
        self.ways[w.id] = (dict(w.tags), [n.ref for n in w.nodes])

    def relation(self, r):
        self.relations[r.id] = (dict(r.tags), [(m.type, m.ref) for m in r.members])


class _Write(osmium.SimpleHandler):
    def __init__(self, writer, nodes, ways, relations):
        super().__init__()
        self.writer, self.keep = writer, {"n": nodes, "w": ways, "r": relations}

    def node(self, n):
        if n.id in self.keep["n"]:
            self.writer.add_node(n)

    def way(self, w):
        if w.id in self.keep["w"]:
            self.writer.add_way(w)

    def relation(self, r):
        if r.id in self.keep["r"]:
            self.writer.add_relation(r)


def clip(src, dst, box=BOX):
    """Write to `dst` the buildings, parts and streets of OSM file `src` in `box`;
    returns (nodes, ways, relations) kept."""
    r = _Read()
    r.apply_file(src, locations=True)

    def inside(p):
        return box[0] <= p[0] <= box[2] and box[1] <= p[1] <= box[3]

    def centre_of(way_id):
        pts = [r.nodes[n] for n in r.ways[way_id][1] if n in r.nodes]
        return (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))

    ways = set()
    for wid, (tags, refs) in r.ways.items():
        if not refs or not any(k in tags for k in KEEP):
            continue
        if "highway" in tags:
            if any(inside(r.nodes[n]) for n in refs if n in r.nodes):
                ways.add(wid)
        elif inside(centre_of(wid)):
            ways.add(wid)
    relations = set()
    for rid, (tags, members) in r.relations.items():
        kind = tags.get("type")
        if not (kind == "building" or (kind == "multipolygon" and any(k in tags for k in KEEP))):
            continue
        member_ways = [m for t, m in members if t == "w" and m in r.ways]
        if any(inside(centre_of(m)) for m in member_ways if r.ways[m][1]):
            relations.add(rid)
            ways.update(member_ways)
    nodes = {n for w in ways for n in r.ways[w][1]}
    writer = osmium.SimpleWriter(str(dst))
    try:
        _Write(writer, nodes, ways, relations).apply_file(src)
    finally:
        writer.close()
    return len(nodes), len(ways), len(relations)
