"""Half-sarcomeres in series (models/thesis_series, docs/models/thesis_series.md, issue 13 item 3): the checks of
powerstroke.validation.series, one test each, and the model's contract."""

import numpy as np
import pytest

from powerstroke.models import get_model
from powerstroke.models.base import ModelCannot
from powerstroke.models.thesis_series.parameters import SERIES
from powerstroke.protocols.schema import Activate, LoadClamp, Protocol, Ramp
from powerstroke.simulation import simulate
from powerstroke.validation import SECTIONS, SERIES_CHECKS

from helpers import assert_check_passes, check_params


@pytest.mark.parametrize("check, params", check_params(SERIES_CHECKS))
def test_series_check(check, params):
    assert_check_passes(check, params)


def test_the_checks_are_a_section_of_their_own():
    assert {c.section for c in SERIES_CHECKS} == {"series"} and "series" in SECTIONS


def test_the_fibre_keeps_its_commanded_length_and_the_spread_it_was_given():
    """Fixed ends: the mean length change is the command's (0), however the half-sarcomeres move; the spread at
    t = 0 is length_spread of the protocol's sarcomere length (2.1 um * 0.05 = 105 nm), by definition."""
    r = simulate(Protocol(steps=(Activate(20.0),)), SERIES.replace(n_half_sarcomeres=4), model="thesis_series")
    assert r.spread[0] == pytest.approx(105.0, rel=1e-12)
    assert np.all(r.length == 0.0)
    assert r.longest[-1] > 0.0 > r.shortest[-1]  # internal motion, shortening and lengthening


def test_a_uniform_series_moves_as_one():
    """No spread: every half-sarcomere is the same, none moves relative to the others (to rounding)."""
    r = simulate(Protocol(steps=(Activate(20.0),), sarcomere_length_um=2.6),
                 SERIES.replace(n_half_sarcomeres=3, length_spread=0.0), model="thesis_series")
    assert np.max(np.abs(r.longest)) < 1e-9 and np.max(np.abs(r.shortest)) < 1e-9


def test_refusals_are_one_line():
    m = get_model("thesis_series")
    clamp = Protocol(steps=(Activate(10.0), LoadClamp(load=0.5, ramp=0.0, duration=10.0, mass=0.0, viscosity=0.0,
                                                      half_sarcomeres=1e4)))
    with pytest.raises(ModelCannot, match="load"):
        simulate(clamp, model=m)
    fast = Protocol(steps=(Activate(50.0), Ramp(-2.0, 20.0)))  # x_bar would go below 0: not pinned here
    with pytest.raises(ModelCannot, match="below"):
        simulate(fast, SERIES.replace(n_half_sarcomeres=2), model=m)


def test_a_protocol_sets_its_fibre_with_a_series_table(tmp_path):
    """[series] half_sarcomeres and length_spread reach the model's constants and override its parameters; a
    model of one uniform half-sarcomere refuses the protocol in one line, as do a fraction of a half-sarcomere
    and more than the series model holds."""
    from powerstroke.errors import InputError
    from powerstroke.models import get_model
    from powerstroke.protocols import load_protocol

    def write(series):
        path = tmp_path / "p.toml"
        path.write_text(f'[protocol]\nsarcomere_length = "2.6 um"\n[series]\n{series}\n'
                        '[[step]]\nkind = "hold"\nduration = "1 ms"\n')
        return path

    protocol = load_protocol(write("half_sarcomeres = 7\nlength_spread = 0.02"))
    c = get_model("thesis_series").constants(get_model("thesis_series").parameters, protocol)
    assert (c.n, c.spread) == (7.0, 0.02)
    with pytest.raises(InputError, match="one uniform half-sarcomere and cannot follow the protocol's \\[series\\]"):
        simulate(protocol)
    for text, fragment in (("half_sarcomeres = 2.5", "must be a whole number"),
                           ("half_sarcomeres = 101", "the series model holds up to 100"),
                           ("half_sarcomeres = 5\nspread = 0.1", "unknown key")):
        with pytest.raises(InputError) as err:
            load_protocol(write(text))
        assert fragment in str(err.value) and "series" in str(err.value) and "\n" not in str(err.value)
