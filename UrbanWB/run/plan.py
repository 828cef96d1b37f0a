"""Reading and planning a file (pure core): whole-file problems become UrbanError."""

from ..core.gis.classify import GisOptions, parse_gis_options
from ..core.mapping import MappingError, load_mapping
from ..core.params import ParameterError, load_table
from ..core.plan import FeatureFilter, PlanError, plan_city
from ..errors import UrbanError
from ..readers import read_features
from ..readers.errors import InputError


def plan_file(
    path,
    crs=None,
    target_crs=None,
    mapping=None,
    layer=None,
    storey_height=None,
    gis_options=None,
    analyse=True,
    params=None,
    ids=None,
    bbox=None,
    dem=None,
    vertical_crs=None,
):
    """Read and plan a file (pure core). Raises UrbanError for whole-file problems.
    `gis_options`: a GisOptions, or 'name=value' strings. analyse=False leaves the GIS
    module to the builders (the workers, for a big city). `params`: the parameter-set
    table (a name in templates/params or a file). `ids`, `bbox`: keep only those features
    (see core.plan.FeatureFilter); the rest are reported skipped. `dem`: a raster of ground
    heights for the buildings the file gives none; `vertical_crs`: the heights' datum."""
    try:
        gis_options = gis_options_of(gis_options)
        read = read_features(path, crs=crs, layer=layer)
        mp = load_mapping(mapping) if mapping else None
        select = FeatureFilter(tuple(ids or ()), tuple(bbox or ())) if ids or bbox else None
        return plan_city(
            read,
            source_name=path,
            target_crs=target_crs,
            mapping=mp,
            storey_height=storey_height,
            gis_options=gis_options,
            analyse=analyse,
            params=params,
            select=select,
            dem=dem,
            vertical_crs=_vertical(vertical_crs),
        )
    except (InputError, PlanError, MappingError, ValueError) as e:
        raise UrbanError(str(e)) from None


def _vertical(text):
    """'EPSG:N' of a vertical CRS the user names, or UrbanError."""
    if not text:
        return None
    from ..core.crs import vertical_of

    v = vertical_of(text)
    if v is None:
        raise UrbanError(f"--vertical-crs {text}: not a vertical CRS (try EPSG:5773, EGM96 height)")
    return v


def check_overrides(overrides):
    """UrbanError for a parameter override the table does not know or cannot take."""
    try:
        load_table("default").values("generic", overrides)
    except ParameterError as e:
        raise UrbanError(str(e)) from None


def apply_overrides(plan, overrides):
    """Put parameter-set values (checked by check_overrides) over every building's and
    part's own set."""
    for spec in plan.buildings if overrides else ():
        for s in [spec] + spec.parts:
            s.overrides = dict(overrides)


def gis_options_of(gis_options):
    """GisOptions from 'name=value' strings (or as given); UrbanError for a bad one."""
    if gis_options is not None and not isinstance(gis_options, GisOptions):
        try:
            return parse_gis_options(gis_options)
        except ValueError as e:
            raise UrbanError(str(e)) from None
    return gis_options
