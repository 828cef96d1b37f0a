"""Where a STEP file's bytes go: entities and bytes by type, by kind (topology, geometry,
p-curves, colours, assembly), and by product part (Walls, Roof, Glass, ...), with how much of
the geometry is written more than once with the same numbers.

    python tools/step_census.py FILE.step [--markdown]

A product's bytes are those of every entity reachable from its shape representation (an
instanced prototype counts once, for the product that holds it)."""

import argparse
import collections
import importlib.util
import os
import re
import sys


def _step_geometry():
    """export/step_geometry.py by its path: plain Python, where the package's __init__
    would import FreeCAD (the census runs without it)."""
    path = os.path.join(os.path.dirname(__file__), "..", "UrbanWB", "export", "step_geometry.py")
    spec = importlib.util.spec_from_file_location("step_geometry", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_geometry = _step_geometry()
ENTITY = re.compile(r"#(\d+)\s*=\s*([A-Z_0-9]*)\s*\((.*)\)\s*$", re.S)
REF = re.compile(r"#(\d+)")

KINDS = {
    "p-curves": {"PCURVE", "DEFINITIONAL_REPRESENTATION", "SURFACE_CURVE", "SEAM_CURVE"},
    "topology": {
        "ORIENTED_EDGE",
        "EDGE_CURVE",
        "EDGE_LOOP",
        "FACE_BOUND",
        "FACE_OUTER_BOUND",
        "VERTEX_POINT",
        "ADVANCED_FACE",
        "CLOSED_SHELL",
        "OPEN_SHELL",
        "MANIFOLD_SOLID_BREP",
    },
    "geometry": {
        "CARTESIAN_POINT",
        "DIRECTION",
        "VECTOR",
        "LINE",
        "PLANE",
        "AXIS2_PLACEMENT_3D",
        "CIRCLE",
        "CYLINDRICAL_SURFACE",
        "SPHERICAL_SURFACE",
        "CONICAL_SURFACE",
        "TOROIDAL_SURFACE",
        "SURFACE_OF_REVOLUTION",
        "B_SPLINE_CURVE_WITH_KNOTS",
        "B_SPLINE_SURFACE_WITH_KNOTS",
    },
    "colours": set(_geometry.STYLES) | {_geometry.PRESENTATION},  # the writer's own sets
    "assembly": {
        "NEXT_ASSEMBLY_USAGE_OCCURRENCE",
        "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION",
        "ITEM_DEFINED_TRANSFORMATION",
        "PRODUCT_DEFINITION_SHAPE",
        "SHAPE_REPRESENTATION_RELATIONSHIP",
        "PRODUCT",
        "PRODUCT_DEFINITION",
        "PRODUCT_DEFINITION_FORMATION",
        "PRODUCT_DEFINITION_CONTEXT",
        "PRODUCT_CONTEXT",
        "SHAPE_DEFINITION_REPRESENTATION",
        "SHAPE_REPRESENTATION",
        "ADVANCED_BREP_SHAPE_REPRESENTATION",
        "PRODUCT_RELATED_PRODUCT_CATEGORY",
        "(REPRESENTATION_RELATIONSHIP ...)",
    },
}
KIND_OF = {t: k for k, types in KINDS.items() for t in types}


def parse(text):
    """{id: (type, args text, bytes)} of the DATA section (complex entities: type '')."""
    body = text.split("\nDATA;\n", 1)[1].rsplit("\nENDSEC;", 1)[0]
    out = {}
    for record in body.split(";\n"):
        record = record.strip().removesuffix(";")  # the last one, before ENDSEC
        m = ENTITY.match(record)
        if m:
            out[int(m.group(1))] = (m.group(2), m.group(3), len(record) + 2)
    return out


def _refs(args):
    return [int(r) for r in REF.findall(re.sub(r"'(?:[^']|'')*'", "''", args))]


def census(text):
    ents = parse(text)
    total = sum(b for _, _, b in ents.values())
    by_type = collections.Counter()
    count = collections.Counter()
    for t, a, b in ents.values():
        if not t:  # a complex entity: named by its first part
            first = re.match(r"\s*\(?\s*([A-Z_0-9]+)", a)
            t = f"({first.group(1) if first else 'complex'} ...)"
        by_type[t] += b
        count[t] += 1
    by_kind = collections.Counter()
    for t, b in by_type.items():
        by_kind[KIND_OF.get(t, "other")] += b
    # repeated geometry: points and directions written again with the same numbers
    seen = collections.Counter(
        (t, a) for t, a, _ in ents.values() if t in ("CARTESIAN_POINT", "DIRECTION")
    )
    repeated = sum(
        (n - 1) * (len(t) + len(a) + 12) for (t, a), n in seen.items() if n > 1
    )  # about: '#123456=' + type + args
    # parts: SHAPE_DEFINITION_REPRESENTATION -> PDS -> PD -> PDF -> PRODUCT name
    names = {}
    for i, (t, a, _) in ents.items():
        if t == "PRODUCT":
            names[i] = re.match(r"\s*'((?:[^']|'')*)'", a).group(1)
    part_bytes = collections.Counter()
    part_count = collections.Counter()
    part_faces = collections.Counter()  # a reader heals each face: its time goes with them
    owned = set()
    for _i, (t, a, _) in ents.items():
        if t != "SHAPE_DEFINITION_REPRESENTATION":
            continue
        pds, rep = _refs(a)[:2]
        pd = _refs(ents[pds][1])[0]
        pdf = _refs(ents[pd][1])[0]
        product = _refs(ents[pdf][1])[0]
        name = names.get(product, "?")
        kind = name.split(" ", 1)[1] if " " in name else "building or assembly"
        stack, size = list(_refs(ents[rep][1])[:-1]), ents[rep][2]  # not the context
        while stack:
            j = stack.pop()
            if j in owned or j not in ents:
                continue
            owned.add(j)
            size += ents[j][2]
            part_faces[kind] += ents[j][0] == "ADVANCED_FACE"
            stack.extend(_refs(ents[j][1]))
        part_bytes[kind] += size
        part_count[kind] += 1
    return {
        "bytes": total,
        "entities": len(ents),
        "by_type": by_type,
        "count": count,
        "by_kind": by_kind,
        "repeated_points_bytes": repeated,
        "by_part": part_bytes,
        "part_count": part_count,
        "part_faces": part_faces,
    }


def markdown(c, name):
    mb = 1e6
    lines = [
        f"**{name}**: {c['bytes'] / mb:.1f} MB, {c['entities']:,} entities",
        "",
        "| kind | MB | share |",
        "|---|---:|---:|",
    ]
    for k, b in c["by_kind"].most_common():
        lines.append(f"| {k} | {b / mb:.2f} | {b / c['bytes']:.0%} |")
    lines += ["", "| part | products | faces | MB | share |", "|---|---:|---:|---:|---:|"]
    for k, b in c["by_part"].most_common():
        lines.append(
            f"| {k} | {c['part_count'][k]} | {c['part_faces'][k]:,} | {b / mb:.2f} "
            f"| {b / c['bytes']:.0%} |"
        )
    lines += ["", "| entity type | count | MB | share |", "|---|---:|---:|---:|"]
    for k, b in c["by_type"].most_common(12):
        lines.append(f"| {k} | {c['count'][k]:,} | {b / mb:.2f} | {b / c['bytes']:.0%} |")
    r = c["repeated_points_bytes"]
    lines += [
        "",
        f"Points and directions written again with the same numbers: about {r / mb:.2f} MB "
        f"({r / c['bytes']:.0%}).",
    ]
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("step")
    p.add_argument("--markdown", action="store_true")
    args = p.parse_args(argv)
    with open(args.step, encoding="latin-1") as f:
        c = census(f.read())
    if args.markdown:
        print(markdown(c, args.step))
    else:
        for k, b in c["by_kind"].most_common():
            print(f"{k:12s} {b:12,d} {b / c['bytes']:.1%}")
        for k, b in c["by_part"].most_common():
            print(
                f"{k:24s} {c['part_count'][k]:6d} {c['part_faces'][k]:8,d} {b:12,d} "
                f"{b / c['bytes']:.1%}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
