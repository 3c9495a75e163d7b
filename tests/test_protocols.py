"""Protocol files: the bundled examples load with the intended steps, the quintic length profile
is the one of Sec. 5.2, and bad files are refused in one line naming the file and the key."""

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from powerstroke.errors import InputError
from powerstroke.protocols import load_protocol
from powerstroke.protocols.loader import HALF_SARCOMERE_NM
from powerstroke.protocols.profiles import quintic_displacement, quintic_velocity

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "protocols"

# file -> (step kinds, {attribute of the last step: value}, {protocol attribute: value})
# Values are the numbers written in the files, converted to internal units (ms, nm, nm/ms);
# rel 1e-12 leaves room only for the float rounding of the unit conversion.
EXPECTED = {
    "tetanus.toml": (["activate"], {"duration": 500.0}, {"pca": 4.5, "atp_mM": 5.0, "temperature_C": 1.0}),
    "step_release_0p2ms.toml": (["activate", "length_step"],
                                {"amplitude": -4.0, "duration": 0.2, "recovery": 50.0}, {}),
    "step_stretch_1ms.toml": (["activate", "length_step"],
                              {"amplitude": 2.0, "duration": 1.0, "recovery": 50.0}, {}),
    "isovelocity_shortening.toml": (["activate", "ramp"], {"velocity": -1.05, "duration": 300.0}, {}),
    "series_descending_limb.toml": (["activate", "ramp"], {"velocity": 1.0, "duration": 10.0},
                                    {"sarcomere_length_um": 2.6}),
    "length_trace.toml": (["activate", "length_trace"], {"duration": 50.0}, {}),
    "load_step.toml": (["activate", "load_clamp"],
                       {"load": 0.8, "ramp": 0.0, "mass": None, "duration": 200.0,
                        "half_sarcomeres": 50e6 / HALF_SARCOMERE_NM}, {}),
    "load_ramp.toml": (["activate", "load_clamp"],
                       {"load": 0.4, "ramp": 4.5, "mass": 0.05, "viscosity": 0.0, "duration": 200.0,
                        "half_sarcomeres": 10e6 / HALF_SARCOMERE_NM}, {}),
    "warm_8C.toml": (["activate", "length_step"], {"amplitude": -2.0, "duration": 0.2},
                     {"temperature_C": 8.1}),
    "steps_from_isometric.toml": (["hold", "length_step", "length_step"],
                                  {"amplitude": 2.0, "duration": 0.2, "recovery": 20.0}, {}),
    "twitch.toml": (["hold"], {"duration": 800.0}, {"pca": 7.0, "temperature_C": 1.0}),
    "stimulus_train.toml": (["hold"], {"duration": 2500.0}, {"pca": 7.0, "temperature_C": 1.0}),
    "pca_steps.toml": (["hold"], {"duration": 3500.0}, {"pca": 7.0, "temperature_C": 1.0}),
}


def test_every_example_file_is_checked_here():
    """A new example without an expectation (or a deleted one) fails this test."""
    assert sorted(p.name for p in EXAMPLES.glob("*.toml")) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_example_loads_with_the_intended_steps(name):
    kinds, last, head = EXPECTED[name]
    path = EXAMPLES / name
    assert path.read_text().startswith("# "), "every example starts with a comment saying what it reproduces"
    p = load_protocol(path)
    assert [s.kind for s in p.steps] == kinds
    if kinds[0] == "activate" and len(kinds) > 1:
        assert p.steps[0].duration == pytest.approx(400.0, rel=1e-12)  # 400 ms of tetanus first
    for attr, value in last.items():
        got = getattr(p.steps[-1], attr)
        assert got == (None if value is None else pytest.approx(value, rel=1e-12, abs=1e-15)), attr
    for attr, value in head.items():
        assert getattr(p, attr) == pytest.approx(value, rel=1e-12), attr


def test_length_trace_example_is_a_half_nm_sinusoid():
    """0.5 sin(2 pi t / 10 ms) tabulated every 0.25 ms (6 decimals): amplitude 0.5 nm to 1e-6,
    back to 0 at 50 ms, and every point on the sine to the 5e-7 nm rounding."""
    step = load_protocol(EXAMPLES / "length_trace.toml").steps[1]
    t, x = np.array(step.time), np.array(step.length)
    assert len(t) == 201 and t[0] == 0.0 and x[0] == 0.0
    assert np.max(np.abs(x)) == pytest.approx(0.5, abs=1e-6)
    assert np.max(np.abs(x - 0.5 * np.sin(2 * np.pi * t / 10.0))) <= 5e-7
    assert step.source.endswith("length_trace.csv")


