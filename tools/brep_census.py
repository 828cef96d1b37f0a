"""How many distinct B-reps a document's buildings hold, part by part (a script, not a
test): the figure the level-3 sharing is measured by (docs/step-size.md, session 24).
Run inside FreeCAD from the repository's root:

    FCSTD=city.FCStd freecadcmd -c "exec(open('tools/brep_census.py').read())"

Prints, per level-3 part: solids, distinct B-reps (placed copies of one B-rep, isPartner,
count once: what the exporters work out), and the kinds by congruence within a building
(export/step.congruent_copies: what sharing could at most reach)."""

import collections
import os
import sys

sys.path.insert(0, os.getcwd())  # exec'd by freecadcmd: no __file__

import FreeCAD  # noqa: E402
import Part  # noqa: E402, F401  (after FreeCAD)

from UrbanWB.cad.solids import SharedMemo  # noqa: E402
from UrbanWB.export.step import congruent_copies  # noqa: E402
from UrbanWB.objects.colours import part_colours  # noqa: E402
from UrbanWB.objects.queries import city_buildings  # noqa: E402


def census(path):
    doc = FreeCAD.openDocument(path)
    city = next(o for o in doc.Objects if o.Name.startswith("City"))
    counts = collections.defaultdict(collections.Counter)
    for b in city_buildings(city):
        for name, _, sub in part_colours(b):
            solids = sub.Solids
            seen = SharedMemo(len(solids) + 1)
            for s in solids:
                if seen.find(s) is None:
                    seen.add(s, True)
            counts[name]["solids"] += len(solids)
            counts[name]["B-reps"] += len(seen)
            counts[name]["kinds"] += len({id(p) for _, p in congruent_copies(solids)})
    return counts


print("| part | solids | distinct B-reps | kinds (congruent) |\n|---|---:|---:|---:|")
for name, c in census(os.environ["FCSTD"]).items():
    print(f"| {name} | {c['solids']:,} | {c['B-reps']:,} | {c['kinds']:,} |")
