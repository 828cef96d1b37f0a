"""The roof-type registry: a roof type registered from here, with its own solid function,
builds through the ordinary paths (BuildParams, the attribute resolver, the Building's
RoofShape, recompute) without any edit to the builders; and the built-in table says what
the builders do."""

import json

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

import shapely  # noqa: E402
from shapely.geometry import box  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.cad.build import build_shape  # noqa: E402
from UrbanWB.cad.level1 import block  # noqa: E402
from UrbanWB.cad.level2 import Roofed  # noqa: E402
from UrbanWB.cad.solids import prism, solid_problems  # noqa: E402
from UrbanWB.core.attributes import normalise_roof_shape  # noqa: E402
from UrbanWB.core.build_params import BuildParams, parameter_values  # noqa: E402
from UrbanWB.core.roofs import types as roof_types  # noqa: E402


def _stepped(p):
    """A toy roof: the body to one metre under the top, then a storey set back by 1 m."""
    body = block(p.but(top=p.top - 1.0))
    inner = shapely.from_wkt(p.footprint).buffer(-1.0, join_style="mitre")
    solid = body.fuse(prism(inner, p.top - 1.0, p.top)).removeSplitter()
    return Roofed(solid, None, p.top - 1.0, None)


@pytest.fixture
def stepped():
    rt = roof_types.register(
        roof_types.RoofType("stepped", "none", synonyms=("set_back",), solid=_stepped)
    )
    yield rt
    roof_types.unregister("stepped")


def _params(shape, detail=2):
    pset, error = parameter_values()
    assert error is None
    return BuildParams(
        footprint=box(0, 0, 12, 8).wkt,
        footprint_class="rectangle",
        base=0.0,
        top=7.0,
        roof_height=0.0,
        storeys=2,
        storey_height=3.0,
        roof_shape=shape,
        detail=detail,
        pset=pset,
    )


def test_a_registered_roof_type_builds_without_editing_the_builder(stepped):
    r = build_shape(_params("stepped"))
    assert r.status == "built" and r.note is None
    assert solid_problems(r.shape) == []
    assert r.shape.Volume == pytest.approx((12 * 8 * 6 + 10 * 6 * 1) * 1e9, rel=1e-9)
    assert normalise_roof_shape("Set back") == ("stepped", None)
    assert "stepped" in roof_types.names()


def test_a_registered_roof_type_in_a_document_and_after_recompute(stepped, tmp_path):
    x0, y0 = 500000.0, 6240000.0
    ring = [[x0, y0], [x0 + 12, y0], [x0 + 12, y0 + 8], [x0, y0 + 8], [x0, y0]]
    path = tmp_path / "m.geojson"
    path.write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32637"}},
                "features": [
                    {
                        "type": "Feature",
                        "id": "s",
                        "geometry": {"type": "Polygon", "coordinates": [ring]},
                        "properties": {"building": "yes", "height": 7, "roof:shape": "stepped"},
                    }
                ],
            }
        )
    )
    doc = FreeCAD.newDocument("Registry")
    try:
        city, report = api.import_footprints(str(path), doc, lod=2, jobs=1)
        b = api.city_buildings(city)[0]
        assert b.RoofShape == "stepped" and b.BuildStatus == "built"
        volume = (12 * 8 * 6 + 10 * 6 * 1) * 1e9
        assert b.Shape.Volume == pytest.approx(volume, rel=1e-9)
        b.Height = 9000.0  # the plug-in follows the Building's parameters
        doc.recompute()
        assert b.Shape.Volume == pytest.approx((12 * 8 * 8 + 10 * 6 * 1) * 1e9, rel=1e-9)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_types_known_but_not_built_give_a_flat_roof_with_the_reason():
    r = build_shape(_params("sawtooth"))
    assert r.status == "fallback" and "sawtooth roofs are not built yet" in r.note
    assert r.shape.Volume == pytest.approx(12 * 8 * 7 * 1e9, rel=1e-9)


def test_the_built_in_table_is_what_the_builders_use():
    assert set(roof_types.with_pieces("wedge")) == {"gabled", "hipped", "skillion", "pyramidal"}
    assert set(roof_types.with_pieces("profile")) == {"gambrel", "mansard", "saltbox", "round"}
    assert set(roof_types.from_skeleton()) == {
        "gabled",
        "hipped",
        "half-hipped",
        "skillion",
        "pyramidal",
    }
    for name in roof_types.names():
        rt = roof_types.get(name)
        assert (rt.default_pitch_deg is not None) == (rt.family == "pitched"), name
        assert (rt.rise_ratio is not None) == (rt.family == "revolved"), name
    # every built-in shape builds at level 2: its own roof, or flat with the reason
    for name in roof_types.names():
        r = build_shape(_params(name))
        assert r.shape is not None and not r.problems, name
        assert (r.status == "fallback") == (roof_types.get(name).family == "none"), (name, r.note)