# --- the quintic profile of Sec. 5.2 ------------------------------------------------------------

@pytest.mark.parametrize("amplitude, duration", [(-4.0, 0.2), (2.0, 1.0), (-13.5, 0.1), (20.0, 5.0)])
def test_quintic_velocity_integrates_to_the_amplitude(amplitude, duration):
    """quad of the degree-4 velocity polynomial is exact to rounding; rel 1e-6 per the brief."""
    area, _ = quad(quintic_velocity, 0.0, duration, args=(amplitude, duration), epsabs=0, epsrel=1e-12)
    assert area == pytest.approx(amplitude, rel=1e-6)
    assert quintic_displacement(duration, amplitude, duration) == pytest.approx(amplitude, rel=1e-12)
    assert quintic_displacement(0.0, amplitude, duration) == 0.0


@pytest.mark.parametrize("amplitude, duration", [(-4.0, 0.2), (2.0, 1.0)])
def test_quintic_peak_velocity_is_1p875_A_over_D_at_the_midpoint(amplitude, duration):
    """30 s^2 (1 - s)^2 peaks at s = 1/2 with value 30/16 = 1.875; on a 10001-point grid (which
    contains s = 1/2) the largest |v| is that value."""
    s = np.linspace(0.0, 1.0, 10001)
    v = np.array([quintic_velocity(si * duration, amplitude, duration) for si in s])
    assert np.max(np.abs(v)) == pytest.approx(1.875 * abs(amplitude) / duration, rel=1e-12)
    assert s[np.argmax(np.abs(v))] == pytest.approx(0.5, abs=1e-12)
    assert v[0] == 0.0 and v[-1] == 0.0  # zero velocity at both ends


def test_quintic_velocity_is_the_derivative_of_the_displacement():
    """Central differences (h = 1e-6 ms) of the displacement match the velocity to 1e-6 rel;
    the O(h^2) truncation error is ~1e-10 here."""
    A, D, h = -4.0, 0.2, 1e-6
    for t in np.linspace(0.01, 0.19, 7):
        fd = (quintic_displacement(t + h, A, D) - quintic_displacement(t - h, A, D)) / (2 * h)
        assert fd == pytest.approx(quintic_velocity(t, A, D), rel=1e-6)


# --- bad files --------------------------------------------------------------------------------

ACTIVATE = '[[step]]\nkind = "activate"\nduration = "400 ms"\n'


def _step(**keys):
    lines = "".join(f"{k} = {v}\n" for k, v in keys.items())
    return ACTIVATE + "\n[[step]]\n" + lines


RELEASE = dict(kind='"length_step"', amplitude='"-4 nm"', duration='"0.2 ms"')
LOAD = dict(kind='"load_clamp"', load="0.8", duration='"200 ms"')


