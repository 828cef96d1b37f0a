"""One STEP entity per distinct geometric value. OCC writes a point, direction, vector,
placement, line or plane afresh wherever it is used, so a level-3 model holds the same
`DIRECTION('',(0.,0.,1.))` tens of thousands of times (tools/step_census.py: about a quarter
of the bytes). Entities of those types with the same text, once their references are
shared, become one; topology (vertices, edges, faces) is left alone, so the B-rep is the
same, and sharing geometry between topological items is ordinary STEP."""

import re

# geometry only: values with no identity of their own (never VERTEX_POINT, EDGE_CURVE, ...)
SHARED_TYPES = frozenset(
    (
        "CARTESIAN_POINT",
        "DIRECTION",
        "VECTOR",
        "AXIS2_PLACEMENT_2D",
        "AXIS2_PLACEMENT_3D",
        "LINE",
        "PLANE",
        "CIRCLE",
        "CYLINDRICAL_SURFACE",
        "CONICAL_SURFACE",
        "SPHERICAL_SURFACE",
        "TOROIDAL_SURFACE",
    )
)
# the styles OCC writes afresh for every styled item (the same colour's seven entities a
# solid): one chain a colour, which any number of STYLED_ITEMs may share
STYLE_TYPES = frozenset(
    (
        "PRESENTATION_STYLE_ASSIGNMENT",
        "SURFACE_STYLE_USAGE",
        "SURFACE_SIDE_STYLE",
        "SURFACE_STYLE_FILL_AREA",
        "FILL_AREA_STYLE",
        "FILL_AREA_STYLE_COLOUR",
        "COLOUR_RGB",
        "DRAUGHTING_PRE_DEFINED_COLOUR",
    )
)
SHARED_TYPES |= STYLE_TYPES
# and the product contexts OCC writes one a product (all alike)
SHARED_TYPES |= {"PRODUCT_CONTEXT", "PRODUCT_DEFINITION_CONTEXT"}
PRESENTATION = "MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION"
STYLES = STYLE_TYPES | {"STYLED_ITEM", "OVER_RIDING_STYLED_ITEM"}
# and the per-representation contexts and units OCC repeats (one 3-D context a shape, one
# 2-D context a p-curve): complex entities named by their first part, and their measures
SHARED_TYPES |= {"UNCERTAINTY_MEASURE_WITH_UNIT", "DIMENSIONAL_EXPONENTS"}
SHARED_COMPLEX = ("GEOMETRIC_REPRESENTATION_CONTEXT", "LENGTH_UNIT", "NAMED_UNIT")
COMPLEX_FIRST = re.compile(r"\(\s*([A-Z_0-9]+)")
ENTITY = re.compile(r"#(\d+)\s*=\s*([A-Z_0-9]*)\s*(\(.*)$", re.S)
# a quoted string (its '' escapes inside) or a reference #n, whichever comes first
TOKEN = re.compile(r"'(?:[^']|'')*'|#(\d+)")
WRAP = re.compile(r"\n\s*")


def _refs(args):
    """The entity numbers `args` refers to, outside quoted strings."""
    return [int(n) for n in TOKEN.findall(args) if n]


def renumbered(args, new):
    """`args` with every #n outside quoted strings replaced by #new(n): one pass of one
    regular expression (a file's worth of entities goes through here twice or more)."""
    if "#" not in args:
        return args

    def sub(m):
        n = m.group(1)
        return m.group(0) if n is None else f"#{new(int(n))}"

    return TOKEN.sub(sub, args)


def planar_pcurves(ents):
    """{surface curve: its 3-D curve} for every SURFACE_CURVE whose p-curves all lie on
    PLANEs. OCC's p-curve switch is per model, so a model with one dome keeps every wall
    edge's p-curves too; a reader rebuilds those on a plane exactly (ISO 10303-42 lets an
    edge's geometry be the bare 3-D curve)."""
    by_id = {e[0]: e for e in ents if e is not None}
    out = {}
    for e in ents:
        if e is None or e[1] != "SURFACE_CURVE":
            continue
        refs = _refs(e[2])  # ('', curve_3d, (pcurve, ...), .PCURVE_S1.)
        curve, pcurves = refs[0], [by_id.get(r) for r in refs[1:]]
        if pcurves and all(
            pc is not None
            and pc[1] == "PCURVE"
            and by_id.get((_refs(pc[2]) or [0])[0], (0, ""))[1] == "PLANE"
            for pc in pcurves
        ):
            out[e[0]] = curve
    return out


