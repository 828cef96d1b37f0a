"""The hostile corpus: small files and command lines made here (not stored), each with the
outcome it must have. `error`: exit status 1 with one `error:` line that contains `says`;
`report`: exit status 0 and a report.json whose entries account for every feature, with
the statuses `statuses` asks for (id -> status, or id -> (status, text in the reason))."""

import json
from dataclasses import dataclass, field
from typing import Callable, Dict, Optional, Tuple

X0, Y0 = 500000.0, 6240000.0  # EPSG:32637 metres
CRS = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32637"}}


@dataclass
class Case:
    name: str
    files: Dict[str, str]  # file name -> content (the first one is the input)
    outcome: str  # "error" or "report"
    says: str = ""  # error: text of the error line; report: text in report notes
    statuses: Dict[str, object] = field(default_factory=dict)
    args: Tuple[str, ...] = ()  # more command-line arguments
    command: str = "generate"
    setup: Optional[Callable] = None  # setup(tmp_path, outdir) before the run
    check: Optional[Callable] = None  # check(report, outdir) after a `report` run
    quiet: bool = True  # False: with the progress bar, as a user sees it


def square(x, y, d=10.0):
    return [
        [X0 + x, Y0 + y],
        [X0 + x + d, Y0 + y],
        [X0 + x + d, Y0 + y + d],
        [X0 + x, Y0 + y + d],
        [X0 + x, Y0 + y],
    ]


def geojson(features):
    return json.dumps({"type": "FeatureCollection", "crs": CRS, "features": features})


def feature(fid, rings, **props):
    return {
        "type": "Feature",
        "id": fid,
        "properties": {"building": "yes", **props},
        "geometry": {"type": "Polygon", "coordinates": rings},
    }


def osm(body):
    return f"<?xml version='1.0'?><osm version='0.6'>{body}</osm>"


def osm_square(
    way_id, first_node, lat=56.31, lon=38.13, d=0.0002, tags='<tag k="building" v="yes"/>'
):
    nodes, refs = [], []
    for k, (a, b) in enumerate([(0, 0), (d, 0), (d, d), (0, d)]):
        nid = first_node + k
        nodes.append(f'<node id="{nid}" lat="{lat + b}" lon="{lon + a}"/>')
        refs.append(nid)
    nds = "".join(f'<nd ref="{r}"/>' for r in refs + refs[:1])
    return "".join(nodes) + f'<way id="{way_id}">{nds}{tags}</way>'


def cityjson(objects, vertices):
    return json.dumps(
        {
            "type": "CityJSON",
            "version": "2.0",
            "transform": {"scale": [1, 1, 1], "translate": [X0, Y0, 0]},
            "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/32637"},
            "CityObjects": objects,
            "vertices": vertices,
        }
    )


CJ_VERTS = [[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]]


def cj_building(boundaries, **extra):
    return {
        "type": "Building",
        "geometry": [{"type": "MultiSurface", "lod": "0", "boundaries": boundaries}],
        **extra,
    }


def citygml(buildings, dim=""):
    def member(bid, pos):
        return (
            f'<core:cityObjectMember><bldg:Building gml:id="{bid}"><bldg:lod0FootPrint>'
            f"<gml:MultiSurface><gml:surfaceMember><gml:Polygon><gml:exterior>"
            f"<gml:LinearRing><gml:posList{dim}>{pos}</gml:posList></gml:LinearRing>"
            f"</gml:exterior></gml:Polygon></gml:surfaceMember></gml:MultiSurface>"
            f"</bldg:lod0FootPrint></bldg:Building></core:cityObjectMember>"
        )

    return (
        '<?xml version="1.0" encoding="UTF-8"?>'
        '<core:CityModel xmlns:core="http://www.opengis.net/citygml/2.0" '
        'xmlns:bldg="http://www.opengis.net/citygml/building/2.0" '
        'xmlns:gml="http://www.opengis.net/gml">'
        '<gml:boundedBy><gml:Envelope srsName="EPSG:32637"/></gml:boundedBy>'
        + "".join(member(b, p) for b, p in buildings)
        + "</core:CityModel>"
    )


