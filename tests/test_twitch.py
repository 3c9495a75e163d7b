"""Time-varying activation (issue 13 item 2): the thesis_twitch model, the protocol's [activation] table, the
examples, the refusals, and the report section's checks (validation/twitch.py), one test each."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from powerstroke.models import get_model
from powerstroke.protocols import Activation, Hold, Protocol, json_schema, load_protocol, protocol_from_dict
from powerstroke.simulation import simulate
from powerstroke.validation import SECTIONS, TWITCH_CHECKS

from helpers import check_params, one_line_input_error

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "protocols"
TWITCH = "thesis_twitch"


@pytest.mark.parametrize("check, params", check_params(TWITCH_CHECKS))
def test_twitch_check(check, params):
    from helpers import assert_check_passes

    assert_check_passes(check, params)


def test_the_checks_are_a_section_of_their_own():
    assert {c.section for c in TWITCH_CHECKS} == {"activation"} and "activation" in SECTIONS
    assert all(c.figure == "" and c.source and c.reason for c in TWITCH_CHECKS)


def test_the_twitch_example_runs_through_run_and_writes_the_calcium(tmp_path):
    from powerstroke.cli import main

    out = tmp_path / "twitch"
    assert main(["run", str(EXAMPLES / "twitch.toml"), "--model", TWITCH, "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "timeseries.csv").open()))
    assert {"[Ca2+] [uM]", "troponin", "[Ca2+]_tn [uM]", "n_scale"} <= set(rows[0])
    calcium = np.array([float(r["[Ca2+] [uM]"]) for r in rows])
    tension = np.array([float(r["tension [T0]"]) for r in rows])
    # at rest pCa 7 (0.1 uM); the stimulus raises it by ca_peak (18 uM, to 2 digits) and the tension follows
    assert calcium[0] == pytest.approx(0.1, rel=1e-9)
    assert calcium.max() - calcium[0] == pytest.approx(18.0, rel=0.03)
    assert tension.max() > 10 * tension[0] and tension[-1] < 0.1 * tension.max()
    assert json.loads((out / "summary.json").read_text())


def test_the_train_example_gives_one_release_per_stimulus():
    p = load_protocol(EXAMPLES / "stimulus_train.toml")
    assert p.activation.stimulus_times == pytest.approx([10.0 + 100.0 * i for i in range(20)], rel=1e-12)
    r = simulate(p, model=TWITCH, sample_ms=1.0)
    assert r.stats["events"] >= 20
    # each stimulus starts a new rise of the free calcium: 20 upward jumps of its slope
    rising = np.diff(r.calcium) > 0
    assert np.count_nonzero(rising[1:] & ~rising[:-1]) == 20


def test_the_pca_steps_example_settles_on_the_thesis_force_pca_relation_at_each_step():
    """Each level held long enough to settle (the identity check holds 2 s to 1e-4): the tension just before the
    next step is the thesis model's at that pCa, and after the last step back at rest."""
    p = load_protocol(EXAMPLES / "pca_steps.toml")
    r = simulate(p, model=TWITCH, sample_ms=1.0)
    steps = p.activation.pca_steps
    ends = [t for t, _ in steps[1:]] + [p.duration]
    for (_, pca), end in zip(steps, ends):
        thesis = simulate(Protocol(steps=(Hold(1.0),), pca=pca))
        i = np.searchsorted(r.t, end - 1.0)
        assert r.calcium[i] == pytest.approx(10.0 ** (3.0 - pca), rel=1e-9)  # the bath's calcium, exactly
        assert r.tension[i] == pytest.approx(thesis.tension[-1], rel=2e-3, abs=2e-3 * r.T0), pca


def test_the_thesis_model_refuses_stimuli_in_one_line():
    p = load_protocol(EXAMPLES / "twitch.toml")
    for name in ("thesis", "hill"):
        one_line_input_error(lambda: simulate(p, model=name), f"the {name} model has constant calcium",
                             "thesis_twitch")


