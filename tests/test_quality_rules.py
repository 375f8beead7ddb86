"""What hypervolume() tells a user who passes values it cannot use (fourbar.experiments.quality)."""

import numpy as np
import pytest

from fourbar.experiments.quality import hypervolume


def test_a_negative_objective_is_refused_in_one_line_that_says_why():
    with pytest.raises(ValueError, match=r"^F has a negative value: objectives are norms \(>= 0\)"):
        hypervolume([[1.0, -0.1]])


@pytest.mark.parametrize("original", [[4.0, -2.0], [4.0, 0.0], [4.0, np.inf]])
def test_a_bad_original_is_refused_with_the_values_given(original):
    with pytest.raises(
        ValueError, match=r"original must be 2 finite positive values .*, got \[4\.0, (-2\.0|0\.0|inf)\]$"
    ):
        hypervolume([[1.0, 1.0]], original=original)
