"""IFC4 export with ifcopenshell: IfcProject > IfcSite > IfcBuilding per footprint (parts
as PARTIAL buildings within it) > IfcBuildingStorey per storey, georeferenced with
IfcProjectedCRS + IfcMapConversion (FreeCAD's own exporter writes only a latitude and
longitude). Level 3 writes IfcWall with IfcOpeningElement filled by IfcWindow, IfcSlab per
storey and IfcRoof of roof slabs; levels 1-2 the body as the IfcBuilding's representation
and an IfcRoof.
Property sets, quantities and surface styles go with every element."""

import math
import time
import uuid

import FreeCAD
import ifcopenshell
import ifcopenshell.guid
from shapely.geometry import Point

from .. import __version__
from ..cad.brep.faces import outward_normal, prism_of, reversed_profile
from ..cad.solids import SharedMemo
from ..core.roofs import types as roof_types
from .collect import records
from .ifc_file import IfcFile
from .ifc_geometry import GeometryWriter
from .ifc_georef import map_conversion, site_position
from .ifc_split import (
    polygon_prism,
    prism_solid,
    solid_roof_slabs,
    split_solid,
    upward_areas,
    wall_rings,
)
from .windows import hole_centre, pair_windows

GLASS_TRANSPARENCY = 0.6
# attribute mapping -> who defines the building-use values it reads
CLASSIFICATION_SOURCES = {
    "osm": "OpenStreetMap building=* (wiki.openstreetmap.org/wiki/Key:building)",
    "adv": "AdV Gebäudefunktion (ALKIS/CityGML function codes)",
    "plateau": "PLATEAU building usage codes (MLIT)",
    "gsi": "GSI fundamental geospatial data building types",
}
# (class, predefined type) -> IsExternal and LoadBearing of its Pset_*Common
COMMON_FLAGS = {
    ("IfcWall", None): {"IsExternal": True, "LoadBearing": True},
    ("IfcSlab", "FLOOR"): {"IsExternal": False, "LoadBearing": True},
    ("IfcSlab", "ROOF"): {"IsExternal": True, "LoadBearing": False},
    ("IfcRoof", None): {"IsExternal": True},
    ("IfcWindow", None): {"IsExternal": True},
    ("IfcPlate", None): {"IsExternal": True},
}
MAPS_KEPT = 1024  # window prototypes remembered (looked up by geometry_key: any number)


# GlobalIds are name-based UUIDs (uuid5) under this namespace of the source's identity and
# the entity's role: the same input gives the same ids, and a changed building changes only
# its own (issue tracking, BCF and model comparison follow an element across runs).
ID_NAMESPACE = uuid.uuid5(uuid.NAMESPACE_URL, "urbanwb:ifc")


class Ids:
    """GlobalIds from keys: `ids("building", "way/123")`. A key met twice (two elements of
    one name) is told apart by its count, in the writer's fixed order."""

    def __init__(self, source):
        self.ns = uuid.uuid5(ID_NAMESPACE, source or "UrbanWB city")
        self.used = set()

    def __call__(self, *key):
        text = "/".join(str(k) for k in key)
        name, n = text, 0
        while name in self.used:
            n += 1
            name = f"{text}#{n}"
        self.used.add(name)
        return ifcopenshell.guid.compress(uuid.uuid5(self.ns, name).hex)


