"""Positive controls of the comparison every agreement test uses."""

import numpy as np
import pytest


def test_the_comparison_fails_on_nan_and_on_differences(compared):
    """Positive controls of Compared.close: it must fail where it should."""
    with pytest.raises(AssertionError):
        compared.close([np.nan], [np.nan], "nan")
    with pytest.raises(AssertionError):
        compared.close([1.0], [1.0 + 1e-6], "different")
    with pytest.raises(AssertionError):
        compared.close([], [], "empty")
    compared.close([1.0], [1.0 + 1e-12], "same")
    assert compared.entries == 1
