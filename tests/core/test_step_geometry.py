"""export/step_geometry.py: repeated geometric values in a STEP model become one entity;
topology and quoted text are left as they are."""

import re

from UrbanWB.export.step_geometry import share_geometry

BODY = """#1 = PRODUCT('a #3 name','',#9,(#2));
#2 = CARTESIAN_POINT('',(0.,0.,1.));
#3 = CARTESIAN_POINT('',(0.,0.,1.));
#4 = DIRECTION('',(1.,0.,
    0.));
#5 = DIRECTION('',(1.,0.,0.));
#6 = VECTOR('',#4,1.);
#7 = VECTOR('',#5,1.);
#8 = LINE('',#2,#6);
#9 = LINE('',#3,#7);
#10 = VERTEX_POINT('',#2);
#11 = VERTEX_POINT('',#3);
#12 = EDGE_CURVE('',#10,#11,#9,.T.);
#13 = ( GEOMETRIC_REPRESENTATION_CONTEXT(3) REPRESENTATION_CONTEXT('','') );"""


def _entities(body):
    return dict(re.findall(r"#(\d+)=([A-Z_]*\(?.*?);(?:\n|$)", body, flags=re.S))


def test_points_then_vectors_then_lines_merge_and_topology_does_not():
    out = share_geometry(BODY)
    ents = _entities(out)
    types = [v.split("(")[0] for v in ents.values()]
    assert types.count("CARTESIAN_POINT") == 1
    assert types.count("DIRECTION") == 1  # wrapped differently, the same value
    assert types.count("VECTOR") == 1 and types.count("LINE") == 1  # merged in later passes
    assert types.count("VERTEX_POINT") == 2  # two vertices stay two, on one point
    assert sorted(int(i) for i in ents) == list(range(1, len(ents) + 1))  # renumbered 1..N
    # every reference points at an entity; the one inside the name is text, untouched
    unquoted = re.sub(r"'(?:[^']|'')*'", "''", out)
    assert set(re.findall(r"#(\d+)", unquoted)) <= set(ents)
    assert "'a #3 name'" in out
    product = next(v for v in ents.values() if v.startswith("PRODUCT"))
    line = next(k for k, v in ents.items() if v.startswith("LINE"))
    point = next(k for k, v in ents.items() if v.startswith("CARTESIAN_POINT"))
    assert product.endswith(f"'',#{line},(#{point}))")
    edge = next(v for v in ents.values() if v.startswith("EDGE_CURVE"))
    assert f"#{line}," in edge


def test_a_model_without_repeats_keeps_every_entity():
    body = "#1 = CARTESIAN_POINT('',(0.,0.,0.));\n#2 = CARTESIAN_POINT('',(1.,0.,0.));"
    out = share_geometry(body)
    assert out.count("CARTESIAN_POINT") == 2 and out.endswith(";")