@pytest.mark.parametrize(
    "text, key, fragment",
    [
        ('[protocol]\nspeed = 1\n' + ACTIVATE, "protocol.speed", "unknown key; allowed: atp, floor_reading, model, name"),
        ('[protcol]\n' + ACTIVATE, "protcol", "unknown key; allowed: activation, model, protocol, series, step"),
        (_step(**RELEASE, amplitud='"-4 nm"'), "step[2].amplitud", "unknown key; allowed: amplitude"),
        (_step(**LOAD, weight="0.1"), "step[2].weight", "unknown key"),
        (_step(**{**RELEASE, "amplitude": '"-4 ms"'}), "step[2].amplitude", "wrong dimension"),
        (_step(**{**RELEASE, "amplitude": "-4"}), "step[2].amplitude", "a unit is required"),
        ('[protocol]\ntemperature = "8 ms"\n' + ACTIVATE, "protocol.temperature", "wrong dimension"),
        ('[protocol]\natp = "5 blorps"\n' + ACTIVATE, "protocol.atp", "cannot read"),
        ('[[step]]\nkind = "activate"\nduration = "-5 ms"\n', "step[1].duration", "must be positive"),
        ('[[step]]\nkind = "hold"\nduration = "0 ms"\n', "step[1].duration", "must be positive"),
        (_step(kind='"ramp"', velocity='"-1 um/s"', duration='"-1 ms"'), "step[2].duration", "must be positive"),
        (_step(**LOAD | {"duration": '"0 ms"'}), "step[2].duration", "must be positive"),
        (_step(**{**RELEASE, "amplitude": '"0 nm"'}), "step[2].amplitude", "must be non-zero"),
        (_step(**{**RELEASE, "amplitude": '"-21 nm"'}), "step[2].amplitude", "outside the allowed range [-20, 20]"),
        (_step(**{**RELEASE, "amplitude": '"25 nm"'}), "step[2].amplitude", "outside the allowed range [-20, 20]"),
        (_step(**{**RELEASE, "amplitude": '"0.03 um"'}), "step[2].amplitude", "outside the allowed range"),
        (_step(**{**RELEASE, "duration": '"0.005 ms"'}), "step[2].duration", "outside the allowed range [0.01, 5]"),
        (_step(**{**RELEASE, "duration": '"6 ms"'}), "step[2].duration", "outside the allowed range [0.01, 5]"),
        (_step(**{**RELEASE, "duration": '"-0.2 ms"'}), "step[2].duration", "outside the allowed range [0.01, 5]"),
        (_step(**{**RELEASE, "recovery": '"0 ms"'}), "step[2].recovery", "must be positive"),
        (_step(kind='"length_step"', duration='"0.2 ms"'), "step[2].amplitude", "required"),
        (_step(**LOAD | {"load": "2.5"}), "step[2].load", "outside the allowed range [0, 2]"),
        (_step(**LOAD | {"load": "-0.1"}), "step[2].load", "outside the allowed range [0, 2]"),
        (_step(**LOAD | {"mass": '"heavy"'}), "step[2].mass", "cannot read"),
        (_step(**LOAD | {"muscle_length": "10"}), "step[2].muscle_length", "a unit is required"),
        (_step(kind='"ramp"', velocity='"1001 um/s"', duration='"1 ms"'), "step[2].velocity",
         "outside the allowed range [-1000, 1000]"),
        # one speed limit for every length command: a 6 nm quintic in 0.01 ms peaks at 1125 um/s
        (_step(**{**RELEASE, "amplitude": '"6 nm"', "duration": '"0.01 ms"'}), "step[2]",
         "peaks at 1125 um/s per half-sarcomere is faster than 1000 um/s, the limit of every length command"),
        ('[[step]]\nkind = "jump"\n', "step[1].kind", "'jump' is not a step kind; allowed: activate"),
        ('[protocol]\nname = "no steps"\n', "step", "at least one [[step]] table is required"),
        ('[step]\nkind = "activate"\nduration = "1 ms"\n', "step", "at least one [[step]] table is required"),
        ('[protocol]\nname = 3\n' + ACTIVATE, "protocol.name", "must be a string"),
        ('[protocol]\npca = 15\n' + ACTIVATE, "protocol.pca", "outside the allowed range [0, 14]"),
        ('[protocol\nname = "x"\n', None, "not valid TOML"),
        ('[[step]]\nkind = "activate"\nduration = "400 ms\n', None, "not valid TOML"),
    ],
)
def test_bad_protocol_is_refused_in_one_line_naming_file_and_key(tmp_path, text, key, fragment):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        load_protocol(path)
    message = str(err.value)
    assert "\n" not in message, message
    assert message.startswith(f"{path}: "), message  # the file first
    if key is not None:
        assert f": {key}: " in message, message  # then the key
    assert fragment in message, message


TRACE_TOML = ACTIVATE + '\n[[step]]\nkind = "length_trace"\nfile = "trace.csv"\n'


