import numpy as np
import pytest
from pyproj import Transformer

from UrbanWB.core.crs import CRSError, Frame, crs_label, parse_crs


def test_parses_the_names_files_use():
    assert crs_label(parse_crs("http://www.opengis.net/def/crs/EPSG/0/6697")) == "EPSG:6668"
    assert crs_label(parse_crs("urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016")) == "EPSG:25832"
    assert crs_label(parse_crs("fguuid:jgd2011.bl")) == "EPSG:6668"
    assert crs_label(parse_crs("urn:ogc:def:crs:EPSG::2056")) == "EPSG:2056"
    with pytest.raises(CRSError):
        parse_crs("EPSG:999999")


@pytest.mark.parametrize(
    "src, lonlat, expected",
    [
        ("EPSG:4326", (38.13, 56.31), "EPSG:32637"),
        ("EPSG:6668", (139.7, 35.68), "EPSG:6691"),
        ("EPSG:4258", (6.5, 51.5), "EPSG:25832"),
        ("EPSG:4326", (-70.6, -33.4), "EPSG:32719"),
    ],
)
def test_default_target_is_the_utm_zone_of_the_data(src, lonlat, expected):
    assert crs_label(Frame(src, sample_xy=[lonlat]).target) == expected


def test_projected_source_is_kept_and_user_target_wins():
    assert crs_label(Frame("EPSG:25832").target) == "EPSG:25832"
    assert crs_label(Frame("EPSG:4326", "EPSG:3857", sample_xy=[(1, 2)]).target) == "EPSG:3857"
    with pytest.raises(CRSError, match="geographic"):
        Frame("EPSG:4326", "EPSG:4258")


def test_local_frame_round_trips_within_a_millimetre():
    rng = np.random.default_rng(1)
    lonlat = np.column_stack([38.13 + rng.random(500) * 0.02, 56.31 + rng.random(500) * 0.02])
    frame = Frame("EPSG:4326", sample_xy=lonlat)
    projected = frame.project(lonlat)
    frame.set_origin_from(projected)
    local = frame.to_local(projected)
    assert np.abs(local).max() < 2000  # near the origin, not 6e6 m away
    direct = np.column_stack(
        Transformer.from_crs(4326, 32637, always_xy=True).transform(lonlat[:, 0], lonlat[:, 1])
    )
    assert np.abs(frame.to_projected(local) - direct).max() < 1e-3
    # The millimetre coordinates FreeCAD holds come back too.
    mm = local * 1000.0
    assert np.abs(frame.to_projected(mm / 1000.0) - direct).max() < 1e-3
