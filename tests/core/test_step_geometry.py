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


PCURVES = """#1 = EDGE_CURVE('',#20,#21,#2,.T.);
#2 = SURFACE_CURVE('',#3,(#4,#8),.PCURVE_S1.);
#3 = LINE('',#22,#23);
#4 = PCURVE('',#5,#6);
#5 = PLANE('',#24);
#6 = DEFINITIONAL_REPRESENTATION('',(#7),#30);
#7 = LINE('',#25,#26);
#8 = PCURVE('',#9,#10);
#9 = PLANE('',#27);
#10 = DEFINITIONAL_REPRESENTATION('',(#11),#30);
#11 = LINE('',#28,#29);
#12 = EDGE_CURVE('',#20,#21,#13,.T.);
#13 = SURFACE_CURVE('',#3,(#14,#16),.PCURVE_S1.);
#14 = PCURVE('',#5,#6);
#15 = CYLINDRICAL_SURFACE('',#24,5.);
#16 = PCURVE('',#15,#6);
#17 = ADVANCED_FACE('',(#1,#12),#5,.T.);
#18 = ADVANCED_FACE('',(#12),#15,.T.);
#19 = MANIFOLD_SOLID_BREP('',#17);
#20 = VERTEX_POINT('',#22);
#21 = VERTEX_POINT('',#25);
#22 = CARTESIAN_POINT('',(0.,0.,0.));
#23 = VECTOR('',#31,1.);
#24 = AXIS2_PLACEMENT_3D('',#22,#31,#32);
#25 = CARTESIAN_POINT('',(1.,0.,0.));
#26 = VECTOR('',#33,1.);
#27 = AXIS2_PLACEMENT_3D('',#25,#31,#32);
#28 = CARTESIAN_POINT('',(2.,0.));
#29 = VECTOR('',#33,1.);
#30 = ( GEOMETRIC_REPRESENTATION_CONTEXT(2) PARAMETRIC_REPRESENTATION_CONTEXT()
  REPRESENTATION_CONTEXT('2D SPACE','') );
#31 = DIRECTION('',(0.,0.,1.));
#32 = DIRECTION('',(1.,0.,0.));
#33 = DIRECTION('',(1.,0.));"""


def test_pcurves_on_planes_go_and_those_on_curved_surfaces_stay():
    """An edge between two planes loses its surface curve and p-curves (its edge takes the
    line itself), with the 2-D geometry only they used; an edge on a cylinder keeps both."""
    ents = _entities(share_geometry(PCURVES))
    types = [v.split("(")[0] for v in ents.values()]
    assert types.count("SURFACE_CURVE") == 1  # the cylinder's edge
    assert types.count("PCURVE") == 2  # its two: one on the plane, one on the cylinder
    edges = [v for v in ents.values() if v.startswith("EDGE_CURVE")]
    line = next(k for k, v in ents.items() if v.startswith("LINE('',#") and "#" in v[9:])
    assert any(e.endswith(f",#{line},.T.)") for e in edges)  # the plane-plane edge: the line
    assert "(2.,0.)" not in "".join(ents.values())  # the 2-D point only the dropped line used
    unquoted = re.sub(r"'(?:[^']|'')*'", "''", share_geometry(PCURVES))
    assert set(re.findall(r"#(\d+)", unquoted)) <= set(ents)  # no reference left dangling
    kept = share_geometry(PCURVES, drop_planar_pcurves=False)
    assert kept.count("PCURVE(") == 4 and kept.count("SURFACE_CURVE(") == 2


def _styled(first, item, rgb, colour_id=None):
    """A presentation block as OCC writes it, numbered from `first`: the styled item of
    entity `item`, its style chain, and a colour of its own or, given `colour_id`, an
    earlier block's."""
    n = first
    colour = colour_id or n + 9
    lines = [
        f"#{n}=MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION('',(#{n + 1}),#1);",
        f"#{n + 1}=STYLED_ITEM('color',(#{n + 2}),#{item});",
        f"#{n + 2}=PRESENTATION_STYLE_ASSIGNMENT((#{n + 3}));",
        f"#{n + 3}=SURFACE_STYLE_USAGE(.BOTH.,#{n + 4});",
        f"#{n + 4}=SURFACE_SIDE_STYLE('',(#{n + 5}));",
        f"#{n + 5}=SURFACE_STYLE_FILL_AREA(#{n + 6});",
        f"#{n + 6}=FILL_AREA_STYLE('',(#{n + 7}));",
        f"#{n + 7}=FILL_AREA_STYLE_COLOUR('',#{colour});",
    ]
    if colour_id is None:
        lines.append(f"#{n + 9}=COLOUR_RGB('',{rgb});")
    return "\n".join(lines)


def test_colours_come_out_once_a_colour_and_in_one_order_whatever_order_occ_wrote():
    """OCC writes a style chain per styled item, and its blocks in an order that changes
    from run to run (a pointer-keyed map): the same model must give the same text, with
    one chain per colour that every item of that colour shares."""
    head = "#1=( GEOMETRIC_REPRESENTATION_CONTEXT(3) REPRESENTATION_CONTEXT('','') );\n"
    head += "#2=MANIFOLD_SOLID_BREP('a',#4);\n#3=MANIFOLD_SOLID_BREP('b',#4);\n"
    head += "#4=CLOSED_SHELL('',());\n#5=MANIFOLD_SOLID_BREP('c',#4);\n"
    red, grey = "0.8,0.1,0.1", "0.5,0.5,0.5"
    # item 2 red, 3 grey, 5 red; the red colour defined in whichever block OCC put first
    one = [_styled(10, 2, red), _styled(20, 3, grey), _styled(30, 5, red, colour_id=19)]
    two = [_styled(10, 5, red), _styled(20, 3, grey), _styled(30, 2, red, colour_id=19)]
    three = [_styled(10, 3, grey), _styled(20, 5, red), _styled(30, 2, red, colour_id=29)]
    outs = [share_geometry(head + "\n".join(blocks)) for blocks in (one, two, three)]
    assert outs[0] == outs[1] == outs[2]
    ents = _entities(outs[0])
    types = [v.split("(")[0] for v in ents.values()]
    assert types.count("STYLED_ITEM") == 3  # an item's style is its own
    assert types.count("COLOUR_RGB") == 2 and types.count("PRESENTATION_STYLE_ASSIGNMENT") == 2
    styled = [v for v in ents.values() if v.startswith("STYLED_ITEM")]
    assert [re.findall(r"#(\d+)", v)[-1] for v in styled] == ["2", "3", "5"]  # items' order
    unquoted = re.sub(r"'(?:[^']|'')*'", "''", outs[0])
    assert set(re.findall(r"#(\d+)", unquoted)) <= set(ents)
