"""A second IFC reader: web-ifc (npm), the engine of most web IFC viewers, meshes a file in
Node (webifc_volumes.js) and each product's volume is compared with what ifcopenshell and
OCC make of it. `make webifc` installs it into .tools/node_modules."""

import json
import os
import shutil
import subprocess
import tempfile

from conftest import REPO

MODULES = os.path.join(REPO, ".tools", "node_modules")
SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "webifc_volumes.js")


def webifc_missing():
    """Why web-ifc cannot run here, or None."""
    if shutil.which("node") is None:
        return "node is missing: run `make webifc`"
    if not os.path.exists(os.path.join(MODULES, "web-ifc", "package.json")):
        return "web-ifc is missing: run `make webifc`"
    return None


def webifc_volumes(path):
    """({GlobalId: m3} as web-ifc meshes the file, web-ifc's log lines)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "volumes.json")
        r = subprocess.run(
            ["node", SCRIPT, str(path), out],
            capture_output=True,
            text=True,
            timeout=900,
            env=dict(os.environ, NODE_PATH=MODULES),
        )
        if r.returncode != 0:
            raise RuntimeError(f"web-ifc failed on {path}: {r.stderr[-2000:]}")
        with open(out) as f:
            return json.load(f), [ln for ln in r.stdout.splitlines() if "WEB-IFC" in ln]


def disagreements(path, rel=0.005, floor_m3=1e-6):
    """[(class, name, ifcopenshell m3, web-ifc m3)] of the products whose volumes differ by
    more than `rel` (or which one reader does not make), and the number compared."""
    import ifcopenshell

    from checks.ifc_check import product_volumes

    f = ifcopenshell.open(str(path))
    ours, failed = product_volumes(f)
    web, _ = webifc_volumes(path)
    bad = [(p.is_a(), p.Name, None, web.get(p.GlobalId)) for p, _ in failed]
    for gid, v in ours.items():
        w = web.get(gid)
        if w is None or abs(w - v) > rel * abs(v) + floor_m3:
            p = f.by_guid(gid)
            bad.append((p.is_a(), p.Name, v, w))
    return bad, len(ours)
