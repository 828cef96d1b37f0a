"""The report and the document agree: each `built` or `fallback` entry has exactly one
object in the document with its id, whose solid has the entry's volume, and no object is
left without an entry."""

import pytest


def assert_one_solid_per_entry(doc, report):
    objs = {}
    for o in doc.Objects:
        if "BuildStatus" in o.PropertiesList:
            objs.setdefault(o.SourceId, []).append(o)
    made = [e for e in report.entries if e.status in ("built", "fallback")]
    for e in made:
        found = objs.get(e.id, [])
        assert len(found) == 1, f"{e.id}: {e.status} with {len(found)} objects"
        shape = found[0].Shape
        assert not shape.isNull() and shape.Solids, f"{e.id}: {e.status} without a solid"
        # volume_m3 is rounded to 1 dm3 and measured where the solid was checked; OCC's
        # integral over onions' B-spline faces differs by a few parts per million
        assert shape.Volume / 1e9 == pytest.approx(e.volume_m3, abs=2e-3, rel=1e-5), e.id
    ids = {e.id for e in made}
    stray = sorted(set(objs) - ids)
    assert stray == [], f"objects without a built entry: {stray[:5]}"
    return len(made)