def pos(x, y, d=10):
    pts = [(x, y), (x + d, y), (x + d, y + d), (x, y + d), (x, y)]
    return " ".join(f"{X0 + a} {Y0 + b} 0" for a, b in pts)


GOOD = feature("good", [square(0, 0)])

CASES = [
    # one malformed feature: it fails with its id and reason, the rest builds
    Case(
        "osm one-node way",
        {
            "a.osm": osm(
                osm_square(1, 10) + '<node id="99" lat="56.311" lon="38.131"/>'
                '<way id="2"><nd ref="99"/><tag k="building" v="yes"/></way>'
            )
        },
        "report",
        statuses={"way/1": "built", "way/2": "failed"},
    ),
    Case(
        "osm node with lat nan",
        {
            "a.osm": osm(
                osm_square(1, 10)
                + osm_square(2, 20, lon=38.14).replace('lat="56.31"', 'lat="nan"', 1)
            )
        },
        "report",
        statuses={"way/1": "built", "way/2": "failed"},
    ),
    Case(
        "cityjson vertex index out of range",
        {
            "a.city.json": cityjson(
                {"A": cj_building([[[0, 1, 2, 3]]]), "B": cj_building([[[0, 1, 2, 99]]])}, CJ_VERTS
            )
        },
        "report",
        statuses={"A": "built", "B": "failed"},
    ),
    Case(
        "cityjson negative vertex index",
        {
            "a.city.json": cityjson(
                {"A": cj_building([[[0, 1, 2, 3]]]), "B": cj_building([[[0, 1, 2, -1]]])}, CJ_VERTS
            )
        },
        "report",
        statuses={"A": "built", "B": ("failed", "vertex index")},
    ),
    Case(
        "cityjson wrong types",
        {
            "a.city.json": cityjson(
                {
                    "A": cj_building([[[0, 1, 2, 3]]]),
                    "B": cj_building("nonsense"),
                    "C": {"type": "Building", "geometry": [7]},
                    "D": {"type": "Building", "geometry": "x", "attributes": [1]},
                },
                CJ_VERTS,
            )
        },
        "report",
        statuses={"A": "built", "B": "failed", "C": "failed", "D": "failed"},
    ),
    Case(
        "cityjson deep nesting",
        {
            "a.city.json": cityjson(
                {
                    "A": cj_building([[[0, 1, 2, 3]]]),
                    "B": cj_building([[[0, 1, 2, 3]]], attributes={"x": "DEEP"}),
                },
                CJ_VERTS,
            ).replace('"DEEP"', "[" * 100000 + "]" * 100000)
        },
        "error",
        says="nested",
    ),
    Case(
        "cityjson missing keys",
        {
            "a.city.json": json.dumps(
                {
                    "type": "CityJSON",
                    "metadata": {"referenceSystem": "EPSG:32637"},
                    "CityObjects": {"A": {"type": "Building"}},
                }
            )
        },
        "error",
        says="nothing was built",
        statuses={"A": "failed"},
    ),
    Case(
        "citygml one bad posList",
        {"a.gml": citygml([("A", pos(0, 0)), ("B", "1 2 x 4 five"), ("C", pos(40, 0))])},
        "report",
        statuses={"A": "built", "B": "failed", "C": "built"},
    ),
    Case(
        "citygml srsDimension 0",
        {"a.gml": citygml([("A", pos(0, 0))], ' srsDimension="0"')},
        "error",
        says="nothing was built",
        statuses={"A": ("failed", "srsDimension")},
    ),
]


def _no_empty_outputs(report, out):
    """Nothing was built: the report is there, and no empty STEP, PNG or FCStd beside it."""
    assert report["summary"]["built"] == 0
    assert sorted(p.name for p in out.iterdir()) == ["report.json"]
    assert any("nothing was built" in n for n in report["notes"]), report["notes"]


