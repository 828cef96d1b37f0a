import json

import pytest

from UrbanWB.core.attributes import DEFAULTS, resolve
from UrbanWB.core.mapping import MappingError, load_mapping, mapping_from_dict

OSM = load_mapping("osm")


def test_osm_height_wins_and_storeys_follow():
    r = resolve({"building": "house", "height": "9", "roof:height": "3"}, OSM)
    assert r.heights.height == 9.0 and r.heights.roof_height == 3.0
    assert r.heights.storeys == 2  # (9 - 3) / 3
    assert "storeys" in r.defaulted and "height" not in r.defaulted
    assert r.building_type == "house"


def test_levels_give_height_and_min_level_gives_base():
    r = resolve({"building:levels": "4.5", "building:min_level": "1", "roof:levels": "1"}, OSM)
    assert r.heights.min_height == 3.0
    assert r.heights.height == pytest.approx(3.0 + 4.5 * 3.0 + 3.0)
    assert r.warnings == []


def test_defaults_are_reported():
    r = resolve({"building": "yes"}, OSM)
    assert r.heights.height == DEFAULTS["storeys"] * DEFAULTS["storey_height"]
    assert {"levels", "height", "roof_shape", "min_height"} <= set(r.defaulted)
    assert r.roof_shape == "flat"


@pytest.mark.parametrize(
    "attrs",
    [
        {"height": "abc"},
        {"height": "-5"},
        {"building:levels": "abc"},
        {"height": "99999"},
        {"roof:shape": "spaceship"},
        {"building:colour": "no idea"},
        {"roof:orientation": "diagonal"},
    ],
)
def test_bad_values_warn_and_default(attrs):
    r = resolve(dict(attrs, building="yes"), OSM)
    assert r.warnings, attrs
    assert r.heights.height > 0


def test_roof_synonyms_and_plateau_codes():
    assert resolve({"roof:shape": "shed"}, OSM).roof_shape == "skillion"
    plateau = load_mapping("plateau")
    r = resolve({"measuredHeight": "12.3", "storeysAboveGround": "9999", "roofType": "2"}, plateau)
    assert r.roof_shape == "hipped" and r.heights.height == 12.3
    assert "storeys" in r.defaulted  # 9999 is PLATEAU's "unknown"
    adv = load_mapping("adv")
    assert resolve({"roofType": "3100", "measuredHeight": "8"}, adv).roof_shape == "gabled"


def test_mapping_validation_names_the_problem(tmp_path):
    with pytest.raises(MappingError, match="unknown parameter 'hight'"):
        mapping_from_dict({"fields": {"hight": ["h"]}})
    with pytest.raises(MappingError, match="non-empty"):
        mapping_from_dict({"fields": {}})
    bad = tmp_path / "m.json"
    bad.write_text("{not json")
    with pytest.raises(MappingError, match="not valid JSON"):
        load_mapping(str(bad))
    with pytest.raises(MappingError, match="not found"):
        load_mapping("no_such_mapping")


def test_generic_template_is_a_valid_mapping(tmp_path):
    m = load_mapping("generic")
    own = tmp_path / "mine.json"
    data = {
        "fields": {"height": ["HOEHE"], "roof_shape": ["DACH"]},
        "codes": {"roof_shape": {"SD": "gabled"}},
    }
    own.write_text(json.dumps(data))
    r = resolve({"HOEHE": "11", "DACH": "SD"}, load_mapping(str(own)))
    assert r.heights.height == 11 and r.roof_shape == "gabled"
    assert "height" in m.fields