def _reachable(ents, same):
    """Ids still used once the entities in `same` stand for others: everything reachable
    from the entities nothing referred to (products, contexts, styles...)."""
    refs = {e[0]: _refs(e[2]) for e in ents if e is not None}
    referred = {r for rs in refs.values() for r in rs}
    todo = [i for i in refs if i not in referred]
    seen = set(todo)
    while todo:
        for r in refs.get(todo.pop(), ()):
            r = same.get(r, r)
            if r not in seen:
                seen.add(r)
                todo.append(r)
    return seen


def _rewrite(args, ids):
    """`args` with every #n outside quoted strings replaced by #ids[n] (n kept if absent)."""
    return renumbered(args, lambda n: ids.get(n, n))


def _merge_same_values(ents, same):
    """Add to `same` {entity: the first in the file that reads the same} for the shared
    types. Two read the same when their type and text agree once each reference to a shared
    entity stands for the class of values it reads as: worked out children first (a
    placement after its point and directions), so one pass over the file does it."""
    cand = {
        e[0]: e
        for e in ents
        if e is not None and e[0] not in same and (e[1] in SHARED_TYPES or e[1][:1] == "(")
    }
    token, classes = {}, {}  # entity -> its class; (type, text) -> class

    def tok(n):
        n = same.get(n, n)
        return f"c{token[n]}" if n in cand else n

    for start in cand:
        if start in token:
            continue
        stack = [(start, False)]
        while stack:
            i, ready = stack.pop()
            if i in token:
                continue
            args = cand[i][2]
            if ready:
                key = (cand[i][1], WRAP.sub("", renumbered(args, tok)))  # OCC wraps lines
                token[i] = classes.setdefault(key, len(classes))  # anywhere: unwrapped
                continue
            stack.append((i, True))
            for r in _refs(args):
                r = same.get(r, r)
                if r in cand and r not in token:
                    stack.append((r, False))
    first = {}
    for e in ents:
        if e is not None and e[0] in cand:
            rep = first.setdefault(token[e[0]], e[0])
            if rep != e[0]:
                same[e[0]] = rep


def canonical_styles(records):
    """`records` with each run of presentation blocks (a MECHANICAL_DESIGN_GEOMETRIC_
    PRESENTATION_REPRESENTATION, the styled items and the styles after it) in the order of
    the entities they colour, each block's records in the order its references reach
    them. OCC walks a pointer-keyed map there, so one model came out with its colours in
    another order, and so other numbers, each run; the rest of the file is in the model's
    order."""
    # parsed from the first presentation on: OCC writes them after the model
    start = next((k for k, r in enumerate(records) if PRESENTATION in r), len(records))
    parsed = [None] * start + [_match(r) for r in records[start:]]
    types = [m.group(2) if m else None for m in parsed]
    out, i = [], 0
    while i < len(records):
        if types[i] != PRESENTATION:
            out.append(records[i])
            i += 1
            continue
        j = i
        while j < len(records) and (types[j] == PRESENTATION or types[j] in STYLES):
            j += 1
        run = {int(parsed[k].group(1)): k for k in range(i, j)}
        refs = {n: _refs(parsed[k].group(3)) for n, k in run.items()}
        roots = [n for n, k in run.items() if types[k] == PRESENTATION]
        coloured = {
            n: [refs[r][-1:] for r in refs[n] if r in run and types[run[r]] != PRESENTATION]
            for n in roots
        }
        done = set()
        for root in sorted(roots, key=lambda n: (coloured[n], n)):
            todo = [root]
            while todo:  # depth first, each record before what it refers to, as OCC has it
                n = todo.pop()
                if n in done:
                    continue
                done.add(n)
                out.append(records[run[n]])
                todo += [r for r in reversed(refs[n]) if r in run and r not in done]
        out += [records[k] for n, k in sorted(run.items(), key=lambda x: x[1]) if n not in done]
        i = j
    return out


def _match(rec):
    return ENTITY.match(rec.strip())


