"""The shared colour scale of side-by-side maps."""
import numpy as np
import pytest

from microrheology.plotting import colour_range


def test_the_colour_range_covers_every_finite_value_of_every_field():
    a = np.array([[0.2, np.nan], [1.0, 3.5]])
    b = np.array([-0.4, np.inf, 2.0])
    lo, hi = colour_range(a, b)
    assert (lo, hi) == (-0.4, 3.5)


def test_fields_without_a_finite_value_are_an_error():
    with pytest.raises(ValueError, match="no finite value"):
        colour_range(np.array([np.nan, np.inf]))
