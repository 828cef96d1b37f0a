"""`python -m UrbanWB generate INPUT -o OUTDIR`: the batch entry (the same API as the GUI)."""

import argparse
import json
import math
import os
import sys

from .formats import DEFAULT_FORMATS, names_help
from .interpreter import CHILD_ENV, supervise, trail


def _positive(name):
    """An argparse type: a finite number above 0 (float('nan') and 'inf' parse, and slip
    through every comparison)."""

    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, not {text!r}") from None
        if not math.isfinite(v) or v <= 0:
            raise argparse.ArgumentTypeError(f"{name} must be a positive number, not {text}")
        return v

    return parse


class _Parser(argparse.ArgumentParser):
    """argparse, but a bad command line ends in one `error:` line and status 1 (not 2)."""

    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"error: {message}", file=sys.stderr)
        sys.exit(1)


def _parser():
    p = _Parser(
        prog="python -m UrbanWB", description="3-D city models of CAD solids from GIS footprints."
    )
    sub = p.add_subparsers(dest="command", required=True)
    g = sub.add_parser("generate", help="build a city from a GIS file and write its files")
    _reading_arguments(g)
    _building_arguments(g)
    _running_arguments(g)
    _planning_arguments(g)
    pl = sub.add_parser("plan", help="draw one footprint's GIS analysis as a picture")
    pl.add_argument("input")
    pl.add_argument("--id", required=True, help="source id of the footprint (e.g. way/123)")
    pl.add_argument("--png", required=True, help="picture to write")
    pl.add_argument("--crs", help="CRS of the input, overriding the file's")
    pl.add_argument("--target-crs", help="metric CRS to work in")
    pl.add_argument("--wall", type=float, default=0.3, help="wall thickness for the contours, m")
    pl.add_argument("--gis", action="append", metavar="NAME=VALUE", help="a GIS module tolerance")
    ck = sub.add_parser(
        "check",
        help="check every building of a city: a valid closed solid, on its footprint, at the "
        "heights its parameters say",
    )
    ck.add_argument("fcstd", help="a FreeCAD document made by UrbanWB")
    ck.add_argument("--json", metavar="FILE", help="also write every building's result here")
    va = sub.add_parser("variants", help="build several variants of one footprint side by side")
    va.add_argument("input")
    va.add_argument("--id", required=True, help="source id of the footprint (e.g. way/123)")
    va.add_argument("-n", type=int, default=6, help="number of variants")
    va.add_argument("-o", "--output", required=True, help="output folder")
    va.add_argument("--lod", type=int, default=3, choices=(2, 3), help="level of detail")
    va.add_argument("--crs", help="CRS of the input, overriding the file's")
    va.add_argument("--target-crs", help="metric CRS to work in")
    va.add_argument("--mapping", help="attribute mapping: a name in templates/mapping or a file")
    return p


def _reading_arguments(g):
    """`generate`'s input, output folder and CRSs."""
    g.add_argument(
        "input",
        help="GeoJSON, GeoPackage, Shapefile, OSM XML/PBF, CityGML, FG-GML or CityJSON file",
    )
    g.add_argument("-o", "--output", required=True, help="output folder")
    g.add_argument("--crs", help="CRS of the input, overriding the file's (EPSG:N)")
    g.add_argument(
        "--target-crs",
        help="metric CRS to build in (default: the file's own if "
        "projected, else the UTM zone of the data)",
    )
    g.add_argument(
        "--dem",
        metavar="FILE",
        help="GeoTIFF (any GDAL raster) of ground heights: buildings the input gives no "
        "ground height stand at their footprint's lowest ground point",
    )
    g.add_argument(
        "--vertical-crs",
        metavar="EPSG:N",
        help="vertical datum of the ground heights, where neither the input nor the DEM say "
        "(e.g. EPSG:7837 DHHN2016, EPSG:5773 EGM96)",
    )


def _building_arguments(g):
    """`generate`'s level of detail and formats."""
    g.add_argument(
        "--lod",
        type=int,
        default=1,
        choices=(1, 2, 3),
        help="level of detail: 1 extruded blocks, 2 bodies with roofs, 3 walls, "
        "glass, windows, slabs and roof as named parts",
    )
    g.add_argument(
        "--format", default=",".join(DEFAULT_FORMATS), help=f"comma list of outputs: {names_help()}"
    )
    g.add_argument(
        "--nurbs",
        action="store_true",
        help="convert the shapes to B-spline surfaces (toNurbs) for STEP, IGES, BREP",
    )


