"""Inputs and faults of issue 23 that the bad-input corpus (tests/corpus) cannot hold: files too large to
write out in it (nested 100,000 deep), Ctrl-C in the middle of a command, a full disk, a second run into
one folder, and what must still be accepted (the examples with their own model, replicates that differ)."""

from __future__ import annotations

import errno
import json
import xml.etree.ElementTree as ET
from pathlib import Path
from types import SimpleNamespace

import pytest

from powerstroke.cli import main
from powerstroke.units import to_internal

EXAMPLES = Path(__file__).parents[1] / "examples" / "protocols"
DEEP = 100_000


def _listing(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def _refused(argv, capsys, *fragments, code=2):
    assert main(argv) == code
    captured = capsys.readouterr()
    err = captured.err
    assert err.count("\n") == 1 and err.startswith("powerstroke: ") and "Traceback" not in err, err
    for fragment in fragments:
        assert fragment in err, (fragment, err)
    return err


@pytest.mark.parametrize("name, text", [
    ("p.json", '{"protocol": {"name": ' + "[" * DEEP + "]" * DEEP + "}}"),
    ("p.toml", "[protocol]\nname = " + "[" * DEEP + "]" * DEEP + "\n"),
    ("p.toml", "[protocol]\nname = " + "{a = " * DEEP + "1" + "}" * DEEP + "\n"),
], ids=["json-arrays", "toml-arrays", "toml-inline-tables"])
def test_a_protocol_nested_100000_deep_is_refused_in_one_line(name, text, tmp_path, monkeypatch, capsys):
    (tmp_path / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    _refused(["run", name, "--out", "o"], capsys, f"powerstroke: error: {name}: nested too deeply",
             "nest at most 32 levels")
    assert _listing(tmp_path) == [name]


def test_a_parameter_file_nested_100000_deep_is_refused(tmp_path, monkeypatch, capsys):
    (tmp_path / "p.toml").write_text("A01 = " + "[" * DEEP + "]" * DEEP + "\n")
    monkeypatch.chdir(tmp_path)
    _refused(["params", "--params", "p.toml"], capsys, "p.toml: nested too deeply")


@pytest.mark.parametrize("text, unit, expected", [
    ("2.1 um/s", "nm/ms", 2.1), ("2.1um/s", "nm/ms", 2.1), ("5000 uM", "mM", 5.0), ("4.52 1/mM", "1/mM", 4.52),
    ("2.068e9 cm^-2", "nm^-2", 2.068e-5), ("45 deg", "rad", 0.7853981633974483), ("0.5", "", 0.5),
    ("8.1 degC", "degC", 8.1), ("0.715e-3 N/m", "pN/nm", 0.715), ("-4 nm", "nm", -4.0), ("1 ms^2", "ms^2", 1.0),
])
def test_a_number_and_a_unit_are_read(text, unit, expected):
    assert to_internal(text, unit, "x") == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("text, unit, fragment", [
    ("2**10", "", "no arithmetic"), ("10 ms + 10 ms", "ms", "no arithmetic"), ("1979-05-27", "", "no arithmetic"),
    ("100 ms*4", "ms", "no arithmetic"), ("2 ms - 1 ms", "ms", "no arithmetic"), ("4.5 %", "", "takes none"),
    ("4.5 rad", "", "takes none"), ("4.5 %", "rad", "is not an angle"), ("um/s", "nm/ms", "has no number"),
])
def test_arithmetic_dates_and_units_on_dimensionless_values_are_refused(text, unit, fragment):
    from powerstroke.errors import ParameterError

    with pytest.raises(ParameterError, match="x: ") as err:
        to_internal(text, unit, "x")
    assert fragment in str(err.value)


def test_ctrl_c_ends_a_command_in_one_line_with_130_and_leaves_nothing(tmp_path, monkeypatch, capsys):
    """Interrupted while its figure is written, after its table: steady --out leaves no file, no folder."""
    import powerstroke.figures.steady as figures

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(figures, "plot_force_velocity", interrupted)
    monkeypatch.chdir(tmp_path)
    err = _refused(["steady", "--velocity", "0", "-1", "--out", "d"], capsys, "interrupted", code=130)
    assert err == "powerstroke: interrupted; no file was left half-written\n"
    assert _listing(tmp_path) == []


def test_ctrl_c_during_reproduce_leaves_no_file(tmp_path, monkeypatch, capsys):
    """Interrupted at its last file (report.html), after every figure was staged: nothing is moved into place."""
    import importlib

    reproduce = importlib.import_module("powerstroke.report.reproduce")  # the package exports a function of that name

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(reproduce, "write_report", interrupted)
    monkeypatch.chdir(tmp_path)
    err = _refused(["reproduce", "--out", "r", "--figure", "4.2"], capsys, "interrupted", code=130)
    assert err == "powerstroke: interrupted; no file was left half-written\n"
    assert _listing(tmp_path) == []


def test_export_opensim_on_a_full_disk_names_the_file_and_leaves_nothing(tmp_path, monkeypatch, capsys):
    def full(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device", str(self))

    monkeypatch.setattr(Path, "write_text", full)
    monkeypatch.chdir(tmp_path)
    _refused(["export-opensim", "--out", "m.osim"], capsys, "powerstroke: error: cannot write m.osim: No space left on device")
    assert _listing(tmp_path) == []


def test_a_sweep_store_on_a_full_disk_names_its_file_and_is_removed(tmp_path, monkeypatch):
    from powerstroke.output import OutputError
    from powerstroke.sweep import store

    def full(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device", str(self))

    sweep = SimpleNamespace(fingerprint="f", path=tmp_path / "s.toml", text="", identity={}, parameters={}, axes=(),
                            outputs={}, figure="", sampling="grid", chunk_size=1)
    monkeypatch.setattr(Path, "write_text", full)
    with pytest.raises(OutputError, match=r"cannot write .*new/store/sweep\.json: No space left on device"):
        store.prepare(tmp_path / "new" / "store", sweep, 4, 1)
    assert _listing(tmp_path) == []


@pytest.mark.parametrize("name", ['x" injected="1', 'a"', "<m>", "a b", "arm/biceps", "1st", ""])
def test_export_opensim_refuses_a_name_that_is_not_an_object_name(name, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    _refused(["export-opensim", "--out", "m.osim", "--name", name], capsys, "argument --name: ", "is not a muscle name")
    assert _listing(tmp_path) == []


def test_the_fragment_is_written_by_an_xml_writer_whatever_the_name():
    from powerstroke.export.opensim import MILLARD, fit_muscle, osim_fragment

    text = osim_fragment(fit_muscle(MILLARD), name='x" injected="1 & <b>')
    muscle = ET.fromstring(text).find(MILLARD)
    assert muscle.attrib == {"name": 'x" injected="1 & <b>'}  # one attribute, the name as given


def test_a_second_run_into_one_folder_is_refused_unless_overwrite(tmp_path, monkeypatch, capsys):
    protocol = tmp_path / "p.toml"
    protocol.write_text('[[step]]\nkind = "activate"\nduration = "20 ms"\n')
    monkeypatch.chdir(tmp_path)
    assert main(["run", "p.toml", "--out", "o"]) == 0
    capsys.readouterr()
    first = (tmp_path / "o" / "summary.json").read_text()
    protocol.write_text('[[step]]\nkind = "activate"\nduration = "30 ms"\n')
    _refused(["run", "p.toml", "--out", "o"], capsys, "--out o already holds a run (timeseries.csv",
             "summary.json", "--overwrite to replace it")
    assert (tmp_path / "o" / "summary.json").read_text() == first
    assert main(["run", "p.toml", "--out", "o", "--overwrite"]) == 0
    assert json.loads((tmp_path / "o" / "summary.json").read_text()) != json.loads(first)


def test_a_protocol_names_its_model_and_model_overrides_it(tmp_path, monkeypatch, capsys):
    from powerstroke.protocols import load_protocol

    assert load_protocol(EXAMPLES / "twitch.toml").model == "thesis_twitch"
    from powerstroke.simulation import simulate

    protocol = load_protocol(EXAMPLES / "twitch.toml")
    assert simulate(protocol, sample_ms=5.0).model.name == "thesis_twitch"  # the library's default too
    (tmp_path / "p.toml").write_text('model = "hill"\n[[step]]\nkind = "activate"\nduration = "20 ms"\n')
    assert load_protocol(tmp_path / "p.toml").model == "hill"
    monkeypatch.chdir(tmp_path)
    # the thesis_twitch model cannot activate from rest (an activate step): --model overrides the file's hill
    assert main(["run", "p.toml", "--out", "a"]) == 0
    assert json.loads((tmp_path / "a" / "summary.json").read_text())["model"] == "hill"
    capsys.readouterr()
    assert main(["run", "p.toml", "--out", "b", "--model", "thesis"]) == 0
    assert json.loads((tmp_path / "b" / "summary.json").read_text())["model"] == "thesis"


def _examples():
    return sorted(EXAMPLES.glob("*.toml"))


def test_there_are_13_example_protocols():
    assert len(_examples()) == 13


@pytest.mark.parametrize("path", _examples(), ids=lambda p: p.stem)
def test_every_example_runs_with_the_readmes_command(path, tmp_path, capsys):
    """`powerstroke run examples/protocols/X.toml --out d`, nothing more: the four that need another model name it."""
    out = tmp_path / "d"
    assert main(["run", str(path), "--out", str(out)]) == 0, capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    wanted = {"twitch": "thesis_twitch", "stimulus_train": "thesis_twitch", "pca_steps": "thesis_twitch",
              "series_descending_limb": "thesis_series"}.get(path.stem, "thesis")
    assert summary["model"] == wanted


SIX_STEPS = ("amplitude [nm], duration [ms], T1 [T0], T2 [T0]\n-4, 0.2, 0.27, 0.79\n-2, 0.2, 0.66, 0.95\n"
             "-1, 0.2, 0.86, 0.98\n1, 0.2, 1.3, 1.02\n2, 0.2, 1.6, 1.03\n3, 0.2, 1.9, 1.03\n")


def test_fit_flags_an_estimate_at_its_bound(tmp_path, capsys):
    """Six plausible T1/T2 points whose stretches rise more steeply than A94 >= 0 allows: A94 ends at its lower
    bound 0 (before issue 23: deviation -100 %, an SE far beyond the estimate, and an empty flag column)."""
    (tmp_path / "six.csv").write_text(SIX_STEPS)
    assert main(["fit", "length-steps", "--data", str(tmp_path / "six.csv")]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("A94 "))
    assert abs(float(row.split()[2])) < 1e-6 and row.rstrip().endswith("at bound"), row
    assert "  A94: at its lower bound 0 ms^2: the fit stopped there" in out
    assert "warning: not identifiable from these data, or at a bound: A94" in out


def test_fit_model_flags_either_bound_and_only_at_it():
    import numpy as np

    from powerstroke import THESIS
    from powerstroke.fitting import fit_model

    x = np.linspace(0.0, 1.0, 8)
    # the data want A21 = 22, beyond its upper bound 20: it stops there; A22 (bounds 3-10) ends at 6, free
    result = fit_model(lambda p: p.A21 * x + p.A22, 22.0 * x + 5.0, THESIS, ("A21", "A22"), x=x)
    assert result.estimate("A21") == pytest.approx(20.0, rel=1e-9) and 5 < result.estimate("A22") < 7
    assert result.flagged("A21") and not result.flagged("A22"), result.identifiability
    assert result.identifiability[0].startswith("at its upper bound 20:")
    inside = fit_model(lambda p: p.A21 * x + p.A22, 12.0 * x + 6.0, THESIS, ("A21", "A22"), x=x)
    assert inside.estimate("A21") == pytest.approx(12.0) and not inside.not_identifiable.any()