NAME = re.compile(r"\(\s*'((?:[^']|'')*)'")
ITEMS = re.compile(r"^\(\s*('(?:[^']|'')*')\s*,\s*\((.*?)\)\s*,\s*(#\d+)\s*\)$", re.S)


def mapped_instances(ents):
    """(dropped ids, {id: new args}, new entities): every placed copy of a prototype
    (step.StepWriter._instanced: a product with no components of its own, named as the
    part it is a component of or as that part's kind, _copy_of) as a MAPPED_ITEM of the
    prototype's representation in the part's, and the prototype products gone. OCC writes
    a copy as an assembly occurrence: five entities, some 0.4 KB, which a reader takes for
    a product usage each; a mapped item is one entity, its placement the same (ISO 10303-43
    representation maps)."""
    of = {}
    for e in ents:
        if e is not None and e[1] in _ASSEMBLY:
            of.setdefault(e[1], []).append(e)
    args = {e[0]: e[2] for es in of.values() for e in es}
    first_ref = {e[0]: _refs(e[2]) for es in of.values() for e in es}
    pdf = {i: first_ref[i][0] for i in (e[0] for e in of.get("PRODUCT_DEFINITION", ()))}
    product = {
        i: first_ref[i][0] for i in (e[0] for e in of.get("PRODUCT_DEFINITION_FORMATION", ()))
    }

    def name(pd):
        m = NAME.match(args.get(product.get(pdf.get(pd)), ""))
        return m.group(1) if m else None

    usages = of.get("NEXT_ASSEMBLY_USAGE_OCCURRENCE", ())
    parents = {first_ref[e[0]][0] for e in usages}
    shape_of = {}  # what a PRODUCT_DEFINITION_SHAPE is of -> it
    for e in of.get("PRODUCT_DEFINITION_SHAPE", ()):
        shape_of[first_ref[e[0]][-1]] = e[0]
    placed = {first_ref[e[0]][1]: (e[0], first_ref[e[0]][0]) for e in of.get(_CDSR, ())}
    defined = {first_ref[e[0]][0]: e[0] for e in of.get("SHAPE_DEFINITION_REPRESENTATION", ())}
    relation = {
        e[0]: _refs(e[2]) for e in ents if e is not None and e[1] == "" and _TRANSFORMED in e[2]
    }
    drop, maps, new, items = set(), {}, [], {}
    next_id = max(e[0] for e in ents if e is not None) + 1
    protos = set()
    for e in usages:
        parent, child = first_ref[e[0]][:2]
        if child in parents or not _copy_of(name(child), name(parent)):
            continue
        pds = shape_of.get(e[0])
        cdsr, rr = placed.get(pds, (None, None))
        if rr not in relation or len(relation[rr]) != 3:
            continue
        rep_child, rep_parent, idt = relation[rr]
        axes = _refs(args.get(idt, "")) if idt in args else []
        if len(axes) != 2:
            continue
        if rep_child not in maps:
            maps[rep_child] = next_id
            new.append([next_id, "REPRESENTATION_MAP", f"(#{axes[0]},#{rep_child})"])
            next_id += 1
        new.append([next_id, "MAPPED_ITEM", f"('',#{maps[rep_child]},#{axes[1]})"])
        items.setdefault(rep_parent, []).append(next_id)
        next_id += 1
        drop |= {e[0], pds, cdsr, rr, idt}
        protos.add(child)
    gone = set()
    for pd in protos:  # the prototype product: its definition, formation, product, shape
        pds = shape_of.get(pd)
        drop |= {pd, pdf[pd], product[pdf[pd]], pds, defined.get(pds)}
        gone.add(product[pdf[pd]])
    edits = {}
    for e in of.get("PRODUCT_RELATED_PRODUCT_CATEGORY", ()):
        if first_ref[e[0]] and set(first_ref[e[0]]) <= gone:
            drop.add(e[0])
    reps = {e[0]: e for e in ents if e is not None and e[0] in items}
    for rep, added in items.items():
        m = ITEMS.match(reps[rep][2].strip())
        if m is None:  # not a plain representation: leave this part as OCC wrote it
            return set(), {}, []
        listed = m.group(2).strip()
        refs = (listed + "," if listed else "") + ",".join(f"#{i}" for i in added)
        edits[rep] = f"({m.group(1)},({refs}),{m.group(3)})"
    drop.discard(None)
    return drop, edits, new