def _running_arguments(g):
    """`generate`'s workers, clocks and tiles."""
    g.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="worker processes (default: every CPU; 1 builds in this process)",
    )
    g.add_argument(
        "--timeout",
        type=_positive("--timeout"),
        default=120.0,
        help="seconds one building (or one part of a building with parts) may take in a "
        "worker before it is reported failed and its worker restarted (default 120)",
    )
    g.add_argument(
        "--tile-size",
        type=_positive("--tile-size"),
        metavar="METRES",
        help="build and write the city in square tiles of this size: "
        "OUTDIR/tiles/COL_ROW/ and OUTDIR/index.json, in bounded memory",
    )
    g.add_argument(
        "--resume",
        action="store_true",
        help="with --tile-size: keep the tiles an earlier (killed) run finished",
    )
    g.add_argument(
        "--dask",
        metavar="ADDRESS",
        help="with --tile-size: run the tiles on a Dask scheduler (tcp://host:8786), "
        "or 'local:N' for a local cluster of N workers",
    )


def _planning_arguments(g):
    """`generate`'s mapping, parameter sets, GIS options and modes."""
    g.add_argument(
        "--mapping", help="attribute mapping: a name in templates/mapping or a JSON file"
    )
    g.add_argument("--layer", help="layer of a multi-layer file (GeoPackage)")
    g.add_argument(
        "--storey-height", type=_positive("--storey-height"), help="default storey height in metres"
    )
    g.add_argument(
        "--gis",
        action="append",
        metavar="NAME=VALUE",
        help="a GIS module option, e.g. flat_tol_deg=8 or division=second (the method's "
        "second candidate set; fewest: the fewest boxes); repeatable, see GisOptions",
    )
    g.add_argument(
        "--params",
        metavar="TABLE",
        help="parameter-set table: a name in templates/params or a JSON file (see docs/level3.md)",
    )
    g.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        dest="overrides",
        help="a parameter-set value over every building's set, e.g. wall_thickness_m=0.4 "
        "or contour_method=method (repeatable)",
    )
    g.add_argument(
        "--pieces",
        action="store_true",
        help="add a Pieces group showing how each footprint divides (debug)",
    )
    g.add_argument(
        "--tree",
        action="store_true",
        help="CAD-tree mode: each building as Part::Box, Part::Wedge and Part::Extrusion "
        "features joined by Part::MultiFuse, editable in FreeCAD (see docs/cad-tree.md)",
    )
    g.add_argument("--quiet", action="store_true", help="no progress bar")


def plan_command(args):
    """The `plan` subcommand: pure core, no FreeCAD needed."""
    import shapely

    from .core.gis.classify import analyse, parse_gis_options
    from .core.gis.plot import plot_analysis
    from .core.plan import PlanError, plan_city
    from .readers import InputError, read_features

    try:
        opts = parse_gis_options(args.gis)
        plan = plan_city(
            read_features(args.input, crs=args.crs),
            args.input,
            target_crs=args.target_crs,
            gis_options=opts,
        )
    except (InputError, PlanError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    spec = plan.specs_by_id.get(args.id)
    if spec is None or not spec.footprint_wkt:
        entry = plan.report.entry(args.id)
        why = f"{entry.status}: {entry.reason}" if entry else "no such id in the file"
        print(f"error: {args.id}: no footprint to draw ({why})", file=sys.stderr)
        return 1
    source = shapely.from_wkt(spec.footprint_wkt)
    analysis = analyse(source, opts)
    plot_analysis(source, analysis, args.png, title=f"{args.id} ({args.input})", wall=args.wall)
    print(
        json.dumps(
            {
                "id": args.id,
                "png": args.png,
                **{k: v for k, v in spec.gis.items() if k not in ("pieces",)},
                "pieces": [p["name"] for p in spec.gis["pieces"]],
            },
            indent=1,
        )
    )
    return 0


def check_command(args):
    """`check`: every building's problems, one line each, then the counts; status 1 where
    any building has a problem (as a linter's)."""
    import FreeCAD

    from .check import check_document, summary

    if not os.path.isfile(args.fcstd):
        print(f"error: {args.fcstd}: no such file", file=sys.stderr)
        return 1
    doc = FreeCAD.openDocument(os.path.abspath(args.fcstd))
    try:
        rows = check_document(doc)
    finally:
        FreeCAD.closeDocument(doc.Name)
    for r in rows:
        for p in r.problems:
            print(f"{r.id}: {p}")
    counts = summary(rows)
    print(json.dumps(counts))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"summary": counts, "buildings": [vars(r) for r in rows]}, f, indent=1)
    return 1 if counts["with_problems"] else 0


def _progress_bar(quiet):
    if quiet:
        return None, None
    from tqdm import tqdm

    # steps: each solid (a building, or each of its parts), then each CAD-tree part, roads
    bar = tqdm(total=0, unit="step", desc="building", file=sys.stderr, dynamic_ncols=True)

    def progress(done, total):
        if bar.total != total:
            bar.total = total
        bar.update(done - bar.n)
        return True

    return bar, progress


