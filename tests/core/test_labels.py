"""Tree labels (issue 19): the source's name, else a readable type and the id."""

from types import SimpleNamespace

from UrbanWB.core.labels import kind_word, label_of
from UrbanWB.core.model import ROLE_BUILDING, ROLE_PART


def _spec(id_, role=ROLE_BUILDING, building_type="yes", **attrs):
    return SimpleNamespace(id=id_, role=role, building_type=building_type, attrs=attrs)


def test_the_name_wins_and_its_spaces_are_tidied():
    assert label_of(_spec("relation/11168125", name="  Bolshoi\tTheatre ")) == "Bolshoi Theatre"


def test_without_a_name_a_readable_type_and_the_id():
    assert label_of(_spec("way/1", building_type="church")) == "Church way/1"
    assert label_of(_spec("way/2", building_type="retail_shop")) == "Retail shop way/2"
    assert label_of(_spec("way/3")) == "Building way/3"
    assert label_of(_spec("way/4", ROLE_PART, "yes")) == "Part way/4"
    assert label_of(_spec("way/5", ROLE_PART, "roof")) == "Roof part way/5"


def test_codes_are_not_words():
    # ADV's function codes and the like say nothing to a reader: "Building" instead
    assert kind_word("31001_1010", ROLE_BUILDING) == "Building"
    assert kind_word("", ROLE_BUILDING) == "Building"
    assert kind_word(None, ROLE_PART) == "Part"
    assert kind_word("1", ROLE_BUILDING) == "Building"
