"""A STEP model of planar buildings written as text, without OCC's transfer: the same
products, parts, mapped copies and colours as step.StepWriter's file after step_geometry's
text pass, each point, direction, placement, line and plane written once. Every solid is
checked as it is written: one closed shell, each edge used once each way, and the volume
its oriented faces enclose equal to the solid's; anything else (a curved face, an edge
that is no line, a void) raises NotPlain, and the chunk goes through OCC instead."""

import re
import time

from ..cad.brep.faces import _cross, _dot, _newell
from .step_plan import StepPlan


class NotPlain(Exception):
    """A shape this writer does not write; step.write_chunk then uses OCC's."""


def real(x):
    """A STEP REAL as OCC writes it: 13 significant digits, always a decimal point."""
    s = "%.13G" % x
    if "E" in s:
        m, e = s.split("E")
        return (m if "." in m else m + ".") + "E" + e
    return s if "." in s else s + "."


def _x2(match):
    """A run of non-ASCII characters as ISO 10303-21 control directives: \\X2\\ with four hex
    digits a character (\\X4\\ with eight beyond the basic plane), closed by \\X0\\."""
    run = match.group(0)
    if all(ord(c) < 0x10000 for c in run):
        return "\\X2\\" + "".join(f"{ord(c):04X}" for c in run) + "\\X0\\"
    return "\\X4\\" + "".join(f"{ord(c):08X}" for c in run) + "\\X0\\"


def text(s):
    """A STEP string literal: quotes and backslashes doubled, non-ASCII as \\X2\\ runs."""
    s = s.replace("\\", "\\\\").replace("'", "''")
    return "'" + re.sub(r"[^\x00-\x7f]+", _x2, s) + "'"


def _unit(v):
    """v of length 1; a zero vector is refused (faces._unit would return it unchanged)."""
    n = _dot(v, v) ** 0.5
    if n == 0:
        raise NotPlain("a zero-length direction")
    return (v[0] / n, v[1] / n, v[2] / n)


STRAIGHT = ("Line", "LineSegment")
PRESENTATION = "MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION"


