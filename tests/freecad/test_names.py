"""make/names.py: a city's names and labels found in constant time, unique as FreeCAD makes
them, and the user's DuplicateLabels setting back afterwards."""

import FreeCAD
import pytest

from UrbanWB.make.names import add_object, bulk, set_label

PARAMS = "User parameter:BaseApp/Preferences/Document"


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("Names")
    yield d
    FreeCAD.closeDocument(d.Name)


@pytest.mark.parametrize("user_allows_repeats", [False, True])
def test_names_and_labels_stay_unique_and_the_setting_comes_back(doc, user_allows_repeats):
    params = FreeCAD.ParamGet(PARAMS)
    before = params.GetBool("DuplicateLabels", False)
    params.SetBool("DuplicateLabels", user_allows_repeats)
    try:
        first = doc.addObject("Part::Feature", "Building")
        first.Label = "House"
        doc.addObject("Part::Feature", "Building001")
        with bulk(doc):
            assert params.GetBool("DuplicateLabels", False)  # FreeCAD's scan is off
            made = [add_object(doc, "Part::Feature", "Building") for _ in range(3)]
            for o in made:
                set_label(o, "House")
            with bulk(doc):  # nested: the outer block holds
                made.append(add_object(doc, "Part::Feature", "Building"))
                set_label(made[-1], "House")
        assert params.GetBool("DuplicateLabels", False) == user_allows_repeats
        names = [o.Name for o in doc.Objects]
        assert len(set(names)) == len(names) == 6
        assert [o.Name for o in made] == [
            "Building002",
            "Building003",
            "Building004",
            "Building005",
        ]
        labels = [o.Label for o in [first] + made]
        if user_allows_repeats:
            assert labels == ["House"] * 5
        else:
            assert labels == ["House", "House001", "House002", "House003", "House004"]
        # outside bulk, FreeCAD's own rules again
        late = doc.addObject("Part::Feature", "Building")
        late.Label = "House"
        assert (late.Label == "House") == user_allows_repeats
    finally:
        params.SetBool("DuplicateLabels", before)


def test_the_setting_comes_back_when_the_block_fails(doc):
    params = FreeCAD.ParamGet(PARAMS)
    before = params.GetBool("DuplicateLabels", False)
    with pytest.raises(RuntimeError):
        with bulk(doc):
            add_object(doc, "Part::Feature", "Building")
            raise RuntimeError("a build that stops half-way")
    assert params.GetBool("DuplicateLabels", False) == before
    set_label(doc.Objects[0], "plain")  # no bulk left over for this document
    assert doc.Objects[0].Label == "plain"
