"""The workbench's preferences, in User parameter:BaseApp/Preferences/Mod/UrbanWB.

Headless-safe (FreeCAD.ParamGet works in FreeCADCmd). The GUI's Import panel starts from
these; the batch does not read them, so a script's result does not depend on who runs it."""

import FreeCAD

PARAM_PATH = "User parameter:BaseApp/Preferences/Mod/UrbanWB"
# name: (type, default)
DEFAULTS = {
    "StoreyHeight": ("float", 3.0),  # metres; 0: the parameter set's own
    "Template": ("string", "default"),  # parameter-set table in templates/params
    "Level": ("int", 2),
    "CRS": ("string", ""),  # "": the file's own
    "TargetCRS": ("string", ""),  # "": the file's own if projected, else its UTM zone
    "WallThickness": ("float", 0.0),  # metres; 0: the parameter set's own
    "Contours": ("string", ""),  # level 3's contours, mitre or method; "": the set's own
    "TreeUpTo": ("int", 2000),  # imports of up to this many buildings as CAD trees; 0: never
    "Workers": ("int", 0),  # worker processes of an import; 0: every CPU, 1: in FreeCAD itself
}


def _group():
    return FreeCAD.ParamGet(PARAM_PATH)


def get():
    g = _group()
    out = {}
    for name, (kind, default) in DEFAULTS.items():
        if kind == "float":
            out[name] = g.GetFloat(name, default)
        elif kind == "int":
            out[name] = g.GetInt(name, default)
        else:
            out[name] = g.GetString(name, default)
    return out


def set(**values):  # noqa: A001 (the module's verb)
    g = _group()
    for name, value in values.items():
        kind = DEFAULTS[name][0]
        if kind == "float":
            g.SetFloat(name, float(value))
        elif kind == "int":
            g.SetInt(name, int(value))
        else:
            g.SetString(name, str(value))


def import_options(prefs=None):
    """Keyword arguments for api.import_footprints from the preferences."""
    p = get() if prefs is None else prefs
    return {
        "lod": p["Level"],
        "crs": p["CRS"] or None,
        "target_crs": p["TargetCRS"] or None,
        "storey_height": p["StoreyHeight"] or None,
        "params": p["Template"] or None,
        "overrides": overrides(p),
        "tree": p["TreeUpTo"] or False,
        "jobs": workers(p),
    }


def overrides(prefs=None):
    """Parameter-set values the preferences put over every imported building's set."""
    p = get() if prefs is None else prefs
    out = {}
    if p["WallThickness"]:
        out["wall_thickness_m"] = p["WallThickness"]
    if p.get("Contours"):
        out["contour_method"] = p["Contours"]
    return out or None


def workers(prefs=None):
    """Worker processes an import from the GUI builds in: in them, not in FreeCAD's own
    process, the window stays live and Esc is answered while the geometry kernel works."""
    from .run.chunks import can_spawn, default_jobs

    n = (get() if prefs is None else prefs)["Workers"] or default_jobs()
    return max(1, n) if can_spawn() else 1


LEVEL3_TREE_SHARE = 100  # a level-3 tree costs 10-15x its solid: trees of a 100th as many


def tree_up_to(up_to, level):
    """How many buildings an import makes CAD trees of by default, at this level."""
    return up_to // LEVEL3_TREE_SHARE if level >= 3 else up_to