def _lat_lon_as_metres():
    feats = [
        {
            "type": "Feature",
            "id": "ll",
            "properties": {"building": "yes"},
            "geometry": {
                "type": "Polygon",
                "coordinates": [
                    [
                        [38.13, 56.31],
                        [38.1302, 56.31],
                        [38.1302, 56.3102],
                        [38.13, 56.3102],
                        [38.13, 56.31],
                    ]
                ],
            },
        }
    ]
    return json.dumps({"type": "FeatureCollection", "crs": CRS, "features": feats})


CASES += [
    # nothing buildable: the report, no empty files, a clear error line
    Case(
        "only slivers",
        {"a.geojson": geojson([feature("s", [square(0, 0, 0.1)])])},
        "error",
        says="nothing was built",
        args=("--default-formats",),
    ),
    Case(
        "lat/lon declared as metres",
        {"a.geojson": _lat_lon_as_metres()},
        "error",
        says="nothing was built",
        args=("--default-formats",),
    ),
    Case(
        "no buildings",
        {"a.geojson": geojson([feature("n", [square(0, 0)], building="no")])},
        "error",
        says="nothing was built",
        args=("--default-formats",),
    ),
]


def _outdir_is_a_file(tmp_path, out):
    out.write_text("not a folder")


def _outdir_under_a_file(tmp_path, out):
    (tmp_path / "f").write_text("a file")


_HELD = []


def _outdir_locked(tmp_path, out):
    """A second run while a first holds the folder's lock (this test process holds it)."""
    import fcntl
    import os

    out.mkdir()
    fd = os.open(out / ".urbanwb.lock", os.O_CREAT | os.O_RDWR)
    fcntl.flock(fd, fcntl.LOCK_EX)
    _HELD.append(fd)


ONE = {"a.geojson": geojson([GOOD])}
LONG_ID = "x" * 300

CASES += [
    # the environment and the command line: one error line each
    Case("outdir is a file", ONE, "error", says="is a file", setup=_outdir_is_a_file),
    Case(
        "outdir under a file",
        ONE,
        "error",
        says="lies under a file",
        args=("-o", "f/out"),
        setup=_outdir_under_a_file,
    ),
    Case(
        "outdir cannot be made",
        ONE,
        "error",
        says="cannot make the output folder",
        args=("-o", "/proc/urbanwb-out"),
    ),
    Case(
        "outdir locked by another run",
        ONE,
        "error",
        says="another run is writing",
        setup=_outdir_locked,
    ),
    Case("input missing", {"missing.geojson": None}, "error", says="not found"),
    Case(
        "tile-size nan",
        ONE,
        "error",
        says="--tile-size must be a positive number",
        args=("--tile-size", "nan"),
    ),
    Case(
        "tile-size inf",
        ONE,
        "error",
        says="--tile-size must be a positive number",
        args=("--tile-size", "inf"),
    ),
    Case(
        "timeout nan",
        ONE,
        "error",
        says="--timeout must be a positive number",
        args=("--timeout", "nan"),
    ),
    Case(
        "storey-height negative",
        ONE,
        "error",
        says="--storey-height must be a positive",
        args=("--storey-height", "-3"),
    ),
    Case(
        "storey-height nan",
        ONE,
        "error",
        says="--storey-height must be a positive",
        args=("--storey-height", "nan"),
    ),
    Case("gis unknown name", ONE, "error", says="unknown GIS option", args=("--gis", "bogus=1")),
    Case("gis without =", ONE, "error", says="unknown GIS option", args=("--gis", "flat_tol_deg")),
    Case("gis nan", ONE, "error", says="needs a finite number", args=("--gis", "flat_tol_deg=nan")),
    Case("gis division", ONE, "error", says="is one of method", args=("--gis", "division=most")),
    Case(
        "plan png into a missing folder",
        ONE,
        "error",
        says="No such file or directory",
        command="plan",
        args=("--id", "good", "--png", "missing/dir/p.png"),
    ),
    Case(
        "variants of a 300-character id",
        {"a.geojson": geojson([feature(LONG_ID, [square(0, 0)])])},
        "variants",
        command="variants",
        args=("--id", LONG_ID, "-n", "2", "-o", "v", "--lod", "2"),
    ),
]


