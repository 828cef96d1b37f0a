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


def test_one_context_and_one_set_of_units_for_every_representation():
    unit = "( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )"
    ctx = (
        "( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{u})) "
        "GLOBAL_UNIT_ASSIGNED_CONTEXT((#{l})) REPRESENTATION_CONTEXT('Context #1',\n"
        "  '3D Context with UNIT and UNCERTAINTY') )"
    )
    body = (
        ";\n".join(
            [
                f"#1 = {unit}",
                "#2 = UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#1,'distance','')",
                "#3 = " + ctx.format(u=2, l=1),
                "#4 = SHAPE_REPRESENTATION('',(#9),#3)",
                f"#5 = {unit}",
                "#6 = UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#5,'distance','')",
                "#7 = "
                + ctx.format(u=6, l=5).replace(
                    "REPRESENTATION_CONTEXT(", "REPRESENTATION_CONTEXT\n("
                ),
                "#8 = SHAPE_REPRESENTATION('',(#9),#7)",
                "#9 = CARTESIAN_POINT('',(0.,0.,0.))",
            ]
        )
        + ";"
    )
    out = share_geometry(body)
    assert out.count("GEOMETRIC_REPRESENTATION_CONTEXT") == 1
    assert out.count("LENGTH_UNIT()") == 1 and out.count("UNCERTAINTY_MEASURE") == 1
    assert out.count("SHAPE_REPRESENTATION(") == 2  # representations are not values
    reps = re.findall(r"SHAPE_REPRESENTATION\('',\(#\d+\),#(\d+)\)", out)
    assert len(set(reps)) == 1
