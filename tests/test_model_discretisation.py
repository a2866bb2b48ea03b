"""The MPC model's closed-form ZOH discretisation (thesis eq. 4.14) against scipy's matrix
exponential of the augmented system [[A, B], [0, 0]]·T."""

import numpy as np
import pytest
from heavecomp import _core
from scipy.linalg import expm


@pytest.mark.parametrize("corner", [23.78 * k for k in (0.1, 0.6, 1.0, 1.4, 10.0)])
@pytest.mark.parametrize("ts", [0.001, 0.05, 0.2])
def test_zoh_matches_expm(corner, ts):
    gain = 26.6167 / 23.78
    phi, gamma = _core.discretize_model(ts, {"gain_rps_per_v": gain, "corner_rad_s": corner})
    a = np.array([[0.0, 1.0], [0.0, -corner]])
    b = np.array([[0.0], [gain * corner]])
    m = np.zeros((3, 3))
    m[:2, :2], m[:2, 2:] = a, b
    e = expm(m * ts)
    np.testing.assert_allclose(phi, e[:2, :2], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(gamma, e[:2, 2], rtol=1e-11, atol=1e-14)


def test_bad_model_is_a_config_error():
    with pytest.raises(_core.ConfigError, match="model.corner_rad_s"):
        _core.discretize_model(0.05, {"corner_rad_s": -1.0})
    with pytest.raises(_core.ConfigError, match="unknown field"):
        _core.discretize_model(0.05, {"corner": 1.0})
