"""Why STEP goes through OCP's XCAF on every FreeCAD we support (README, "Which OCC writes
what"): FreeCAD's own headless STEP export keeps a product's name but not its colour. If a
FreeCAD ever writes colours headless, this fails, and its exporter can replace OCP there."""

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402


def test_freecads_headless_step_export_has_names_but_no_colours(tmp_path):
    import Import

    doc = FreeCAD.newDocument("WhichOcc")
    try:
        o = doc.addObject("Part::Feature", "B")
        o.Label = "way/1 building"
        o.Shape = Part.makeBox(1000, 1000, 1000)
        doc.recompute()
        path = str(tmp_path / "freecad.step")
        Import.export([o], path)
        text = open(path, encoding="latin-1").read()
    finally:
        FreeCAD.closeDocument(doc.Name)
    assert "PRODUCT('way/1 building'" in text
    assert "COLOUR_RGB" not in text  # ours, through OCP, has both (test_exports.py)