def test_run_refuses_stimuli_for_the_thesis_model_in_one_line(tmp_path, capsys):
    from powerstroke.cli import main

    # twitch.toml names thesis_twitch (issue 23); --model thesis overrides it, and is refused
    assert main(["run", str(EXAMPLES / "twitch.toml"), "--model", "thesis", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "cannot follow the protocol's [activation] stimuli" in err


def test_activation_from_rest_is_refused_by_the_twitch_model():
    from powerstroke.protocols import Activate

    one_line_input_error(lambda: simulate(Protocol(steps=(Activate(10.0),)), model=TWITCH), "use hold steps")


def test_a_stimulus_on_a_step_boundary_is_applied_once():
    one = simulate(Protocol(steps=(Hold(300.0),), pca=7.0, activation=Activation(times=(10.0,))), model=TWITCH)
    two = simulate(Protocol(steps=(Hold(10.0), Hold(290.0)), pca=7.0, activation=Activation(times=(10.0,))),
                   model=TWITCH)
    # the same state at the end (to the solver's rtol, 1e-8, over a few hundred steps); twice the release would
    # double the calcium above rest
    for name in ("calcium", "troponin", "tension"):
        assert getattr(two, name)[-1] == pytest.approx(getattr(one, name)[-1], rel=1e-6), name
    assert (two.calcium.max() - two.calcium[0]) / two.params.ca_peak == pytest.approx(1.0, abs=1e-3)


def test_a_train_from_python_and_from_a_file_is_the_same():
    train = Activation(frequency=20.0, count=3, start=5.0)
    assert train.stimulus_times == pytest.approx((5.0, 55.0, 105.0), rel=1e-12)
    data = {"protocol": {"pca": 7}, "step": [{"kind": "hold", "duration": "200 ms"}],
            "activation": {"frequency": "20 Hz", "count": 3, "start": "5 ms"}}
    assert protocol_from_dict(data).activation == train
    assert "activation" in json_schema()["properties"]
    data["activation"] = {"pca_steps": [["100 ms", 5.5]]}
    assert protocol_from_dict(data).activation == Activation(pca_steps=((100.0, 5.5),))
    assert Activation(pca_steps=((100.0, 5.5),)).stimulus_times == ()


BASE = {"protocol": {"pca": 7}, "step": [{"kind": "hold", "duration": "500 ms"}]}


@pytest.mark.parametrize("activation, fragments", [
    ({"times": ["-5 ms"]}, ("activation.times[1]", "outside the allowed range")),
    ({"times": ["0 ms", "5 ms"]}, ("activation.times", "closer than 10 ms")),
    ({"times": ["50 ms", "20 ms"]}, ("activation.times", "must increase")),
    ({"times": ["0 ms", "abc"]}, ("activation.times[2]", "cannot read 'abc'")),
    ({"times": "0 ms"}, ("activation.times", "expected a list")),
    ({"times": [10]}, ("activation.times[1]", "a unit is required")),
    ({"frequency": "500 Hz"}, ("activation.frequency", "[0.1, 100] Hz")),
    ({"frequency": "20 Hz", "count": 2.5}, ("activation.count", "whole number")),
    ({"frequency": "20 Hz", "count": 500}, ("activation.count", "at most 200")),
    ({"frequency": "1 Hz", "count": 3}, ("activation:", "not before the protocol's end (500 ms)")),
    ({"times": ["0 ms"], "frequency": "10 Hz"}, ("activation.times", "not both")),
    ({}, ("activation:", "give the stimulus times, a frequency (with count), or pca_steps")),
    ({"freq": "1 Hz"}, ("activation.freq", "unknown key")),
    ("20 Hz", ("activation:", "must be a table")),
    ({"pca_steps": [["100 ms", 15]]}, ("activation.pca_steps[1] pCa", "[0, 14]")),
    ({"pca_steps": [["100 ms"]]}, ("activation.pca_steps[1]", "a [time, pCa] pair")),
    ({"pca_steps": "5.5"}, ("activation.pca_steps", "a list of [time, pCa] pairs")),
    ({"pca_steps": [["300 ms", 5], ["100 ms", 6]]}, ("activation.pca_steps", "times must increase")),
    ({"pca_steps": [["600 ms", 5]]}, ("activation:", "not before the protocol's end")),
])
def test_bad_activation_tables_are_refused_in_one_line(activation, fragments):
    one_line_input_error(lambda: protocol_from_dict({**BASE, "activation": activation}, origin="p.toml"),
                         "p.toml: ", *fragments)


def test_the_model_is_registered_and_listed():
    m = get_model(TWITCH)
    assert m.stimulated and not get_model("thesis").stimulated
    assert set(m.parameters.specs) >= set(get_model("thesis").parameters.specs)
