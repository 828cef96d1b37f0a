import math

import pytest

from UrbanWB.core import values


@pytest.mark.parametrize(
    "raw, expected",
    [
        ("12", 12.0),
        ("12.5 m", 12.5),
        ("3,5", 3.5),
        (7, 7.0),
        ("40 ft", 40 * 0.3048),
        ("12'6\"", (12 * 12 + 6) * 0.0254),
        (" 9 ", 9.0),
    ],
)
def test_lengths(raw, expected):
    value, warning = values.parse_length(raw)
    assert warning is None
    assert math.isclose(value, expected)


@pytest.mark.parametrize("raw", ["abc", "-3", "1e6", "nan", "12 parsecs", True])
def test_bad_lengths_warn_and_give_none(raw):
    value, warning = values.parse_length(raw, name="height")
    assert value is None
    assert warning and "height" in warning


def test_levels_accept_fractions_and_reject_junk():
    assert values.parse_levels("4.5") == (4.5, None)
    for raw in ("abc", "-1", "900", "inf"):
        value, warning = values.parse_levels(raw)
        assert value is None and warning


def test_blank_is_no_value_without_warning():
    for raw in (None, "", "  ", float("nan")):
        assert values.parse_length(raw) == (None, None)


def test_colours_and_directions():
    assert values.parse_colour("Red")[0] == "#c0392b"
    assert values.parse_colour("#ABC")[0] == "#aabbcc"
    assert values.parse_colour("chartreuse-ish")[0] is None
    assert values.parse_direction("SE")[0] == 135.0
    assert values.parse_direction("-90")[0] == 270.0
    assert values.colour_to_rgb("#ff0000") == (1.0, 0.0, 0.0)


def test_values_are_never_evaluated():
    value, warning = values.parse_length("__import__('os').system('false')")
    assert value is None and warning


def test_every_css_colour_name_is_a_colour():
    """OSM's colour tags take any CSS name (issue 19: khaki was refused); the table is CSS's
    own, as matplotlib has it too."""
    import matplotlib.colors

    css = matplotlib.colors.CSS4_COLORS
    assert len(css) == 148
    for name, hex_ in css.items():
        if name not in ("red", "green", "blue", "yellow", "orange", "brown", "gold", "pink"):
            got = values.parse_colour(name)[0]
            assert got in (hex_.lower(), values._COLOUR_NAMES.get(name)), name
    assert values.parse_colour("khaki")[0] == "#f0e68c"
    assert values.parse_colour("Light Goldenrod Yellow")[0] == "#fafad2"
    assert values.parse_colour("dark-slate-grey")[0] == "#2f4f4f"
    assert values.parse_colour("rebeccapurple")[0] == "#663399"