class IfcWriter:
    def __init__(self, georeference, project_name="UrbanWB city", source=None, mapping=None):
        f = self.f = IfcFile(schema="IFC4")
        # geometry: swept solids, B-reps and face sets, as the Design Transfer View allows
        f.header.file_description.description = ("ViewDefinition [DesignTransferView_V1.0]",)
        _guid = self.ids = Ids(source)
        self.g = GeometryWriter(f)
        person = f.createIfcPerson(None, None, "UrbanWB")
        org = f.createIfcOrganization(None, "UrbanWB")
        app = f.createIfcApplication(org, __version__, "UrbanWB", "UrbanWB")
        now = int(time.time())
        self.history = f.createIfcOwnerHistory(  # ADDED needs its date (CorrectChangeAction)
            f.createIfcPersonAndOrganization(person, org),
            app,
            None,
            "ADDED",
            now,
            None,
            None,
            now,
        )
        units = [
            f.createIfcSIUnit(None, "LENGTHUNIT", None, "METRE"),
            f.createIfcSIUnit(None, "AREAUNIT", None, "SQUARE_METRE"),
            f.createIfcSIUnit(None, "VOLUMEUNIT", None, "CUBIC_METRE"),
            f.createIfcSIUnit(None, "PLANEANGLEUNIT", None, "RADIAN"),
        ]
        self.metre = units[0]
        wcs = self.identity = f.createIfcAxis2Placement3D(self.g.point((0.0, 0.0, 0.0)), None, None)
        self.context = f.createIfcGeometricRepresentationContext(
            None, "Model", 3, 1.0e-5, wcs, f.createIfcDirection((0.0, 1.0))
        )
        self.body = f.createIfcGeometricRepresentationSubContext(
            "Body", "Model", None, None, None, None, self.context, None, "MODEL_VIEW", None
        )
        self.project = f.createIfcProject(
            _guid("project"),
            self.history,
            project_name,
            None,
            None,
            None,
            None,
            [self.context],
            f.createIfcUnitAssignment(units),
        )
        self.map_conversion = map_conversion(f, self.context, self.metre, georeference)
        self.site_placement = f.createIfcLocalPlacement(None, wcs)
        lat, lon = site_position(georeference)
        self.site = f.createIfcSite(
            _guid("site"),
            self.history,
            "Site",
            None,
            None,
            self.site_placement,
            None,
            None,
            "ELEMENT",
            lat,
            lon,
            float(georeference.origin_h),
            None,
            None,
        )
        self.origin_h = float(georeference.origin_h)
        self._aggregate(self.project, [self.site])
        self.buildings = []
        self._styles = {}
        self._maps = SharedMemo(MAPS_KEPT)  # solid -> (its placement, IfcRepresentationMap, style)
        self._shared = {}  # (pset name, values) -> (IfcPropertySet, [objects])
        self._lift = {}  # placement id -> the local z it stands at (its origin's, in the site)
        self._downs = {}  # z -> the axis placement back down by z, to the site's frame
        self._materials = {}  # name -> IfcMaterial, or (glass, frame) -> constituent set
        self._uses = {}  # material entity id -> (material, [elements])
        self._rec = None  # the BuildingRecord being written (its materials)
        # building use as the source classifies it (OSM building=*, the AdV function code)
        self.classification = f.createIfcClassification(
            CLASSIFICATION_SOURCES.get(mapping or "", mapping or "source attributes"),
            None,
            None,
            f"building use ({mapping or 'source'})",
            "the building type attribute of the input, as the attribute mapping reads it",
            None,
            None,
        )
        self._classes = {}  # building type -> (IfcClassificationReference, [buildings])
        self.counts = {
            "IfcBuilding": 0,
            "IfcWall": 0,
            "IfcWindow": 0,
            "IfcOpeningElement": 0,
            "IfcSlab": 0,
            "IfcRoof": 0,
            "IfcBuildingElementProxy": 0,
        }

    # ---- project-level -----------------------------------------------------------
    def _aggregate(self, whole, parts):
        if parts:
            self.f.createIfcRelAggregates(
                self.ids(whole.GlobalId, "aggregates"), self.history, None, None, whole, parts
            )

    def _contain(self, structure, elements):
        if elements:
            self.f.createIfcRelContainedInSpatialStructure(
                self.ids(structure.GlobalId, "contains"),
                self.history,
                None,
                None,
                elements,
                structure,
            )

    def _pset(self, target, name, values, quantities=False):
        f = self.f
        props = []
        for key, value in values.items():
            if value is None:
                continue
            if quantities:
                kind, v = value
                if kind == "length":
                    props.append(f.createIfcQuantityLength(key, None, None, float(v), None))
                elif kind == "area":
                    props.append(f.createIfcQuantityArea(key, None, None, float(v), None))
                else:
                    props.append(f.createIfcQuantityVolume(key, None, None, float(v), None))
                continue
            measure = template_measure(name, key)
            if measure is not None:
                nv = typed(f, measure, value)
            elif isinstance(value, bool):
                nv = f.create_entity("IfcBoolean", value)
            elif isinstance(value, int):
                nv = f.create_entity("IfcInteger", value)
            elif isinstance(value, float):
                nv = f.create_entity("IfcReal", value)
            else:
                nv = f.create_entity("IfcLabel" if len(str(value)) < 255 else "IfcText", str(value))
            props.append(f.createIfcPropertySingleValue(str(key), None, nv, None))
        if not props:
            return
        gid = self.ids(target.GlobalId, name)
        if quantities:
            pset = f.createIfcElementQuantity(gid, self.history, name, None, None, props)
        else:
            pset = f.createIfcPropertySet(gid, self.history, name, None, props)
        f.createIfcRelDefinesByProperties(
            self.ids(gid, "defines"), self.history, None, None, [target], pset
        )

    def _shared_pset(self, target, name, values):
        """A property set whose values many objects share (every storey's
        Pset_BuildingStoreyCommon is one of two): made once, and related to all its objects
        by one IfcRelDefinesByProperties when the file is written."""
        key = (name, tuple(sorted(values.items())))
        if key not in self._shared:
            f = self.f
            props = [  # typed as the template types them (AboveGround: IfcLogical)
                f.createIfcPropertySingleValue(
                    k, None, f.create_entity(template_measure(name, k) or "IfcBoolean", v), None
                )
                if isinstance(v, bool)
                else f.createIfcPropertySingleValue(
                    k, None, f.create_entity("IfcLabel", str(v)), None
                )
                for k, v in values.items()
            ]
            self._shared[key] = (
                f.createIfcPropertySet(self.ids("shared", key), self.history, name, None, props),
                [],
            )
        self._shared[key][1].append(target)

    def _style(self, rgb, transparency=0.0):
        key = (tuple(round(c, 4) for c in rgb), transparency)
        if key not in self._styles:
            f = self.f
            colour = f.createIfcColourRgb(None, *map(float, key[0]))
            shading = f.createIfcSurfaceStyleShading(colour, float(transparency))
            self._styles[key] = f.createIfcSurfaceStyle(
                "rgb(%d,%d,%d)" % tuple(round(c * 255) for c in key[0]), "BOTH", [shading]
            )
        return self._styles[key]

    def _shape(self, items, rgb, transparency=0.0, down=0.0):
        """A product's Body of `items`, written in the site's frame. `down` (m): the height
        its product stands at (a building at its ground), which one mapped item takes off."""
        f = self.f
        style = self._style(rgb, transparency)
        for item in items:
            f.createIfcStyledItem(item, [style], None)
        rep = f.createIfcShapeRepresentation(self.body, "Body", _representation_type(items), items)
        if down:
            op = f.createIfcCartesianTransformationOperator3D(
                None, None, self.g.point((0.0, 0.0, -float(down))), 1.0, None
            )
            mapped = f.createIfcMappedItem(f.createIfcRepresentationMap(self.identity, rep), op)
            rep = f.createIfcShapeRepresentation(
                self.body, "Body", "MappedRepresentation", [mapped]
            )
        return f.createIfcProductDefinitionShape(None, None, [rep])

    def _mapped(self, solid, style):
        """IfcMappedItem of a window pane or frame. They are placed copies of one prototype
        per window size (the same TShape), so the first copy met becomes an
        IfcRepresentationMap, styled once, and every copy maps it with its placement
        relative to that first one: a window costs a transform, not a profile and a solid."""
        f = self.f
        known = self._maps.find(solid, lambda v: v[2] is style)
        if known is None:
            item = self.g.solid(solid)[0]
            f.createIfcStyledItem(item, [style], None)
            rep = f.createIfcShapeRepresentation(
                self.body, "Body", _representation_type([item]), [item]
            )
            known = self._maps.add(
                solid, (solid.Placement, f.createIfcRepresentationMap(self.identity, rep), style)
            )
        place, rmap = known[0], known[1]
        t = solid.Placement.multiply(place.inverse())  # this copy = t x the first one
        x, y, z = [
            self.g.direction(tuple(t.Rotation.multVec(FreeCAD.Vector(*e))))
            for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1))
        ]
        op = f.createIfcCartesianTransformationOperator3D(
            x, y, self.g.point(tuple(c / 1000 for c in t.Base)), 1.0, z
        )
        return f.createIfcMappedItem(rmap, op)

    def _placement(self, rel):
        """A local placement at the site's height under `rel`: element geometry is written
        in the site's frame, so under a building or storey, which stand at their heights,
        it is moved back down by theirs (one shared axis placement per height)."""
        lift = self._lift.get(rel.id(), 0.0) if rel is not None else 0.0
        if not lift:
            return self.f.createIfcLocalPlacement(rel, self.identity)
        down = self._downs.get(lift)
        if down is None:
            down = self._downs[lift] = self.f.createIfcAxis2Placement3D(
                self.g.point((0.0, 0.0, -lift)), None, None
            )
        return self.f.createIfcLocalPlacement(rel, down)

    def _at(self, rel, z):
        """A placement under `rel` standing at local height z (m, the site's frame): a
        building at its ground, a storey at its floor."""
        z = float(z)
        lift = self._lift.get(rel.id(), 0.0) if rel is not None else 0.0
        dz = z - lift
        axis = (
            self.f.createIfcAxis2Placement3D(self.g.point((0.0, 0.0, dz)), None, None)
            if abs(dz) > 0
            else self.identity
        )
        place = self.f.createIfcLocalPlacement(rel, axis)
        if z:
            self._lift[place.id()] = z
        return place

    # ---- buildings ---------------------------------------------------------------
    def _material(self, name, category):
        if name not in self._materials:
            self._materials[name] = self.f.createIfcMaterial(name, None, category)
        return self._materials[name]

    def _associate(self, el, predefined=None):
        """The element's material from its building's parameter set: walls and bodies the
        wall's, roofs and roof slabs the roof's, floor slabs the slab's, windows glass in a
        frame (an IfcMaterialConstituentSet)."""
        m = (self._rec.materials if self._rec is not None else None) or {}
        cls = el.is_a()
        if cls == "IfcWindow" and self._rec is not None and self._rec.glass_band:
            if not m.get("frame"):  # a frame in an opening: the band's glass is a plate
                return
            material = self._material(m["frame"], "frame")
        elif cls == "IfcWindow":
            key = ("window", m.get("glass"), m.get("frame"))
            if None in key[1:]:
                return
            if key not in self._materials:
                f = self.f
                parts = [
                    f.createIfcMaterialConstituent(
                        role, None, self._material(name, role), None, role
                    )
                    for role, name in (("glass", key[1]), ("frame", key[2]))
                ]
                self._materials[key] = f.createIfcMaterialConstituentSet(
                    f"{key[1]} in {key[2]}", None, parts
                )
            material = self._materials[key]
        else:
            role = {
                "IfcWall": "wall",
                "IfcPlate": "glass",
                "IfcRoof": "roof",
                "IfcSlab": "roof" if predefined == "ROOF" else "slab",
            }.get(cls)
            if role is None or not m.get(role):
                return
            material = self._material(m[role], role)
        self._uses.setdefault(material.id(), (material, []))[1].append(el)

    def add_building(self, rec):
        """Write one BuildingRecord; returns its IfcBuilding."""
        b = self._building(rec, self.site_placement, "ELEMENT")
        self.buildings.append(b)
        return b

    def _building(self, rec, rel, composition):
        f = self.f
        self._rec = rec
        place = self._at(rel, rec.ground)  # 0,00 of the building is its ground
        b = f.createIfcBuilding(
            self.ids("building", rec.id),
            self.history,
            rec.id,
            rec.building_type,
            rec.role,
            place,
            None,
            rec.id,
            composition,
            self.origin_h + rec.ground,
            self.origin_h + rec.ground,
            self._address(rec.attrs),
        )
        self.counts["IfcBuilding"] += 1
        if rec.building_type:
            ref = self._classes.get(rec.building_type)
            if ref is None:
                ref = self._classes[rec.building_type] = (
                    self.f.createIfcClassificationReference(
                        None, rec.building_type, rec.building_type, self.classification, None, None
                    ),
                    [],
                )
            ref[1].append(b)
        if composition == "ELEMENT":
            self.f.createIfcRelAggregates(
                self.ids(b.GlobalId, "on site"), self.history, None, None, self.site, [b]
            )
        self._pset(
            b,
            "Pset_BuildingCommon",
            {
                "Reference": rec.id,
                "BuildingID": rec.id,
                "IsPermanentID": False,
                "NumberOfStoreys": int(rec.storeys) if not rec.children else None,
                "YearOfConstruction": rec.attrs.get("start_date")
                or rec.attrs.get("construction_year"),
            },
        )
        self._pset(b, "UrbanWB_SourceAttributes", dict(sorted(rec.attrs.items())))
        self._pset(
            b,
            "UrbanWB_Build",
            {
                "Status": rec.status,
                "Reason": rec.reason or None,
                "RoofShape": rec.roof_shape,
                "ParameterSet": rec.parameter_set,
                "LevelOfDetail": int(rec.detail),
                "Role": rec.role,
            },
        )
        if rec.children:
            parts = [self._building(c, place, "PARTIAL") for c in rec.children]
            self._aggregate(b, parts)
            self._pset(  # the building's totals over its parts
                b,
                "Qto_BuildingBaseQuantities",
                {
                    "Height": (
                        "length",
                        max(c.top for c in rec.children) - min(c.base for c in rec.children),
                    ),
                    "FootprintArea": ("area", rec.footprint_area),
                    "GrossVolume": ("volume", rec.enclosed),
                },
                quantities=True,
            )
            return b
        self._pset(
            b,
            "Qto_BuildingBaseQuantities",
            {
                "Height": ("length", rec.top - rec.base),
                "EavesHeight": ("length", rec.eave - rec.base) if rec.eave is not None else None,
                "FootprintArea": ("area", rec.footprint_area),
                "GrossVolume": ("volume", rec.enclosed),
            },
            quantities=True,
        )
        if rec.parts:
            self._storeys_and_elements(rec, b, place)
        return b

    def _address(self, attrs):
        """IfcPostalAddress of the source's address attributes (OSM addr:*), or None."""
        a = {k[5:]: v for k, v in attrs.items() if k.startswith("addr:") and v}
        street = " ".join(x for x in (a.get("street"), a.get("housenumber")) if x)
        if not (street or a.get("city") or a.get("postcode")):
            return None
        return self.f.createIfcPostalAddress(
            None,
            None,
            None,
            None,
            [street] if street else None,
            None,
            a.get("city") or a.get("place"),
            a.get("state") or a.get("province"),
            a.get("postcode"),
            a.get("country"),
        )

    def _storeys_and_elements(self, rec, b, place):
        f = self.f
        n = max(1, int(rec.storeys))
        h = rec.storey_height or 3.0
        storeys = []
        for i in range(n):
            floor = rec.base + i * h  # local z
            s = f.createIfcBuildingStorey(
                self.ids(b.GlobalId, "storey", i),
                self.history,
                f"{rec.id} storey {i}",
                None,
                None,
                self._at(place, floor),
                None,
                str(i),
                "ELEMENT",
                floor - rec.ground,  # above the building's 0,00 (ElevationOfRefHeight)
            )
            self._shared_pset(
                s, "Pset_BuildingStoreyCommon", {"EntranceLevel": i == 0, "AboveGround": True}
            )
            storeys.append(s)
        self._aggregate(b, storeys)

        def storey_of(zmin):
            return min(max(int(math.floor((zmin - rec.base) / h + 1e-6)), 0), n - 1)

        contained = {i: [] for i in range(n)}
        parts = {p.name: p for p in rec.parts}
        if "Walls" in parts:
            self._level3(rec, parts, storeys, storey_of, contained)
        else:
            self._level2(rec, b, rec.parts[0].solids, storeys, storey_of, contained)
        for i, els in contained.items():
            self._contain(storeys[i], els)

    def _element(
        self, ifc_class, name, solids, rgb, storey, predefined=None, transparency=0.0, items=None
    ):
        items = items if items is not None else [self.g.solid(s)[0] for s in solids]
        shape = self._shape(items, rgb, transparency)
        el = self.f.create_entity(
            ifc_class,
            GlobalId=self.ids(ifc_class, name),
            OwnerHistory=self.history,
            Name=name,
            ObjectPlacement=self._placement(storey.ObjectPlacement),
            Representation=shape,
        )
        if predefined and hasattr(el, "PredefinedType"):
            el.PredefinedType = predefined
        self.counts[ifc_class] = self.counts.get(ifc_class, 0) + 1
        self._common(el, predefined)
        self._associate(el, predefined)
        return el

    def _common(self, el, predefined=None):
        """Pset_<Class>Common with IsExternal and LoadBearing, as a reviewer filters by them:
        walls, roofs, windows and level-2 bodies are the envelope; floor slabs are inside."""
        cls = el.is_a()
        flags = COMMON_FLAGS.get((cls, predefined)) or COMMON_FLAGS.get((cls, None))
        if flags is not None:
            self._shared_pset(el, f"Pset_{cls[3:]}Common", flags)

    def _quantities(self, el, name, solids=(), extra=None, volume=None):
        vol = volume if volume is not None else sum(s.Volume for s in solids) / 1e9
        q = {"NetVolume": ("volume", vol)}
        q.update(extra or {})
        self._pset(el, name, q, quantities=True)

    def _level2(self, rec, b, solids, storeys, storey_of, contained):
        """Levels 1-2: the body below the eaves is the IfcBuilding's own Body representation
        (a massing body: not one wall, slab or element a reviewer could take off, and no
        proxy); the roof (level 2) an IfcRoof per solid."""
        body = []
        for solid in solids:
            if rec.detail < 2:
                prism = prism_of(solid)
                item = self.g.extrusion(prism) if prism is not None else None
                body.append(item if item is not None else self.g.brep(solid))
                continue
            sp = split_solid(solid, rec.roof_shape == "flat", rec.slab_thickness)
            body += [self.g.extrusion(p) for p in sp.body_prisms]
            body += [self.g.solid(s)[0] for s in sp.body_solids]
            z = sp.eave if sp.eave is not None else solid.BoundBox.ZMin / 1000
            storey = storeys[storey_of(z)]
            if sp.roof_slabs:
                roof = self._roof_of_slabs(
                    rec, sp.roof_slabs, rec.roof_colour, storey, sp.roof_areas
                )
            elif sp.roof_solids:
                roof = self._element(
                    "IfcRoof",
                    f"{rec.id} roof",
                    sp.roof_solids,
                    rec.roof_colour,
                    storey,
                    predefined=_roof_type(rec.roof_shape),
                )
                self._roof_quantities(roof, sp.roof_areas)
            else:
                continue
            contained[storey_of(z)].append(roof)
        if body:
            b.Representation = self._shape(body, rec.wall_colour, down=rec.ground)

    def _roof_quantities(self, roof, areas):
        """Qto_RoofBaseQuantities of roof surfaces of (gross, projected) m2 (roof_areas)."""
        gross, projected = areas
        self._pset(
            roof,
            "Qto_RoofBaseQuantities",
            {
                "GrossArea": ("area", gross),
                "NetArea": ("area", gross),
                "ProjectedArea": ("area", projected),
            },
            quantities=True,
        )

    def _roof_of_slabs(self, rec, slabs, rgb, storey, areas):
        """IfcRoof aggregating one IfcSlab ROOF per roof plane (the roof itself when one);
        `areas`: of its surfaces (roof_areas)."""
        if len(slabs) == 1:
            roof = self._element(
                "IfcRoof",
                f"{rec.id} roof",
                [],
                rgb,
                storey,
                predefined=_roof_type(rec.roof_shape),
                items=[self.g.polygonal(slabs[0][0])],
            )
            self._roof_quantities(roof, areas)
            return roof
        roof = self.f.create_entity(
            "IfcRoof",
            GlobalId=self.ids("IfcRoof", f"{rec.id} roof"),
            OwnerHistory=self.history,
            Name=f"{rec.id} roof",
            ObjectPlacement=self._placement(storey.ObjectPlacement),
            PredefinedType=_roof_type(rec.roof_shape),
        )
        self.counts["IfcRoof"] += 1
        self._common(roof)
        self._associate(roof)
        self._roof_quantities(roof, areas)
        parts = []
        for k, (faces, vol) in enumerate(slabs):
            s = self._element(
                "IfcSlab",
                f"{rec.id} roof slab {k + 1}",
                [],
                rgb,
                storey,
                predefined="ROOF",
                items=[self.g.polygonal(faces)],
            )
            self._quantities(s, "Qto_SlabBaseQuantities", volume=vol)
            parts.append(s)
        self._aggregate(roof, parts)
        return roof

    def _roof(self, rec, part, storey):
        """The IfcRoof of a level-3 roof part: roof slabs where its solids allow."""
        slabs = []
        for solid in part.solids:
            s = solid_roof_slabs(solid)
            if s is None:
                slabs = None
                break
            slabs += s
        if slabs:
            return self._roof_of_slabs(rec, slabs, part.colour, storey, roof_areas(part.solids))
        roof = self._element(
            "IfcRoof",
            f"{rec.id} roof",
            part.solids,
            part.colour,
            storey,
            predefined=_roof_type(rec.roof_shape),
        )
        self._roof_quantities(roof, roof_areas(part.solids))
        return roof

    def _level3(self, rec, parts, storeys, storey_of, contained):  # noqa: C901
        walls = parts["Walls"]
        prisms = [self.g.prism(s) for s in walls.solids]
        holes = [(p, h) for p in prisms if p is not None for h in p.holes]
        rings = wall_rings(walls.solids) if None not in prisms else None
        if rings is not None:  # check: the rings less the openings are the walls exactly
            full = sum(g.area * (z1 - z0) for g, z0, z1 in rings)
            cut = sum(p.depth * _profile_area(h) for p, h in holes)
            # the walls' volume from their prisms (prism_of: exactly depth x area), not
            # integrated over every wall's hundreds of faces again
            walls_m3 = sum(p.depth * p.area for p in prisms)
            if abs(full - cut - walls_m3) > 1e-6 * full:
                rings = None
        glass, frames = parts["Glass"], parts.get("WindowFrames")
        # what marks each window: its pane, or with the method's glass band (one plate
        # behind all the openings) its frame
        marks, framed = (frames, None) if rec.glass_band else (glass, frames)
        ring_cuts = {}  # window index -> (centre, opening body), walls cut as one ring (below)
        if rings is None and None in prisms and marks is not None:
            rings, ring_cuts = self._ring_openings(rec, walls, marks, framed)
        through = {}  # pane index -> (wall element, opening body)
        openings = []  # (wall element, prism, hole profile)
        if rings is not None:
            for k, (g, z0, z1) in enumerate(rings):  # a wall a storey, in its storey
                storey = storey_of(z0)
                wall = self._element(
                    "IfcWall",
                    f"{rec.id} wall {k + 1}",
                    [],
                    walls.colour,
                    storeys[storey],
                    predefined="SOLIDWALL",
                    items=[self.g.extrusion(polygon_prism(g, z0, z1))],
                )
                around = g.buffer(1e-3)

                def inside(c, z0=z0, z1=z1, around=around):
                    return z0 < c[2] < z1 and around.contains(Point(c[:2]))

                mine = [(p, h) for p, h in holes if inside(hole_centre(p, h))]
                self._quantities(
                    wall,
                    "Qto_WallBaseQuantities",
                    volume=g.area * (z1 - z0) - sum(p.depth * _profile_area(h) for p, h in mine),
                    extra={"Height": ("length", z1 - z0)},
                )
                contained[storey].append(wall)
                openings += [(wall, p, h) for p, h in mine]
                near = g.buffer(rec.wall_thickness + 0.05)  # a pane may sit at the inner face
                for i, (centre, body) in ring_cuts.items():
                    if i not in through and inside(centre, around=near):
                        through[i] = (wall, body)
        else:  # walls as they are, their openings already in them
            for k, (solid, prism) in enumerate(zip(walls.solids, prisms)):
                item = self.g.extrusion(prism) if prism is not None else None
                wall = self._element(
                    "IfcWall",
                    f"{rec.id} wall {k + 1}",
                    [solid],
                    walls.colour,
                    storeys[0],
                    predefined="SOLIDWALL",
                    items=[item] if item is not None else None,
                )
                self._quantities(wall, "Qto_WallBaseQuantities", [solid])
                contained[storey_of(solid.BoundBox.ZMin / 1000)].append(wall)
        windows = pair_windows(
            marks.solids if marks else [],
            framed.solids if framed else [],
            [(p, h) for _, p, h in openings],
        )
        if rec.glass_band:
            self._glass_band(rec, glass, storeys, contained)
        for k, (pane, frame, hole_index) in enumerate(windows):
            z = pane.BoundBox.ZMin / 1000
            storey = storeys[storey_of(z)]
            if rec.glass_band:  # the window is its frame
                items = [self._mapped(pane, self._style(frames.colour))]
            else:
                items = [self._mapped(pane, self._style(glass.colour, GLASS_TRANSPARENCY))]
            if frame is not None:
                items.append(self._mapped(frame, self._style(frames.colour)))
            rep = self.f.createIfcShapeRepresentation(
                self.body, "Body", "MappedRepresentation", items
            )
            bb = pane.BoundBox
            win = self.f.createIfcWindow(
                self.ids("IfcWindow", f"{rec.id} window {k + 1}"),
                self.history,
                f"{rec.id} window {k + 1}",
                None,
                None,
                self._placement(storey.ObjectPlacement),
                self.f.createIfcProductDefinitionShape(None, None, [rep]),
                None,
                bb.ZLength / 1000,
                max(bb.XLength, bb.YLength) / 1000,
                "WINDOW",
                None,
                None,
            )
            self.counts["IfcWindow"] += 1
            self._common(win)
            self._associate(win)
            contained[storey_of(z)].append(win)
            if hole_index is not None or k in through:
                if hole_index is not None:
                    wall, prism, hole = openings[hole_index]
                    # a hole winds clockwise in its wall's profile: as an opening's own outline,
                    # counter-clockwise (ifcopenshell turned a wall inside out cutting it)
                    body = self.g.extrusion(
                        prism, outer=reversed_profile(hole), holes=[], extra=0.02, shift=0.01
                    )
                else:
                    wall, body = through[k]
                orep = self.f.createIfcShapeRepresentation(self.body, "Body", "SweptSolid", [body])
                op = self.f.createIfcOpeningElement(
                    self.ids("IfcOpeningElement", f"{rec.id} opening {k + 1}"),
                    self.history,
                    f"{rec.id} opening {k + 1}",
                    None,
                    None,
                    self._placement(wall.ObjectPlacement),
                    self.f.createIfcProductDefinitionShape(None, None, [orep]),
                    None,
                    "OPENING",
                )
                self.counts["IfcOpeningElement"] += 1
                self.f.createIfcRelVoidsElement(
                    self.ids(op.GlobalId, "voids"), self.history, None, None, wall, op
                )
                self.f.createIfcRelFillsElement(
                    self.ids(op.GlobalId, "fills"), self.history, None, None, op, win
                )
        for solid in parts["Slabs"].solids:
            z = solid.BoundBox.ZMin / 1000
            s = self._element(
                "IfcSlab",
                f"{rec.id} slab {storey_of(z)}",
                [solid],
                parts["Slabs"].colour,
                storeys[storey_of(z)],
                predefined="FLOOR",
            )
            self._quantities(s, "Qto_SlabBaseQuantities", [solid])
            contained[storey_of(z)].append(s)
        roof = parts["Roof"]
        if roof.solids:
            i = storey_of(_zmin(roof.solids))
            contained[i].append(self._roof(rec, roof, storeys[i]))

    def _glass_band(self, rec, glass, storeys, contained):
        """The method's glass band (between the footprint and the inside contour, over the
        walls' height) as IfcPlate curtain panels, one per ring: glass behind every opening."""
        for k, solid in enumerate(glass.solids):
            plate = self._element(
                "IfcPlate",
                f"{rec.id} glass {k + 1}",
                [solid],
                glass.colour,
                storeys[0],
                predefined="CURTAIN_PANEL",
                transparency=GLASS_TRANSPARENCY,
            )
            self._quantities(plate, "Qto_PlateBaseQuantities", [solid])
            contained[0].append(plate)

    def _ring_openings(self, rec, walls, glass, frames):
        """(rings, {pane index: (centre, opening body)}) for walls made as one ring cut by
        every window at once (no mitred pieces: the ring is no prism along any axis, and was
        written as it is, its windows in no opening). The ring before the cut is its plan
        extruded (wall_rings), each hole its window frame's outline through the wall; this
        is used only where the ring less those openings is the wall solid exactly (OCC),
        else (None, {}) and the walls stay as they are."""
        import Part

        from ..cad.solids import prism as plan_prism

        rings = wall_rings(walls.solids)
        panes = glass.solids
        if rings is None or not panes:
            return None, {}
        windows = pair_windows(panes, frames.solids if frames else [], [])
        reach = rec.wall_thickness + 0.05
        cutters, bodies = [], {}
        for k, (pane, frame, _) in enumerate(windows):
            pr = self.g.prism(frame if frame is not None else pane)
            if pr is None or pr.outer.kind != "segments":
                return None, {}
            cutters.append(prism_solid(pr, reach))
            c = pane.BoundBox.Center
            bodies[k] = (
                (c.x / 1000, c.y / 1000, c.z / 1000),
                self.g.extrusion(pr, holes=[], extra=2 * reach, shift=reach),
            )
        full = Part.makeCompound([plan_prism(g, z0, z1) for g, z0, z1 in rings])
        cut = full.cut(Part.makeCompound(cutters))
        want = sum(s.Volume for s in walls.solids)
        if abs(cut.Volume - want) > 1e-6 * full.Volume:
            return None, {}
        return rings, bodies

    def write(self, path):
        for pset, targets in self._shared.values():
            self.f.createIfcRelDefinesByProperties(
                self.ids(pset.GlobalId, "defines"), self.history, None, None, targets, pset
            )
        self._shared.clear()
        for material, elements in self._uses.values():
            self.f.createIfcRelAssociatesMaterial(
                self.ids("material", material.Name), self.history, None, None, elements, material
            )
        self._uses.clear()
        for use, (ref, buildings) in self._classes.items():
            self.f.createIfcRelAssociatesClassification(
                self.ids("classified", use), self.history, None, None, buildings, ref
            )
        self._classes.clear()
        self.f.write(path)
        return path


