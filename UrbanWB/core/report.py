"""The run report: one entry per input feature, so nothing is ever silently dropped."""

import json
import os
from collections import Counter
from dataclasses import asdict, dataclass, field
from typing import List, Optional

STATUSES = ("built", "fallback", "failed", "skipped")


@dataclass
class ReportEntry:
    id: str
    status: str
    reason: Optional[str] = None
    role: str = "building"
    parent: Optional[str] = None
    volume_m3: Optional[float] = None
    height_m: Optional[float] = None
    area_m2: Optional[float] = None
    roof_shape: Optional[str] = None
    footprint_class: Optional[str] = None
    turn_string: Optional[str] = None
    pieces: Optional[int] = None
    ellipse: Optional[dict] = None
    removed_vertices: Optional[int] = None
    max_snap_m: Optional[float] = None
    footprint_deviation_m: Optional[float] = None  # Hausdorff distance, built base to source
    storeys: Optional[int] = None
    parameter_set: Optional[str] = None
    windows: Optional[int] = None  # level 3: openings with glass
    cad_tree: Optional[str] = None  # tree mode: "tree", or why it stays a solid
    ground_m: Optional[float] = None  # height of its ground (the city's vertical datum)
    ground_source: Optional[str] = None  # where that height comes from (core/ground.py)
    warnings: List[str] = field(default_factory=list)
    repairs: List[str] = field(default_factory=list)
    defaulted: List[str] = field(default_factory=list)


def property_id(fid):
    """`fid` as a FreeCAD string property holds it (a Building's SourceId, and the exports
    made from it): a C string ends at a NUL byte, so an id with one is written JSON-escaped
    (`a\\u0000b`); any other id as it is. report.json keeps the id whole."""
    return json.dumps(fid)[1:-1] if "\x00" in fid else fid


@dataclass
class Report:
    source: str
    format: str
    entries: List[ReportEntry] = field(default_factory=list)
    georeference: dict = field(default_factory=dict)
    notes: List[str] = field(default_factory=list)
    roads: List[dict] = field(default_factory=list)  # one line per road centre line
    ignored: dict = field(default_factory=dict)
    timings_s: dict = field(default_factory=dict)
    outputs: dict = field(default_factory=dict)

    def entry(self, fid):
        """The entry of a feature id, or of its property_id (a Building's SourceId; indexed:
        this runs once per building)."""
        index = self.__dict__.get("_index")
        if index is None or self.__dict__.get("_indexed") != len(self.entries):
            index = {property_id(e.id): e for e in self.entries}
            index.update({e.id: e for e in self.entries})
            self.__dict__.update(_index=index, _indexed=len(self.entries))
        return index.get(fid)

    def summary(self):
        status = Counter(e.status for e in self.entries)
        roles = Counter(e.role for e in self.entries)
        built = [e for e in self.entries if e.status in ("built", "fallback") and e.parent is None]
        return {
            "features": len(self.entries),
            **{s: status.get(s, 0) for s in STATUSES},
            "buildings": roles.get("building", 0),
            "building_parts": roles.get("building:part", 0),
            "top_level_solids": len(built),
            "repaired": sum(1 for e in self.entries if e.repairs),
            "with_warnings": sum(1 for e in self.entries if e.warnings),
            "volume_m3": round(sum(e.volume_m3 or 0.0 for e in built), 3),
            "roads": sum(1 for r in self.roads if r["status"] == "built"),
            "roads_failed": sum(1 for r in self.roads if r["status"] == "failed"),
            "roads_skipped": sum(1 for r in self.roads if r["status"] == "skipped"),
            **self._tree_summary(),
            "ground_sources": dict(
                Counter(
                    (e.ground_source or "").split(" of its ")[0]
                    for e in self.entries
                    if e.ground_source and e.status in ("built", "fallback")
                )
            ),
            "footprint_classes": dict(
                Counter(e.footprint_class for e in self.entries if e.footprint_class)
            ),
        }

    def describe(self):
        """The summary as a sentence for the Report view: '683 features: 677 built,
        5 fallback, 1 failed; 145,940 m3; 356 roads'."""
        s = self.summary()
        n = s["features"]
        head = f"{n} feature{'' if n == 1 else 's'}"
        parts = [f"{s[k]} {k}" for k in STATUSES if s[k]]
        text = head + (": " + ", ".join(parts) if parts else "")
        text += f"; {s['volume_m3']:,.0f} m³"
        if s["roads"] or s["roads_failed"]:
            text += f"; {s['roads']} road{'' if s['roads'] == 1 else 's'}"
            more = [f"{s[k]} {k[6:]}" for k in ("roads_failed", "roads_skipped") if s[k]]
            if more:
                text += f" ({', '.join(more)})"
        return text

    def _tree_summary(self):
        """In CAD-tree mode: buildings (and parts) in a tree, and those kept as solids."""
        marked = [e for e in self.entries if e.cad_tree]
        if not marked:
            return {}
        trees = sum(1 for e in marked if e.cad_tree == "tree")
        return {"cad_tree": trees, "cad_tree_kept_solid": len(marked) - trees}

    def to_dict(self):
        return {
            "source": self.source,
            "format": self.format,
            "summary": self.summary(),
            "georeference": self.georeference,
            "notes": self.notes,
            "ignored": self.ignored,
            "timings_s": self.timings_s,
            "outputs": self.outputs,
            "buildings": [asdict(e) for e in self.entries],
            "roads": self.roads,
        }

    def write(self, path):
        """The report as JSON, through a temporary name (a reader never sees half of it)."""
        tmp = f"{path}.part"
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(self.to_dict(), f, indent=1, ensure_ascii=False)
        os.replace(tmp, path)
