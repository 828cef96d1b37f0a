"""A small test city in EPSG:25832 (far from the origin on purpose), as GeoJSON features:
a gabled house, a hipped L, a domed tower, a courtyard block, a shed and a building with two
parts. The export and CAD-tree tests build it."""

import json
import math

E0, N0 = 362000.0, 5621000.0  # EPSG:25832, far from the origin on purpose


def _rect(x, y, w, h):
    return [
        [
            [E0 + x, N0 + y],
            [E0 + x + w, N0 + y],
            [E0 + x + w, N0 + y + h],
            [E0 + x, N0 + y + h],
            [E0 + x, N0 + y],
        ]
    ]


def _circle(x, y, r, n=64):
    ring = [
        [E0 + x + r * math.cos(2 * math.pi * k / n), N0 + y + r * math.sin(2 * math.pi * k / n)]
        for k in range(n)
    ]
    return [ring + ring[:1]]


def _feature(fid, coords, **props):
    return {
        "type": "Feature",
        "id": fid,
        "properties": dict(props, id=fid),
        "geometry": {"type": "Polygon", "coordinates": coords},
    }


CITY = [
    _feature(
        "house",
        _rect(0, 0, 12, 8),
        building="house",
        **{"roof:shape": "gabled", "building:levels": 2},
    ),
    _feature(
        "ell",
        [
            [
                [E0 + 30, N0],
                [E0 + 50, N0],
                [E0 + 50, N0 + 8],
                [E0 + 38, N0 + 8],
                [E0 + 38, N0 + 20],
                [E0 + 30, N0 + 20],
                [E0 + 30, N0],
            ]
        ],
        building="apartments",
        **{"roof:shape": "hipped", "building:levels": 3},
    ),
    _feature(
        "tower", _circle(70, 10, 6), building="yes", **{"roof:shape": "dome", "building:levels": 2}
    ),
    _feature(
        "court",
        [_rect(0, 40, 30, 30)[0], _rect(8, 48, 14, 14)[0][::-1]],
        building="apartments",
        **{"roof:shape": "flat", "building:levels": 4},
    ),
    _feature(
        "shed",
        _rect(40, 40, 10, 6),
        building="industrial",
        **{"roof:shape": "skillion", "building:levels": 1},
    ),
    _feature("main", _rect(60, 40, 20, 10), building="yes", **{"building:levels": 2}),
    _feature(
        "main-west",
        _rect(60, 40, 10, 10),
        **{"building:part": "yes", "roof:shape": "gabled", "building:levels": 2},
    ),
    _feature(
        "main-east",
        _rect(70, 40, 10, 10),
        **{"building:part": "yes", "roof:shape": "flat", "building:levels": 4},
    ),
]


def write_city(path, features=None):
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features or CITY}))
    return str(path)


# An L house: Box1 20 x 8 m with its ridge along x, Box2 a wing as wide out of its west
# end and longer than wide, so that the two ridges cross at one height.
L_HOUSE = [
    [
        [E0 + 0, N0 + 0],
        [E0 + 20, N0 + 0],
        [E0 + 20, N0 + 8],
        [E0 + 8, N0 + 8],
        [E0 + 8, N0 + 18],
        [E0 + 0, N0 + 18],
        [E0 + 0, N0 + 0],
    ]
]


def write_l_house(path):
    """The gabled L house of two storeys, as a GeoJSON file."""
    return write_city(
        path,
        [
            _feature(
                "l", L_HOUSE, building="house", **{"roof:shape": "gabled", "building:levels": 2}
            )
        ],
    )
