"""Real FreeCAD under Xvfb: activate the workbench, run Import on the sample, look at the view."""

import os
import shutil

import pytest
from clipped_sample import clip
from conftest import REPO
from freecad_window import run_in_window

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gui_smoke_script.py")


@pytest.mark.skipif(
    not shutil.which("freecad") or not shutil.which("xvfb-run"),
    reason="needs the freecad GUI and xvfb-run",
)
def test_import_command_in_a_real_window(tmp_path, artifacts):
    from UrbanWB import api

    # the monastery and its streets (about a sixth of the sample: parts, domes, hipped roofs)
    sample = str(tmp_path / "lavra-centre.osm")
    clip(os.path.join(REPO, "samples", "lavra-sp.osm"), sample)
    api.generate(sample, str(tmp_path / "batch"), formats=["fcstd"])
    shot = os.path.join(artifacts, "gui_import.png")
    if os.path.exists(shot):
        os.remove(shot)
    env = dict(
        os.environ,
        URBANWB_GUI_RESULT=str(tmp_path / "gui.json"),
        URBANWB_GUI_SAMPLE=sample,
        URBANWB_GUI_SHOT=shot,
        URBANWB_GUI_BATCH_FCSTD=str(tmp_path / "batch" / "lavra-centre.FCStd"),
        URBANWB_GUI_VARIANTS_ID="way/277555341",  # a hipped rectangle: its second is another set
        HOME=os.environ.get("HOME", "/root"),
    )
    result, r = run_in_window(SCRIPT, env, tmp_path / "gui.json", timeout=600)
    # saving, a saved copy and reopening left no red lines (one per object, before)
    assert result["report_view_errors"] == []
    for bad in ("not JSON serializable", "setAttr failed"):
        assert bad not in r.stdout + r.stderr
    assert result["reopened_buildings"] == result["buildings"]
    assert result["reopened_view_proxies"]
    assert result["workbench"] == "Urban"
    assert {
        "UrbanWB_Import",
        "UrbanWB_Generate",
        "UrbanWB_EditBuilding",
        "UrbanWB_Variants",
        "UrbanWB_Export",
        "UrbanWB_Report",
        "UrbanWB_ExpandTree",
        "UrbanWB_CollapseTree",
    } <= set(result["commands"])
    # the Import task panel: detected CRS, a preview of the first features and the fields used
    ip = result["import_panel"]
    assert ip["dialog"] and ip["crs"] == "EPSG:4326" and ip["rows"] == 5 and ip["mapping"] == "osm"
    assert "roof_shape ← roof:shape" in ip["feeds"] and "height ← height" in ip["feeds"]
    assert result["import_options"]["lod"] == "2" and result["import_undoable"]
    # a city under the preference's threshold imports as CAD trees
    assert result["import_options"]["tree"] == "True"
    assert result["tree_buildings"] >= 100 and result["tree_wedges"] >= 1
    for key in (
        "collapse_active",
        "expand_inactive",
        "tree_view_shows_box1",
        "tree_box_edit_grew",
        "tree_box_edit_undone",
        "tree_collapsed",
        "tree_collapse_undone",
    ):
        assert result[key], (key, {k: v for k, v in result.items() if k.startswith("tree")})
    _assert_longer_in_the_view(*result["tree_shots"])
    # Edit building: live preview, Cancel restores, OK applies, undo restores
    for key in (
        "edit_active",
        "edit_preview_grew",
        "edit_cancel_restored",
        "edit_applied",
        "edit_undone",
        "edit_box_preview",
        "edit_box_applied",
        "edit_box_undone",
        "generated_l3",
        "generate_undone",
        "report_active",
        "report_click_selects",
        "prefs_saved",
        "prefs_feed_import",
        "prefs_dialog_closed",
    ):
        assert result[key], (key, result.get("edit_state"), result.get("edit_box_state"))
    assert result["edit_box_rows"][:2] == ["Box1", "Box2"]
    assert result["report_rows"] > 0
    # the panels fit the Combo View's default width; the report shows many whole reasons
    assert result["import_panel_fits"][0], result["import_panel_fits"]
    assert result["report_panel_fits"][0], result["report_panel_fits"]
    assert result["report_rows_shown"] >= min(12, result["report_rows"])
    why, shown = result["report_details"]
    assert why and why in shown
    # a building's part: drawn and picked in place of its outline, edited like a building
    assert not result["outline_drawn"] and result["parts_drawn"]
    hit, parts, _outline = result["click_picks"]
    assert hit in parts, result["click_picks"]  # a part, not the outline lying on them
    assert result["edit_part_active"] and result["part_panel_title"].startswith("Edit part")
    assert all(result["part_edited"]), result["part_edited"]
    assert "parts carry this building's shape" in result["outline_note"]
    assert result["icons"]
    # the toolbar's Export wrote the whole city; File > Export lists our four formats
    ex = result["exports"]
    assert result["export_active"] and ex[".ifc"] and ex[".glb"] and ex[".step"]
    assert ex["ifc_buildings"] == result["top_buildings"] >= 50
    assert result["export_types"] == ["glb", "ifc", "json", "step", "stp"]
    assert result["variants_active"] and result["variant_applied"] and result["variants_removed"]
    assert result["variants_inactive_without_selection"]
    # the Variants panel: framed, the picked one highlighted, Cancel leaves nothing behind
    assert result["variants_alone"] == []  # the city is hidden while they are compared
    assert result["variants_framed"], result["variants_on_screen"]
    first, then, c0, c2 = result["variants_highlight"]
    assert first == [c0] and then == [c2], result["variants_highlight"]
    assert all(result["variants_cancel_clean"]), result["variants_cancel_clean"]
    assert result["deps"] and result["valid"] and result["visible"] and result["view_proxies"]
    assert result["buildings"] >= 150  # buildings and parts
    assert result["roads"] >= 80 and result["roads_visible"]
    assert result["batch_buildings"] == result["buildings"]
    assert result["batch_fitted"][0], result["batch_fitted"]  # opened: the view fits the city
    assert result["batch_visible"] and result["batch_view_proxies"] and result["batch_coloured"]
    # and the colours show: the batch's city opened in the window has red-brown roofs
    share = _roof_share(result["batch_shot"])
    assert share > 0.005, f"only {share:.2%} of the opened batch city's view is roof-coloured"
    # The screenshot shows a city: plenty of non-white pixels in the middle of the view.
    import matplotlib.image as mpimg

    img = mpimg.imread(shot)[..., :3]
    h, w = img.shape[:2]
    centre = img[h // 4 : 3 * h // 4, w // 4 : 3 * w // 4]
    drawn = (centre.sum(axis=2) < 2.8).mean()
    assert drawn > 0.05, f"only {drawn:.1%} of the view's centre is drawn"
    # The whole window as the X server shows it: the 3-D view (right of the tree) holds the
    # city, i.e. many pixels away from each row's background colour (a vertical gradient).
    import numpy as np

    win = mpimg.imread(shot.replace(".png", "_window.png"))[..., :3]
    h, w = win.shape[:2]
    view = win[h // 6 : 5 * h // 6, int(w * 0.3) : int(w * 0.95)]
    background = np.median(view, axis=1, keepdims=True)
    differs = (np.abs(view - background).sum(axis=2) > 0.15).mean()
    assert differs > 0.05, f"only {differs:.1%} of the window's 3-D view shows the city"


def _roof_share(path, colour=None):
    """The share of the window's 3-D view in a roof colour, lit or in shade (the same hue:
    far from the grey-blue background, the beige walls and FreeCAD's grey); without a
    `colour`, in the red-browns of most of Lavra's roofs."""
    import matplotlib.image as mpimg
    import numpy as np

    img = mpimg.imread(path)[..., :3]
    h, w = img.shape[:2]
    view = img[h // 8 : 7 * h // 8, int(w * 0.3) : int(w * 0.97)].reshape(-1, 3)
    if colour is None:
        r, g, b = view[:, 0], view[:, 1], view[:, 2]
        return float(((r > g + 0.12) & (r > b + 0.12)).mean())
    c = np.asarray(colour[:3], float)
    norm = np.linalg.norm(view, axis=1) * np.linalg.norm(c)
    same_hue = (view @ c) > 0.99 * np.maximum(norm, 1e-9)
    saturated = view.max(axis=1) - view.min(axis=1) > 0.1
    return float((same_hue & saturated).mean())


def _assert_longer_in_the_view(before, after):
    """Box1 5 m longer: more of the window's 3-D view shows the roof's colour (a grey view,
    or colours left on the old faces, shows less). The roof's colour is read off the
    pictures: the saturated colour of what appeared where the two differ (the property's
    colour is not what FreeCAD 1.0 draws, lit)."""
    import matplotlib.image as mpimg
    import numpy as np

    a, b = (mpimg.imread(p)[..., :3] for p in (before, after))
    changed = np.abs(a - b).sum(axis=2) > 0.1
    saturated = b.max(axis=2) - b.min(axis=2) > 0.15
    grown = b[changed & saturated]
    assert len(grown) > 100, f"the edit changed {changed.sum()} pixels, {len(grown)} coloured"
    colour = np.median(grown, axis=0)
    sa, sb = _roof_share(before, colour), _roof_share(after, colour)
    assert sa > 0.01, f"only {sa:.2%} of the view is roof-coloured before the edit"
    assert sb > sa * 1.05, f"the longer Box1 did not show: {sa:.2%} -> {sb:.2%} roof pixels"