@pytest.mark.parametrize(
    "csv_text, fragment",
    [
        ("time [ms],length [um]\n0,0\n1,1\n", "needs columns 'time [ms]' and 'length [nm]'"),
        ("time,length\n0,0\n1,1\n", "needs columns"),
        ("length [nm]\n0\n1\n", "needs columns"),
        ("", "needs columns"),
        ("time [ms],length [nm]\n0,0\n2,1\n1,2\n", "times must start at 0 ms and increase"),
        ("time [ms],length [nm]\n0,0\n1,1\n1,2\n", "times must start at 0 ms and increase"),
        ("time [ms],length [nm]\n0.5,0\n1,1\n", "times must start at 0 ms and increase"),
        ("time [ms],length [nm]\n0,0\n", "a trace needs at least two rows (time, length), found 1"),  # issue 14
        ("time [ms],length [nm]\n0,1\n1,1\n", "must start at 0 nm"),
        ("time [ms],length [nm]\n0,0\n1,abc\n", "every time and length must be a number"),
        ("time [ms],length [nm]\n0,0\n1\n", "every time and length must be a number"),
        ("time [ms],length [nm]\n0,0\n1,250\n", "beyond +/-200 nm"),
        # the speed limit of every length command: 20 nm in 0.01 ms is 2000 um/s
        ("time [ms],length [nm]\n0,0\n1,1\n1.01,21\n2,21\n",
         "from 1 to 1.01 ms the trace moves at 2000 um/s per half-sarcomere is faster than 1000 um/s"),
    ],
)
def test_bad_trace_csv_is_refused_naming_the_step_key_and_the_csv(tmp_path, csv_text, fragment):
    (tmp_path / "trace.csv").write_text(csv_text)
    path = tmp_path / "p.toml"
    path.write_text(TRACE_TOML)
    with pytest.raises(InputError) as err:
        load_protocol(path)
    message = str(err.value)
    assert "\n" not in message and message.startswith(f"{path}: step[2].file: "), message
    assert str(tmp_path / "trace.csv") in message and fragment in message, message


def test_missing_trace_and_missing_protocol_file(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text(TRACE_TOML)
    with pytest.raises(InputError, match=r"step\[2\]\.file: no such file"):
        load_protocol(path)
    with pytest.raises(InputError, match="no such protocol file"):
        load_protocol(tmp_path / "absent.toml")


def test_trace_comment_lines_are_skipped(tmp_path):
    """'#' lines are comments (the bundled CSV has one): 3 points remain, the last at 2 ms."""
    (tmp_path / "trace.csv").write_text("# note\ntime [ms],length [nm]\n0,0\n1,-0.5\n2,0\n")
    (tmp_path / "p.toml").write_text(TRACE_TOML)
    step = load_protocol(tmp_path / "p.toml").steps[1]
    assert step.time == (0.0, 1.0, 2.0) and step.length == (0.0, -0.5, 0.0)


# --- regressions: loader defects found in review, fixed; these must never return ---------------

@pytest.mark.parametrize("row", ["nan,0.5", "1,nan", "inf,0.5"])
def test_nonfinite_trace_values_are_refused(tmp_path, row):
    (tmp_path / "trace.csv").write_text(f"time [ms],length [nm]\n0,0\n{row}\n")
    (tmp_path / "p.toml").write_text(TRACE_TOML)
    with pytest.raises(InputError):
        load_protocol(tmp_path / "p.toml")


def test_length_trace_duration_is_validated(tmp_path):
    (tmp_path / "trace.csv").write_text("time [ms],length [nm]\n0,0\n1,1\n")
    (tmp_path / "p.toml").write_text(TRACE_TOML + 'duration = "not a duration"\n')
    with pytest.raises(InputError):
        load_protocol(tmp_path / "p.toml")


def test_unhashable_kind_is_an_input_error(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[[step]]\nkind = ["activate"]\nduration = "1 ms"\n')
    with pytest.raises(InputError):
        load_protocol(path)


def test_directory_instead_of_protocol_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError):
        load_protocol(tmp_path)


def test_load_ramp_longer_than_the_clamp_is_refused(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(_step(**LOAD | {"ramp": '"400 ms"'}))
    with pytest.raises(InputError):
        load_protocol(path)


def test_floor_reading_is_read_from_a_file_and_refused_in_one_line_if_unknown():
    from powerstroke.protocols import protocol_from_dict

    step = [{"kind": "activate", "duration": "400 ms"}]
    assert protocol_from_dict({"protocol": {"floor_reading": "follow"}, "step": step}).floor_reading == "follow"
    assert protocol_from_dict({"step": step}).floor_reading == "slack"  # the thesis's reading by default
    with pytest.raises(InputError) as err:
        protocol_from_dict({"protocol": {"floor_reading": "loose"}, "step": step})
    assert str(err.value).count("\n") == 0
    assert "protocol.floor_reading: expected one of 'slack', 'follow', got 'loose'" in str(err.value)
