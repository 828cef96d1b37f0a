"""tools/step_census.py, which docs/step-size.md's tables come from."""

import os
import sys

from conftest import REPO

sys.path.insert(0, os.path.join(REPO, "tools"))
from step_census import census  # noqa: E402

TEXT = """ISO-10303-21;
HEADER;
ENDSEC;
DATA;
#1 = PRODUCT('way/1 Walls','way/1 Walls','',(#9));
#2 = PRODUCT_DEFINITION_FORMATION('','',#1);
#3 = PRODUCT_DEFINITION('design','',#2,#10);
#4 = PRODUCT_DEFINITION_SHAPE('','',#3);
#5 = SHAPE_DEFINITION_REPRESENTATION(#4,#6);
#6 = ADVANCED_BREP_SHAPE_REPRESENTATION('',(#7),#11);
#7 = MANIFOLD_SOLID_BREP('',#8);
#8 = CARTESIAN_POINT('',(0.,0.,0.));
#9 = PRODUCT_CONTEXT('',#12,'mechanical');
#10 = PRODUCT_DEFINITION_CONTEXT('part definition',#12,'design');
#11 = ( GEOMETRIC_REPRESENTATION_CONTEXT(3) REPRESENTATION_CONTEXT('','') );
#12 = APPLICATION_CONTEXT('');
#13 = PCURVE('',#8,#8);
ENDSEC;
END-ISO-10303-21;
"""


def test_bytes_by_kind_and_by_part_add_up():
    c = census(TEXT)
    assert c["entities"] == 13
    assert c["count"]["CARTESIAN_POINT"] == 1
    assert c["count"]["(GEOMETRIC_REPRESENTATION_CONTEXT ...)"] == 1
    assert sum(c["by_kind"].values()) == c["bytes"]
    assert c["by_kind"]["p-curves"] == c["by_type"]["PCURVE"] > 0
    # the Walls part holds its representation, the solid and its point, not the context
    part = c["by_part"]["Walls"]
    want = sum(c["by_type"][t] for t in ("ADVANCED_BREP_SHAPE_REPRESENTATION", "CARTESIAN_POINT"))
    assert part == want + c["by_type"]["MANIFOLD_SOLID_BREP"]
    assert c["part_count"]["Walls"] == 1
