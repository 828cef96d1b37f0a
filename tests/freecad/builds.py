"""Helpers of the builder tests: a parameter set's values, and a build as a tuple."""

from UrbanWB.cad.build import build_shape
from UrbanWB.core.build_params import parameter_values as _values


def parameter_values(*args):
    """The set's values; the set must exist."""
    values, error = _values(*args)
    assert error is None, error
    return values


def built(p):
    """(shape, problems, note) of BuildParams `p`."""
    r = build_shape(p)
    return r.shape, list(r.problems), r.note
