"""Documents saved by earlier versions still open and rebuild: tests/data/lavra-9da251f.FCStd
was written by commit 9da251f (before the layers were reorganised) with 12 Lavra buildings
at level 2, one of them at level 3, and 6 roads. Its objects name UrbanWB.objects.* and
UrbanWB.gui.view_providers; opened now, every object recomputes to the solid it was saved
with (the level-3 one's walls now cut storey by storey and bay by bay: the same volume, and
the faces where the storeys and bays meet; a hipped building of several boxes now takes the
straight skeleton's roof, which holds the boxes' roofs and fills their gutters)."""

import os
import shutil

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from conftest import REPO  # noqa: E402

from UrbanWB.cad.level3 import level3_parts  # noqa: E402
from UrbanWB.core.detail.facade import bay_cuts  # noqa: E402
from UrbanWB.objects.building import params_of  # noqa: E402

SAVED = os.path.join(REPO, "tests", "data", "lavra-9da251f.FCStd")


def test_a_document_saved_by_an_earlier_version_opens_and_recomputes_the_same(tmp_path):
    path = tmp_path / "old.FCStd"
    shutil.copy(SAVED, path)
    doc = FreeCAD.openDocument(str(path))
    try:
        buildings = [o for o in doc.Objects if "BuildStatus" in o.PropertiesList]
        roads = [o for o in doc.Objects if "Highway" in o.PropertiesList]
        assert len(buildings) == 12 and len(roads) == 6
        assert {type(o.Proxy).__module__ for o in buildings} == {"UrbanWB.objects.building"}
        saved = {
            o.SourceId: (o.BuildStatus, o.Shape.Volume, len(o.Shape.Faces), o.Detail)
            for o in buildings
        }
        saved.update({r.SourceId: (None, r.Shape.Volume, len(r.Shape.Faces), None) for r in roads})
        assert [d for _, _, _, d in saved.values()].count(3) == 1
        for o in buildings + roads:
            o.touch()
        doc.recompute()
        for o in buildings:
            status, volume, faces, _ = saved[o.SourceId]
            assert o.BuildStatus == status, o.SourceId
            assert o.Shape.isValid(), o.SourceId
            if o.RoofShape == "hipped" and len(o.Pieces) > 1:
                # since then hipped boxes of one eave are the straight skeleton's roof (the
                # boxes left a gutter where a hip met the main slopes, tests/freecad/
                # test_oracle.py); each box's hipped roof lies under it, so it only grows
                assert o.Shape.Volume > volume * (1 + 1e-6), o.SourceId
                continue
            assert o.Shape.Volume == pytest.approx(volume, rel=1e-6), o.SourceId
            if o.Detail == 3:  # since then the walls go storey by storey and bay by bay
                plan = level3_parts(params_of(o)).plan  # (but for the plain ends of a
                for piece in plan.pieces:  # facade of bays): each is a slab more, of 6 faces
                    spans = {(w.s0, w.s1) for w in plan.windows if w.a == piece.a}
                    cuts = bay_cuts(piece.s_lo, piece.s_hi, spans)
                    plain = sum(
                        len(cuts) > 2 and not any(a < s1 and s0 < b for s0, s1 in spans)
                        for a, b in zip(cuts, cuts[1:])
                    )
                    pieces = len(plan.bands) * (len(cuts) - 1 - plain) + plain
                    faces += 6 * (pieces - 1)
                assert len(plan.bands) > 1
            assert len(o.Shape.Faces) == faces, o.SourceId
        for r in roads:
            assert r.Shape.Volume == pytest.approx(saved[r.SourceId][1], rel=1e-6)
    finally:
        FreeCAD.closeDocument(doc.Name)