def _copy_of(child, parent):
    """Whether a leaf product of that name under a product of this one is a prototype's
    placed copy (step.StepWriter._instanced): named as its part, or, shared by the parts
    of several buildings, as their kind ("b7 Walls" over "Walls")."""
    if child is None or parent is None:
        return False
    return child == parent or (child in SHARED_KINDS and parent.endswith(" " + child))


INSTANCED = ("Glass", "WindowFrames")  # level-3 parts made of placed copies of prototypes
CONGRUENT = ("Walls", "Slabs")  # level-3 parts whose storeys repeat: found congruent (step)
SHARED_KINDS = frozenset(CONGRUENT + INSTANCED)
_CDSR = "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION"
_TRANSFORMED = "REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION"
_ASSEMBLY = frozenset(
    (
        "NEXT_ASSEMBLY_USAGE_OCCURRENCE",
        "PRODUCT_DEFINITION",
        "PRODUCT_DEFINITION_FORMATION",
        "PRODUCT",
        "PRODUCT_DEFINITION_SHAPE",
        _CDSR,
        "SHAPE_DEFINITION_REPRESENTATION",
        "ITEM_DEFINED_TRANSFORMATION",
        "PRODUCT_RELATED_PRODUCT_CATEGORY",
    )
)


def share_geometry(body, drop_planar_pcurves=True):
    """A DATA section body (OCC's: one entity a record, `;` and a newline after each) with
    repeated geometry merged, the p-curves on planes left out (planar_pcurves), and the
    entities renumbered 1..N in their order."""
    body = body.rstrip()
    body = body[:-1] if body.endswith(";") else body
    records = canonical_styles(body.split(";\n"))
    ents = []  # [id, type, args] in file order; None for text that is no entity
    for rec in records:
        m = ENTITY.match(rec.strip())
        if m and not m.group(2):  # a complex entity: shared if it is a context or a unit
            first = COMPLEX_FIRST.match(m.group(3))
            kind = "(" + first.group(1) if first and first.group(1) in SHARED_COMPLEX else ""
            ents.append([int(m.group(1)), kind, m.group(3)])
            continue
        ents.append([int(m.group(1)), m.group(2), m.group(3)] if m else None)
    drop, edits, added = mapped_instances(ents)
    if drop or added:
        kept = [(r, e) for r, e in zip(records, ents) if e is None or e[0] not in drop]
        records = [r for r, _ in kept] + [f"#{i}={t}{a}" for i, t, a in added]
        ents = [e for _, e in kept] + added
        for e in ents:
            if e is not None and e[0] in edits:
                e[2] = edits[e[0]]
    same = planar_pcurves(ents) if drop_planar_pcurves else {}
    _merge_same_values(ents, same)
    for k in list(same):  # a surface curve's line may itself have merged into another
        v = same[k]
        while v in same:
            v = same[v]
        same[k] = v
    used = _reachable(ents, same) if drop_planar_pcurves else None
    new = {}
    for e in ents:
        if e is not None and e[0] not in same and (used is None or e[0] in used):
            new[e[0]] = len(new) + 1
    ids = {
        old: new[same.get(old, old)]
        for old in new.keys() | same.keys()
        if same.get(old, old) in new
    }
    out = []
    for rec, e in zip(records, ents):
        if e is None:
            if rec.strip():
                out.append(rec)
        elif e[0] in new:
            kind = "" if e[1][:1] == "(" else e[1]
            out.append(f"#{ids[e[0]]}={kind}{_rewrite(e[2], ids)}")
    return ";\n".join(out) + ";"


def share_geometry_in_file(path):
    """share_geometry on the STEP file at `path`, in place; returns (entities before, after)."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    head, rest = text.split("\nDATA;\n", 1)
    body, tail = rest.rsplit("\nENDSEC;", 1)
    before = body.count(";\n") + 1
    body = share_geometry(body)
    with open(path, "w", encoding="utf-8") as f:
        f.write(head + "\nDATA;\n" + body + "\nENDSEC;" + tail)
    return before, body.count(";\n") + 1