class DirectStepWriter(StepPlan):
    def __init__(self):
        super().__init__()
        self.records = []
        self.values = {}  # (type, args) -> id: geometry and styles, written once
        self.styles = {}  # rgb -> its PRESENTATION_STYLE_ASSIGNMENT
        self.usages = 0
        ac = self._add(
            "APPLICATION_CONTEXT", "'core data for automotive mechanical design processes'"
        )
        self._add(
            "APPLICATION_PROTOCOL_DEFINITION",
            f"'international standard','automotive_design',2000,#{ac}",
        )
        self.pc = self._add("PRODUCT_CONTEXT", f"'',#{ac},'mechanical'")
        self.pdc = self._add("PRODUCT_DEFINITION_CONTEXT", f"'part definition',#{ac},'design'")
        mm = self._raw("( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )")
        rad = self._raw("( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )")
        sr = self._raw("( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )")
        unc = self._add(
            "UNCERTAINTY_MEASURE_WITH_UNIT",
            f"LENGTH_MEASURE(1.E-07),#{mm},'distance_accuracy_value','confusion accuracy'",
        )
        self.ctx = self._raw(
            f"( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{unc})) "
            f"GLOBAL_UNIT_ASSIGNED_CONTEXT((#{mm},#{rad},#{sr})) REPRESENTATION_CONTEXT("
            "'Context #1','3D Context with UNIT and UNCERTAINTY') )"
        )
        self.origin = self._axis((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))

    # --- records
    def _raw(self, body):
        self.records.append(body)
        return len(self.records)

    def _add(self, kind, args):
        return self._raw(f"{kind}({args})")

    def _value(self, kind, args):
        key = (kind, args)
        n = self.values.get(key)
        if n is None:
            n = self.values[key] = self._add(kind, args)
        return n

    def _point(self, p):
        return self._value("CARTESIAN_POINT", f"'',({real(p[0])},{real(p[1])},{real(p[2])})")

    def _direction(self, d):
        return self._value("DIRECTION", f"'',({real(d[0])},{real(d[1])},{real(d[2])})")

    def _axis(self, at, z, x):
        return self._value(
            "AXIS2_PLACEMENT_3D",
            f"'',#{self._point(at)},#{self._direction(z)},#{self._direction(x)}",
        )

    def _placed(self, matrix):
        """The AXIS2_PLACEMENT_3D a copy's mapped item goes to: the motion's origin, z and x."""
        m = matrix
        return self._axis((m.A14, m.A24, m.A34), (m.A13, m.A23, m.A33), (m.A11, m.A21, m.A31))

    def _line(self, a, b):
        d = _unit((b[0] - a[0], b[1] - a[1], b[2] - a[2]))
        vec = self._value("VECTOR", f"'',#{self._direction(d)},1.")
        return self._value("LINE", f"'',#{self._point(a)},#{vec}")

    def _oriented(self, edge, forward):
        return self._add("ORIENTED_EDGE", f"'',*,*,#{edge}," + (".T." if forward else ".F."))

    # --- the B-rep of one planar solid
    def _brep(self, solid):  # noqa: C901
        """(MANIFOLD_SOLID_BREP, [ADVANCED_FACE in solid.Faces order]) of a closed planar
        solid, each face's loops oriented by its outward normal (the outer loop
        anticlockwise, holes clockwise, seen from outside)."""
        if solid.ShapeType != "Solid" or len(solid.Shells) != 1:
            raise NotPlain("not a solid of one shell")
        pts, vps, tol = {}, {}, 0.0
        for v in solid.Vertexes:
            tol = max(tol, v.Tolerance)
            h = v.hashCode()
            p = v.Point
            pts[h] = (p.x, p.y, p.z)
            vps[h] = self._add("VERTEX_POINT", f"'',#{self._point(pts[h])}")
        if len(pts) != len(solid.Vertexes):
            raise NotPlain("two vertices with one hash")
        edges = {}  # edge hash -> (start, end, EDGE_CURVE)
        balance = {}  # EDGE_CURVE -> [uses forward, uses backward]
        faces, volume6, area = [], 0.0, 0.0
        for f in solid.Faces:
            if f.Surface.__class__.__name__ != "Plane":
                raise NotPlain("a face that is not planar")
            u0, _, v0, _ = f.ParameterRange
            n = tuple(f.normalAt(u0, v0))  # outward: FreeCAD turns it by the face's orientation
            outer = f.OuterWire
            wires = [outer] + [w for w in f.Wires if not w.isSame(outer)]
            bounds, area2, anchor, ref = [], (0.0, 0.0, 0.0), None, None
            for k, w in enumerate(wires):
                vs = [v.hashCode() for v in w.OrderedVertexes]
                es = w.OrderedEdges
                if len(vs) != len(es) or len(vs) < 3:
                    raise NotPlain("a loop of fewer than three edges")
                loop = []
                for i, e in enumerate(es):
                    eh = e.hashCode()
                    rec = edges.get(eh)
                    if rec is None:
                        if e.Curve.__class__.__name__ not in STRAIGHT or len(e.Vertexes) != 2:
                            raise NotPlain("an edge that is not a line")
                        a, b = (x.hashCode() for x in e.Vertexes)
                        curve = self._line(pts[a], pts[b])
                        ec = self._add("EDGE_CURVE", f"'',#{vps[a]},#{vps[b]},#{curve},.T.")
                        rec = edges[eh] = (a, b, ec)
                        balance[ec] = [0, 0]
                    a, b, ec = rec
                    p, q = vs[i], vs[(i + 1) % len(vs)]
                    if (p, q) not in ((a, b), (b, a)):
                        raise NotPlain("a loop's edges out of step with its vertices")
                    loop.append((ec, (p, q) == (a, b)))
                s = _newell([pts[h] for h in vs])
                if (_dot(s, n) > 0) != (k == 0):  # the outer loop anticlockwise, holes not
                    loop = [(ec, not fwd) for ec, fwd in reversed(loop)]
                    vs = vs[::-1]
                    s = (-s[0], -s[1], -s[2])
                for ec, fwd in loop:
                    balance[ec][0 if fwd else 1] += 1
                area2 = (area2[0] + s[0], area2[1] + s[1], area2[2] + s[2])
                oriented = ",".join(f"#{self._oriented(ec, fwd)}" for ec, fwd in loop)
                el = self._add("EDGE_LOOP", f"'',({oriented})")
                kind = "FACE_OUTER_BOUND" if k == 0 else "FACE_BOUND"
                bounds.append(self._add(kind, f"'',#{el},.T."))
                if k == 0:
                    anchor = pts[vs[0]]
                    ref = tuple(pts[vs[1]][j] - anchor[j] for j in range(3))
            x = _cross(_cross(n, ref), n)  # the first edge, square to the normal
            plane = self._value("PLANE", f"'',#{self._axis(anchor, _unit(n), _unit(x))}")
            listed = ",".join(f"#{b}" for b in bounds)
            faces.append(self._add("ADVANCED_FACE", f"'',({listed}),#{plane},.T."))
            volume6 += _dot(anchor, area2)
            area += _dot(area2, area2) ** 0.5 / 2
        if len(edges) != len(solid.Edges) or any(u != [1, 1] for u in balance.values()):
            raise NotPlain("not closed: an edge not used once each way")
        # a face turned the wrong way is off by twice its share; vertices within their
        # tolerance of the plane, off by up to that times the area (a sliver of Zurich's)
        volume = volume6 / 6
        if volume <= 0:
            raise NotPlain("inside out: its faces enclose no volume")
        if abs(volume - solid.Volume) > 1e-6 * abs(solid.Volume) + 10 * tol * area:
            raise NotPlain(f"faces enclose {volume} mm3, the solid {solid.Volume}")
        shell = self._add("CLOSED_SHELL", "'',(" + ",".join(f"#{f}" for f in faces) + ")")
        return self._add("MANIFOLD_SOLID_BREP", f"'',#{shell}"), faces

    # --- colours
    def _style(self, rgb):
        psa = self.styles.get(rgb)
        if psa is None:
            col = self._add("COLOUR_RGB", "''," + ",".join(real(float(c)) for c in rgb))
            fasc = self._add("FILL_AREA_STYLE_COLOUR", f"'',#{col}")
            fas = self._add("FILL_AREA_STYLE", f"'',(#{fasc})")
            ssfa = self._add("SURFACE_STYLE_FILL_AREA", f"#{fas}")
            sss = self._add("SURFACE_SIDE_STYLE", f"'',(#{ssfa})")
            ssu = self._add("SURFACE_STYLE_USAGE", f".BOTH.,#{sss}")
            psa = self.styles[rgb] = self._add("PRESENTATION_STYLE_ASSIGNMENT", f"(#{ssu})")
        return psa

    def _coloured(self, brep, rgb, faces=(), face_rgbs=()):
        """A STYLED_ITEM of the solid, and one overriding it on each face of another colour."""
        item = self._add("STYLED_ITEM", f"'color',(#{self._style(rgb)}),#{brep}")
        items = [item] + [
            self._add(
                "OVER_RIDING_STYLED_ITEM",
                f"'overriding color',(#{self._style(c)}),#{face},#{item}",
            )
            for face, c in zip(faces, face_rgbs)
            if c != rgb
        ]
        listed = ",".join(f"#{i}" for i in items)
        self._add(
            "MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION", f"'',({listed}),#{self.ctx}"
        )

    # --- products
    def _product(self, name, rep):
        prod = self._add("PRODUCT", f"{text(name)},{text(name)},'',(#{self.pc})")
        pdf = self._add("PRODUCT_DEFINITION_FORMATION", f"'','',#{prod}")
        pd = self._add("PRODUCT_DEFINITION", f"'design','',#{pdf},#{self.pdc}")
        pds = self._add("PRODUCT_DEFINITION_SHAPE", f"'','',#{pd}")
        self._add("SHAPE_DEFINITION_REPRESENTATION", f"#{pds},#{rep}")
        self._add("PRODUCT_RELATED_PRODUCT_CATEGORY", f"'part',$,(#{prod})")
        return pd, rep

    def _breps(self, shape, rgbs):
        """The shape's solids as B-reps, coloured (one rgb, or one a face in shape.Faces order)."""
        solids = shape.Solids
        if not solids or sum(len(s.Faces) for s in solids) != len(shape.Faces):
            raise NotPlain("faces outside the solids")
        main = max(set(rgbs), key=rgbs.count) if rgbs else None
        out, k = [], 0
        for s in solids:
            brep, faces = self._brep(s)
            if main is not None:
                own = rgbs[k : k + len(faces)] if len(rgbs) > 1 else ()
                self._coloured(brep, main, faces if own else (), own)
            k += len(faces)
            out.append(brep)
        return out

    def _simple(self, shape, name, rgbs):
        items = ",".join(f"#{b}" for b in [self.origin] + self._breps(shape, rgbs))
        return self._product(
            name, self._add("ADVANCED_BREP_SHAPE_REPRESENTATION", f"'',({items}),#{self.ctx}")
        )

    def _map(self, breps):
        rep = ",".join(f"#{b}" for b in [self.origin] + breps)
        absr = self._add("ADVANCED_BREP_SHAPE_REPRESENTATION", f"'',({rep}),#{self.ctx}")
        return self._add("REPRESENTATION_MAP", f"#{self.origin},#{absr}")

    def _instanced(self, pairs, name, rgb):
        """A part of placed copies: a MAPPED_ITEM a copy of a prototype the model places
        more than once (its B-rep and map written at its first use), one more for the
        solids that occur once, together."""
        import Part

        items, once = [], []
        for solid, proto in pairs:
            entry = self.entries[id(proto)]
            if entry.uses == 1:
                once.append(solid)
                continue
            if entry.label is None:
                entry.label = self._map(self._breps(proto, [rgb]))
            moved = solid.Placement.toMatrix() * proto.Placement.toMatrix().inverse()
            items.append(self._add("MAPPED_ITEM", f"'',#{entry.label},#{self._placed(moved)}"))
        if once:
            single = self._map(self._breps(Part.Compound(once), [rgb]))
            items.append(self._add("MAPPED_ITEM", f"'',#{single},#{self.origin}"))
        listed = ",".join(f"#{i}" for i in [self.origin] + items)
        return self._product(name, self._add("SHAPE_REPRESENTATION", f"'',({listed}),#{self.ctx}"))

    def _assembly(self, name, children):
        rep = self._add("SHAPE_REPRESENTATION", f"'',(#{self.origin}),#{self.ctx}")
        pd, _ = self._product(name, rep)
        for child in children:
            kid_pd, kid_rep = child()
            self.usages += 1
            k = self.usages
            nauo = self._add(
                "NEXT_ASSEMBLY_USAGE_OCCURRENCE", f"'{k}','=>[0:1:1:{k}]','',#{pd},#{kid_pd},$"
            )
            pds = self._add(
                "PRODUCT_DEFINITION_SHAPE", f"'Placement','Placement of an item',#{nauo}"
            )
            idt = self._add("ITEM_DEFINED_TRANSFORMATION", f"'','',#{self.origin},#{self.origin}")
            rr = self._raw(
                f"( REPRESENTATION_RELATIONSHIP('','',#{kid_rep},#{rep}) "
                f"REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#{idt}) "
                "SHAPE_REPRESENTATION_RELATIONSHIP() )"
            )
            self._add("CONTEXT_DEPENDENT_SHAPE_REPRESENTATION", f"#{rr},#{pds}")
        return pd, rep

    def write(self, path):
        for made in self.roots:
            made()
        self.roots = []
        stamp = time.strftime("%Y-%m-%dT%H:%M:%S")
        head = (
            "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('UrbanWB city model'),'2;1');\n"
            f"FILE_NAME('City','{stamp}',(''),(''),'UrbanWB planar STEP writer','UrbanWB',"
            "'Unknown');\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\n"
            "ENDSEC;\nDATA;\n"
        )
        with open(path, "w", encoding="ascii", newline="\n") as f:
            f.write(head)
            f.write("".join(f"#{i}={r};\n" for i, r in enumerate(self.records, 1)))
            f.write("ENDSEC;\nEND-ISO-10303-21;\n")
        return path
