"""Property tests: the steady state is finite and physical for any valid input."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from powerstroke import THESIS, steady_state

V_M = THESIS.V_m


@settings(max_examples=300, deadline=None, derandomize=True)
@given(
    u=st.floats(-1.05, 2.0),
    pca=st.floats(4.0, 9.0),
    atp=st.floats(0.0, 20.0),
    sl=st.floats(1.2, 3.7),
)
def test_steady_state_is_finite_and_bounded(u, pca, atp, sl):
    s = steady_state([u * V_M], pca=pca, atp_mM=atp, sarcomere_length_um=sl)
    for name in ("x_bar", "N_s", "tension", "tension_external", "F", "G", "energy_rate", "T_am", "N_am"):
        assert np.all(np.isfinite(getattr(s, name))), name
    assert 0 <= s.N_s[0] <= s.Z + 1e-9
    assert s.x_bar[0] >= 0 and s.tension[0] >= 0 and s.F[0] >= 0 and s.G[0] >= 0
    assert s.energy_rate[0] > 0  # activation heat c1 alone is positive