def _control_volume(report, out):
    """The 10 x 10 m control beside the outlier keeps its exact volume (10 x 10 x 6 m)."""
    control = next(e for e in report["buildings"] if e["id"] == "control")
    assert control["volume_m3"] == 600.0, control


CASES += [
    # one far outlier does not spoil the others' precision; it is refused with the distance
    Case(
        "outlier at 1e17 m",
        {
            "a.geojson": geojson(
                [
                    feature("control", [square(0, 0)], height=6),
                    {
                        "type": "Feature",
                        "id": "far",
                        "properties": {"building": "yes", "height": 6},
                        "geometry": {
                            "type": "Polygon",
                            "coordinates": [
                                [
                                    [1e17, 1e17],
                                    [1e17 + 10, 1e17],
                                    [1e17 + 10, 1e17 + 10],
                                    [1e17, 1e17],
                                ]
                            ],
                        },
                    },
                ]
            )
        },
        "report",
        statuses={"control": "built", "far": ("failed", "from the middle of the data")},
        check=_control_volume,
    ),
    Case(
        "coordinates of 1e300 only",
        {
            "a.geojson": geojson(
                [
                    {
                        "type": "Feature",
                        "id": "huge",
                        "properties": {"building": "yes"},
                        "geometry": {
                            "type": "Polygon",
                            "coordinates": [[[1e300, 0], [1e300, 1e300], [0, 1e300], [1e300, 0]]],
                        },
                    }
                ]
            )
        },
        "error",
        says="nothing was built",
    ),
]


def _wavy(n, r=30.0, amp=3.0, waves=7):
    """A closed ring of n vertices, a circle with waves on it: no round fit, no right angles."""
    import math

    pts = [
        [
            X0 + (r + amp * math.sin(waves * 2 * math.pi * k / n)) * math.cos(2 * math.pi * k / n),
            Y0 + (r + amp * math.sin(waves * 2 * math.pi * k / n)) * math.sin(2 * math.pi * k / n),
        ]
        for k in range(n)
    ]
    return pts + pts[:1]


CASES += [
    # runaway geometry in one process: capped, or stopped by the clock, at --jobs 1
    Case(
        "2000-vertex hipped footprint at --jobs 1",
        {
            "a.geojson": geojson(
                [
                    feature("wavy", [_wavy(2000)], **{"roof:shape": "hipped", "height": 12}),
                    feature("small", [square(100, 0)]),
                ]
            )
        },
        "report",
        statuses={"wavy": ("fallback", "straight skeleton"), "small": "built"},
        args=("--lod", "2"),
    ),
    Case(
        "a building past the timeout at --jobs 1",
        {
            "a.geojson": geojson(
                [
                    feature("slow", [_wavy(240)], **{"roof:shape": "hipped", "height": 12}),
                    feature("small", [square(100, 0)]),
                ]
            )
        },
        "report",
        statuses={"slow": ("failed", "longer than the timeout"), "small": "built"},
        args=("--lod", "2", "--timeout", "0.3"),
    ),
]


def _volume(fid, m3, warning=None):
    def check(report, out):
        e = next(e for e in report["buildings"] if e["id"] == fid)
        assert abs(e["volume_m3"] - m3) < 0.5, (e["volume_m3"], m3)
        if warning:
            assert any(warning in w for w in e["warnings"]), e["warnings"]

    return check


def _notes_once(report, out):
    e = next(e for e in report["buildings"] if e["id"] == "many")
    for text in [e.get("reason") or ""] + e["warnings"]:
        parts = [p for p in text.split("; ") if p]
        assert len(parts) == len(set(parts)), text[:300]


