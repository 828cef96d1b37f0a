"""Every shared dataset: the report accounts for every input feature, once, with a reason
for everything not built, and footprints come back to their projected coordinates."""

import numpy as np
import pytest
import shapely
from conftest import SHARED_DATASETS, shared

from UrbanWB.core.plan import plan_city
from UrbanWB.core.report import STATUSES
from UrbanWB.readers import read_features


@pytest.mark.slow
@pytest.mark.parametrize("rel", sorted(SHARED_DATASETS))
def test_report_accounts_for_every_feature(rel):
    path = shared(rel)
    read = read_features(path, crs=SHARED_DATASETS[rel])
    n_features = len(read.features)
    plan = plan_city(read, path)
    entries = plan.report.entries
    assert len(entries) == n_features
    assert len({e.id for e in entries}) == n_features
    assert all(e.status in STATUSES for e in entries)
    assert all(e.reason for e in entries if e.status != "built")
    summary = plan.report.summary()
    assert sum(summary[s] for s in STATUSES) == n_features
    assert summary["built"] > 0.8 * n_features
    # Every built entry is either a top-level building or a part hanging below one.
    top = {s.id for s in plan.buildings}
    parts = {p.id for s in plan.buildings for p in s.parts}
    built = {e.id for e in entries if e.status == "built"}
    assert built == top | parts


def test_footprints_round_trip_to_projected_coordinates():
    path = shared("nrw-lod2/LoD2_32_326_5727_1_NW.gml")
    read = read_features(path)
    plan = plan_city(read, path)
    geo = plan.georeference
    assert geo.crs == "EPSG:25832"
    assert 300_000 < geo.origin_e < 400_000 and 5_000_000 < geo.origin_n < 6_000_000
    source = {f.id: f for f in read.features}
    worst = 0.0
    checked = 0
    for spec in plan.specs_by_id.values():
        if not source[spec.id].polygons:  # a building made of parts: its outline is their union
            continue
        checked += 1
        geom = shapely.from_wkt(spec.footprint_wkt)
        local = np.array(
            geom.exterior.coords if geom.geom_type == "Polygon" else geom.geoms[0].exterior.coords
        )
        back = local + (geo.origin_e, geo.origin_n)
        src = np.vstack([np.asarray(r) for poly in source[spec.id].polygons for r in poly])
        # each vertex we keep is within 1 mm of a vertex of the source footprint
        d = np.min(np.linalg.norm(back[:, None, :] - src[None, :, :], axis=2), axis=1)
        worst = max(worst, float(d.max()))
    assert checked > 200 and worst < 1e-3


def test_geographic_sources_are_projected_to_utm():
    plan = plan_city(read_features(shared("plateau/53392633_bldg_6697_2_op.gml")))
    assert plan.georeference.crs == "EPSG:6691"  # JGD2011 / UTM zone 54N
    assert plan.georeference.source_crs == "EPSG:6668"
    areas = [s.area_m2 for s in plan.buildings]
    assert min(areas) > 1 and max(areas) < 1e5  # metres, not degrees
