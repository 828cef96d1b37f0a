"""The FreeCAD way to install, with no .venv: the workbench copied into a fresh user's Mod/
and its packages in FreeCAD's AdditionalPythonPackages, where the Addon Manager's dependency
installer puts them (pip's --target). Without them, the Import command says which are
missing and how to add them; with them, it builds the sample in the real window."""

import os
import re
import shutil
import subprocess
import sys

import pytest
from clipped_sample import clip
from conftest import REPO
from freecad_window import run_in_window

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not shutil.which("freecad") or not shutil.which("xvfb-run"),
        reason="needs the freecad GUI and xvfb-run",
    ),
]
SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "addon_install_script.py")
# what an OSM import needs; --no-deps: numpy comes with FreeCAD (pyproj's certifi is listed)
PACKAGES = ("shapely", "pyproj", "certifi", "osmium")
TAG = "py{}{}".format(*sys.version_info[:2])


def _pins():
    pins = {}
    with open(os.path.join(REPO, "requirements.txt")) as f:
        for line in f:
            m = re.match(r"^([A-Za-z0-9_.-]+)==(\S+)", line.strip())
            if m:
                pins[m.group(1).lower()] = m.group(2)
    return [f"{p}=={pins[p]}" if p in pins else p for p in PACKAGES]


@pytest.fixture(scope="module")
def fresh_user(tmp_path_factory):
    """A home whose FreeCAD has only the copied workbench in Mod/ (no link, no .venv)."""
    home = tmp_path_factory.mktemp("home")
    data = home / ".local" / "share" / "FreeCAD"
    top = {".git", ".venv", ".tools", ".pytest_cache", "tests", "bench"}

    def ignore(folder, names):  # the checkout's own set-up and outputs, not the workbench
        here = os.path.abspath(folder) == os.path.abspath(REPO)
        return [
            n for n in names if n == "__pycache__" or (here and (n in top or n.startswith("out")))
        ]

    shutil.copytree(REPO, data / "Mod" / "UrbanWB", ignore=ignore)
    sample = home / "lavra-centre.osm"  # the monastery: the import's packages, not its scale
    clip(os.path.join(REPO, "samples", "lavra-sp.osm"), sample)
    return home, data


def _run(home, phase, tmp_path):
    result = tmp_path / f"{phase}.json"
    env = {
        "PATH": "/usr/local/bin:/usr/bin:/bin",
        "HOME": str(home),
        "LANG": "C.UTF-8",
        "URBANWB_ADDON_RESULT": str(result),
        "URBANWB_ADDON_PHASE": phase,
        "URBANWB_ADDON_SAMPLE": str(home / "lavra-centre.osm"),
        "URBANWB_ADDON_SHOT": str(tmp_path / "addon.png"),
    }
    out, _ = run_in_window(SCRIPT, env, result)
    return out


def test_without_its_packages_the_import_says_which_and_how(fresh_user, tmp_path):
    import importlib.util

    if importlib.util.find_spec("shapely").origin.startswith("/usr/lib/python3"):
        pytest.skip("shapely is installed system-wide here: nothing would be missing")
    home, data = fresh_user
    out = _run(home, "missing", tmp_path)
    assert out["workbench"] == "Urban" and "UrbanWB_Import" in out["commands"]
    assert out["workbench_file"].startswith(str(data / "Mod" / "UrbanWB"))
    assert out["buildings"] == 0
    [box] = out["message_boxes"]
    for needed in ("shapely", "pyproj", "osmium", "Addon Manager", "--target", TAG):
        assert needed in box["text"], (needed, box["text"])


def test_with_its_packages_where_the_addon_manager_puts_them_the_import_builds(
    fresh_user, tmp_path
):
    home, data = fresh_user
    target = data / "AdditionalPythonPackages" / TAG
    r = subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target)]
        + _pins(),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    out = _run(home, "installed", tmp_path)
    assert out["message_boxes"] == [], out["message_boxes"]
    assert out["shapely_file"].startswith(str(target))
    assert out["buildings"] >= 150 and out["built"] >= 150 and out["coloured"] >= 150
    bad = [ln for ln in out["report_view"] if "Traceback" in ln or "Error" in ln]
    assert not bad, bad
    import matplotlib.image as mpimg

    img = mpimg.imread(str(tmp_path / "addon.png"))[..., :3]
    r_, g, b = img[..., 0], img[..., 1], img[..., 2]
    assert ((r_ > g + 0.12) & (r_ > b + 0.12)).mean() > 0.01  # roofs in their colour
