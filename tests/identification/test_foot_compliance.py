"""The foot-compliance fit: a known line is recovered from samples; bad samples are refused."""

import numpy as np
import pytest

from steepwalk.identification.foot_compliance import fit_foot_compliance


def test_fit_recovers_a_known_line_through_noise():
    """10 mm/kN and 0.05 mm offset with 0.02 mm noise: recovered within 1 % and the noise."""
    rng = np.random.default_rng(0)
    f_n = rng.uniform(30, 400, 2000)
    pen = 5e-5 + 1e-5 * f_n + rng.normal(0, 2e-5, f_n.size)
    fit = fit_foot_compliance(pen, f_n)
    assert fit.compliance_mm_per_kn == pytest.approx(10.0, rel=0.01)
    assert fit.offset_mm == pytest.approx(0.05, abs=0.005)
    assert fit.rms_residual_mm == pytest.approx(0.02, rel=0.1)
    assert fit.n_samples == 2000 and fit.force_range_n[0] >= 30


@pytest.mark.parametrize(
    ("pen", "f_n", "match"),
    [
        (np.zeros(20), np.zeros(19), "must pair up"),
        (np.zeros(5), np.arange(5.0), "at least 10"),
        (np.zeros(20), np.full(20, 100.0), "same normal force"),
    ],
)
def test_fit_rejects_what_does_not_determine_a_line(pen, f_n, match):
    """Unpaired samples, too few, or a single load: a clear error instead of a line."""
    with pytest.raises(ValueError, match=match):
        fit_foot_compliance(pen, f_n)