def _key_values(items, flag):
    """{key: value} of repeated KEY=VALUE arguments (None for none); UrbanError if one lacks '='."""
    out = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            from .errors import UrbanError

            raise UrbanError(f"{flag} {item!r}: give KEY=VALUE")
        out[key.strip()] = value.strip()
    return out or None


def run_options(args):
    """The RunOptions of a `generate` command line (UrbanError for a bad value)."""
    from .core.options import RunOptions

    return RunOptions(
        crs=args.crs,
        target_crs=args.target_crs,
        lod=args.lod,
        formats=tuple(args.format.split(",")),
        jobs=args.jobs,
        mapping=args.mapping,
        layer=args.layer,
        storey_height=args.storey_height,
        pieces=args.pieces,
        tree=args.tree,
        gis_options=args.gis,
        nurbs=args.nurbs,
        timeout=args.timeout,
        tile_size=args.tile_size,
        resume=args.resume,
        dem=args.dem,
        vertical_crs=args.vertical_crs,
        params=args.params,
        overrides=_key_values(args.overrides, "--set"),
    )


def _dask_client(address):
    if not address:
        return None
    import dask
    from dask.distributed import Client, LocalCluster

    dask.config.set({"distributed.worker.daemon": False})  # our tile task spawns its worker
    if address.startswith("local:"):
        return Client(LocalCluster(n_workers=int(address[6:]), threads_per_worker=1))
    return Client(address)


def main(argv=None):
    """The command line; every way it can end other than success is one `error:` line and
    status 1 (URBANWB_DEBUG=1 shows the traceback of an unexpected one)."""
    try:
        rc = _guarded(argv)
    except SystemExit as e:  # argparse's own exits: --help (0) and usage errors
        rc = e.code
    if rc:
        trail("error printed")  # for the supervisor (interpreter.py): no second line
    return rc


def supervised_main(argv=None):
    """`python -m UrbanWB`: `generate` and `variants` run in a child process (plain Python
    or freecadcmd, whichever runs FreeCAD safely here) watched by this one, so that even a
    crash of FreeCAD itself ends in an `error:` line naming the building."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if os.environ.get(CHILD_ENV) or not argv or argv[0] not in ("generate", "variants", "check"):
        return main(argv)
    if "-h" in argv or "--help" in argv:
        return main(argv)
    return supervise(argv)


def _guarded(argv):
    try:
        return _main(argv)
    except KeyboardInterrupt:
        print("\nerror: interrupted", file=sys.stderr)
        return 1
    except OSError as e:  # a file or folder that cannot be read or written, a full disk
        where = f" ({e.filename})" if getattr(e, "filename", None) else ""
        print(f"\nerror: {e.strerror or e}{where}", file=sys.stderr)
        return 1
    except Exception as e:
        if os.environ.get("URBANWB_DEBUG") == "1":
            raise
        print(
            f"\nerror: internal error, {type(e).__name__}: {e} (URBANWB_DEBUG=1 shows where; "
            "please report it)",
            file=sys.stderr,
        )
        return 1


def _main(argv=None):
    args = _parser().parse_args(argv)
    if args.command == "plan":
        return plan_command(args)
    from . import deps

    deps.add_dependency_paths()
    try:
        import FreeCAD  # noqa: F401
    except ImportError:
        print(
            "error: FreeCAD's Python module is not importable; run `make demo` or add "
            "/usr/lib/freecad-python3/lib to PYTHONPATH",
            file=sys.stderr,
        )
        return 2
    from .api import UrbanError, generate  # with FreeCAD: not needed by `plan`

    if args.command == "check":
        return check_command(args)
    if args.command == "variants":
        from .variants import make_variants

        try:
            rows = make_variants(
                args.input,
                args.id,
                args.n,
                args.output,
                crs=args.crs,
                target_crs=args.target_crs,
                lod=args.lod,
                mapping=args.mapping,
            )
        except UrbanError as e:
            print(f"error: {e}", file=sys.stderr)
            return 1
        print(json.dumps(rows, indent=1))
        return 0

    bar, progress = _progress_bar(args.quiet)
    try:
        report = generate(
            args.input,
            args.output,
            run_options(args),
            progress=progress,
            dask_client=_dask_client(args.dask),
        )
    except UrbanError as e:
        if bar is not None:
            bar.close()
        print(f"error: {e}", file=sys.stderr)
        return 1
    if bar is not None:
        bar.close()
    s = report.summary()
    print(json.dumps({"summary": s, "outputs": report.outputs}, indent=1))
    return 0