_MEASURES = {}  # (property-set template, property) -> its IfcValue type, or None


def template_measure(pset, prop):
    """The value type IFC4's template gives a property of a standard set (Pset_*), else None."""
    if not pset.startswith("Pset_"):
        return None
    if pset not in _MEASURES:
        import ifcopenshell.util.pset

        t = ifcopenshell.util.pset.get_template("IFC4").get_by_name(pset)
        _MEASURES[pset] = {
            p.Name: p.PrimaryMeasureType for p in (t.HasPropertyTemplates if t else [])
        }
    return _MEASURES[pset].get(prop)


def typed(f, measure, value):
    """An IfcValue of the template's type (IfcLogical, IfcIdentifier, IfcInteger, ...)."""
    if measure in ("IfcBoolean", "IfcLogical"):
        return f.create_entity(measure, bool(value))
    if measure in ("IfcInteger", "IfcCountMeasure"):
        return f.create_entity(measure, int(value))
    if measure in ("IfcLabel", "IfcIdentifier", "IfcText"):
        return f.create_entity(measure, str(value))
    return f.create_entity(measure, float(value))


def roof_areas(solids):
    """(surface area, area projected on plan) in m2 of the upward faces of solids."""
    faces = [(f, outward_normal(f)) for s in solids for f in s.Faces]
    return upward_areas(faces)


