"""Colours that show on every path that makes or changes buildings (issue 19): import with no
document, into an existing one, a second import into it, level 3, Generate at level 3, an
edit, and opening a batch file. Each picture of the 3-D view (axonometric, Fit All) holds at
least four distinct building colours; the grey of FreeCAD's default shows none."""

import colorsys
import os
import shutil

import numpy as np
import pytest
from clipped_sample import clip
from conftest import REPO
from freecad_window import run_in_window

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "colour_paths_script.py")
PATHS = (
    "import_new_document",
    "import_existing_document",
    "second_import",
    "import_level_3",
    "generate_level_3",
    "edit",
    "open_batch_file",
)


def colours_in(path, min_share=0.001):
    """Distinct colours of a picture: hue bins of 20 degrees among the saturated pixels
    (saturation at least 0.15: FreeCAD's grey, the white background and the black edges
    have none), each counted where it covers at least `min_share` of the drawn pixels."""
    import matplotlib.image as mpimg

    img = mpimg.imread(path)[..., :3].reshape(-1, 3).astype(float)
    drawn = img[img.sum(axis=1) < 2.9]  # not the white background
    if not len(drawn):
        return 0, 0.0
    hsv = np.array([colorsys.rgb_to_hsv(*p) for p in drawn[:: max(1, len(drawn) // 40000)]])
    saturated = hsv[(hsv[:, 1] >= 0.15) & (hsv[:, 2] >= 0.15)]
    if not len(saturated):
        return 0, 0.0
    bins = np.bincount((saturated[:, 0] * 18).astype(int) % 18, minlength=18) / len(hsv)
    return int((bins >= min_share).sum()), float(len(saturated) / len(hsv))


def test_grey_shows_no_building_colours(tmp_path):
    """The measure can fail: FreeCAD's default grey on white has no colour at all."""
    import matplotlib.image as mpimg

    img = np.ones((100, 100, 3))
    img[20:80, 20:80] = 0.8  # the grey of an uncoloured Part feature
    img[30:70, 30:70] = 0.55  # its shaded side
    mpimg.imsave(tmp_path / "grey.png", img)
    assert colours_in(tmp_path / "grey.png")[0] == 0
    img[20:50, 20:80] = (0.8, 0.2, 0.15)  # a red roof, a beige wall, a green dome
    img[50:80, 20:50] = (0.9, 0.82, 0.6)
    img[50:80, 50:80] = (0.2, 0.6, 0.3)
    mpimg.imsave(tmp_path / "coloured.png", img)
    assert colours_in(tmp_path / "coloured.png")[0] == 3


@pytest.mark.gui
@pytest.mark.skipif(
    not shutil.which("freecad") or not shutil.which("xvfb-run"),
    reason="needs the freecad GUI and xvfb-run",
)
def test_every_path_shows_the_building_colours(tmp_path, artifacts):
    from UrbanWB import api

    sample = str(tmp_path / "lavra-centre.osm")  # the monastery and its streets
    clip(os.path.join(REPO, "samples", "lavra-sp.osm"), sample)
    api.generate(sample, str(tmp_path / "batch"), formats=["fcstd"])
    env = dict(
        os.environ,
        URBANWB_GUI_RESULT=str(tmp_path / "colours.json"),
        URBANWB_GUI_SAMPLE=sample,
        URBANWB_GUI_SHOTS=str(artifacts),
        URBANWB_GUI_BATCH_FCSTD=str(tmp_path / "batch" / "lavra-centre.FCStd"),
    )
    result, _ = run_in_window(SCRIPT, env, tmp_path / "colours.json")
    assert set(result["shots"]) == set(PATHS)
    found = {name: colours_in(p) for name, p in result["shots"].items()}
    for name in PATHS:
        n, share = found[name]
        assert result["faces_coloured"][name] == 1.0, (name, result["faces_coloured"])
        assert n >= 4, f"{name}: {n} building colours ({share:.1%} coloured pixels): {found}"
    assert result["edited_blue"]
    # Generate took the monastery's core to level 3, as the level-3 import built it
    assert result["generated_level_3"] >= 50
    assert result["level_3_after_generate"] == result["generated_level_3"]