def _many_squares(n=500):
    polys = [[square(6 * (k % 25), 6 * (k // 25), 3.0)] for k in range(n)]
    return json.dumps(
        {
            "type": "FeatureCollection",
            "crs": CRS,
            "features": [
                {
                    "type": "Feature",
                    "id": "many",
                    "properties": {
                        "building": "yes",
                        "roof:shape": "half-hipped",
                        "building:levels": 1,
                    },
                    "geometry": {"type": "MultiPolygon", "coordinates": polys},
                }
            ],
        }
    )


def _huge_cityjson(tmp_path, out):
    """A CityJSON of 600 MiB that takes no disk (sparse): refused by its size, not read."""
    path = tmp_path / "big.city.json"
    with open(path, "wb") as f:
        f.write(b'{"type": "CityJSON", "CityObjects": {}, "vertices": []}')
        f.truncate(600 * 2**20)


GABLE_10x20 = [[X0, Y0], [X0 + 20, Y0], [X0 + 20, Y0 + 10], [X0, Y0 + 10], [X0, Y0]]

CASES += [
    Case(
        "roof:angle is the pitch",
        {
            "a.geojson": geojson(
                [
                    feature(
                        "g",
                        [GABLE_10x20],
                        **{"roof:shape": "gabled", "roof:angle": "45", "building:levels": 2},
                    )
                ]
            )
        },
        "report",
        statuses={"g": "built"},
        args=("--lod", "2"),
        check=_volume("g", 10 * 20 * 6 + 0.5 * 10 * 5 * 20),
    ),
    Case(
        "building:levels=0",
        {"a.geojson": geojson([feature("z", [square(0, 0)], **{"building:levels": "0"})])},
        "report",
        statuses={"z": "built"},
        check=_volume("z", 600, "give no height"),
    ),
    Case(
        "height 1e-320",
        {"a.geojson": geojson([feature("t", [square(0, 0)], height="1e-320")])},
        "report",
        statuses={"t": "built"},
        check=_volume("t", 600, "height from levels used"),
    ),
    Case(
        "osm way id twice",
        {"a.osm": osm(osm_square(1, 10) + osm_square(1, 20, lon=38.14))},
        "report",
        statuses={"way/1": "built"},
        check=lambda r, o: next(e for e in r["buildings"] if e["id"] == "way/1")["warnings"],
    ),
    Case(
        "500-part MultiPolygon: each note once",
        {"a.geojson": _many_squares()},
        "report",
        args=("--lod", "2"),
        check=_notes_once,
    ),
    Case(
        "CityJSON of 600 MiB",
        {"big.city.json": None},
        "error",
        says="split it",
        setup=_huge_cityjson,
    ),
]


CASES += [
    Case(
        "input is a folder",
        {"d/x.txt": "not a footprint file"},
        "error",
        says="is a folder",
        args=(),
    ),
    # with the progress bar on stderr, the error still has a line of its own
    Case(
        "error after the progress bar",
        {"a.geojson": geojson([feature("n", [square(0, 0)], building="no")])},
        "error",
        says="nothing was built",
        quiet=False,
    ),
]


def _nul_id_whole(report, out):
    """report.json keeps the id with a NUL whole, and its own line has its own solid's
    volume (FreeCAD's SourceId, a C string, holds it escaped: core.report.property_id)."""
    rows = {b["id"]: b for b in report["buildings"]}
    assert set(rows) == {"a\x00b", "a"}
    assert rows["a\x00b"]["volume_m3"] == 10 * 10 * 6 and rows["a"]["volume_m3"] == 10 * 10 * 9


NUL_VERTS = CJ_VERTS + [[20, 0, 0], [30, 0, 0], [30, 10, 0], [20, 10, 0]]

CASES += [
    Case(
        "feature id with a NUL byte",
        {
            "a.city.json": cityjson(
                {
                    "a\x00b": cj_building([[[0, 1, 2, 3]]], attributes={"measuredHeight": 6}),
                    "a": cj_building([[[4, 5, 6, 7]]], attributes={"measuredHeight": 9}),
                },
                NUL_VERTS,
            )
        },
        "report",
        statuses={"a\x00b": "built", "a": "built"},
        args=("--lod", "1"),
        check=_nul_id_whole,
    ),
]