def _representation_type(items):
    kinds = {i.is_a() for i in items}
    return (
        "SweptSolid"
        if kinds == {"IfcExtrudedAreaSolid"}
        else "Brep"
        if kinds == {"IfcFacetedBrep"}
        else "Tessellation"
        if kinds <= {"IfcTriangulatedFaceSet", "IfcPolygonalFaceSet"}
        else "SolidModel"
    )


def _profile_area(prof):
    pts = [q for s in prof.segments for q in s.points[:-1]]
    return abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]))) / 2


def _zmin(solids):
    return min(s.BoundBox.ZMin for s in solids) / 1000


def _roof_type(shape):
    rt = roof_types.get(shape)
    return rt.ifc if rt is not None else "NOTDEFINED"


def export_ifc(buildings, georeference, path, progress=None, source=None, mapping=None):
    """Write the IFC4 file of Building objects; returns (path, counts). `source`: the
    input's identity (its file name), which the GlobalIds are derived from; `mapping`: the
    attribute mapping, whose building-type values classify the buildings' use."""
    w = IfcWriter(georeference, source=source, mapping=mapping)
    for rec in records(buildings):
        w.add_building(rec)
        if progress:
            progress(1)
    w.write(path)
    return path, w.counts


def write_ifc(job):
    """formats.FORMATS' IFC writer: an ExportJob's buildings (export/job.py)."""
    return export_ifc(
        job.buildings,
        job.georeference,
        job.path,
        progress=job.progress,
        source=job.source,
        mapping=job.mapping,
    )
