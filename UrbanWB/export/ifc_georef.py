"""The IFC's georeference: IfcMapConversion to the projected CRS with the heights' datum,
and the site's latitude and longitude (docs/heights.md)."""

import re

from pyproj import CRS, Transformer

from ..core.crs import compound_label


def map_conversion(f, context, metre, geo):
    """IfcMapConversion of `context` to the projected CRS, named by its compound with the
    vertical CRS (EPSG:10170, or EPSG:25832+7837 where EPSG has no code for the pair);
    OrthogonalHeight is the height of local z = 0."""
    crs = CRS.from_user_input(geo.crs)
    auth = crs.to_authority()
    name = f"{auth[0]}:{auth[1]}" if auth else crs.name
    description = crs.name
    vertical = None
    if geo.vertical_crs and auth:
        name = compound_label(name, geo.vertical_crs)
        v = CRS.from_user_input(geo.vertical_crs)
        vertical = v.datum.name if v.datum else v.name
        description = f"{crs.name} + {v.name}"
    datum = crs.datum.name if crs.datum else None
    op = crs.coordinate_operation
    projection = op.method_name if op else None
    target = f.createIfcProjectedCRS(
        name, description, datum, vertical, projection, map_zone(crs), metre
    )
    return f.createIfcMapConversion(
        context,
        target,
        float(geo.origin_e),
        float(geo.origin_n),
        float(geo.origin_h),
        1.0,
        0.0,
        1.0,
    )


def map_zone(crs):
    """The zone of a zoned projection ('32N' of UTM, 'IX' of a Japan plane CS), or None."""
    if crs.utm_zone:
        return crs.utm_zone
    op = crs.coordinate_operation
    m = re.search(r"\bzone ([0-9A-Z]+)$", op.name if op else "")
    return m.group(1) if m else None


def site_position(geo):
    """(RefLatitude, RefLongitude) of IfcSite: the local origin on the CRS's own datum."""
    crs = CRS.from_user_input(geo.crs)
    to_geo = Transformer.from_crs(crs, crs.geodetic_crs, always_xy=True)
    lon, lat = to_geo.transform(float(geo.origin_e), float(geo.origin_n))
    return compound_angle(lat), compound_angle(lon)


def compound_angle(deg):
    """IfcCompoundPlaneAngleMeasure: degrees, minutes, seconds, millionths of a second, each
    with the angle's sign."""
    sign = -1 if deg < 0 else 1
    micro = round(abs(deg) * 3600e6)
    d, rest = divmod(micro, 3600 * 10**6)
    m, rest = divmod(rest, 60 * 10**6)
    s, u = divmod(rest, 10**6)
    return [sign * int(d), sign * int(m), sign * int(s), sign * int(u)]
