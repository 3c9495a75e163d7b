"""The CLI: outputs with unit-named columns; every user error one line on stderr, exit 2."""

import csv
import subprocess
import sys

import pytest

from powerstroke.cli import main


def test_steady_csv_columns_and_rows(tmp_path):
    out = tmp_path / "s.csv"
    assert main(["steady", "--velocity", "-1", "0", "0.5", "--csv", str(out)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 3
    for column in ("velocity [um/s]", "tension [pN]", "N_s [bridges]", "x_bar [nm]", "energy_rate [pN*nm/ms]",
                   "F [1/s]", "G [1/s]", "T_am [ms]", "N_am [bridges]"):
        assert column in rows[0]
    for row in rows:  # the [T0] column is the [pN] one over the thesis's T0 = 449.7 pN (6 digits written)
        assert float(row["tension [T0]"]) == pytest.approx(float(row["tension [pN]"]) / 449.7, rel=1e-5)
    tension = [float(row["tension [T0]"]) for row in rows]
    assert tension[0] < tension[1] < tension[2]  # force falls in shortening, rises in stretch (Hill 1938, Katz 1939)


def test_out_folder_gets_table_and_figure(tmp_path):
    assert main(["steady", "--out", str(tmp_path / "r")]) == 0
    assert (tmp_path / "r" / "steady_state.csv").stat().st_size > 0
    assert (tmp_path / "r" / "force_velocity.png").read_bytes()[:4] == b"\x89PNG"


def test_table_is_printed_without_files(capsys):
    assert main(["steady", "--velocity", "0"]) == 0
    assert "tension [T0]" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["steady", "--velocity", "-9"], "zero-tension speed"),
        (["steady", "--pca", "abc"], "invalid float value"),
        (["steady", "--set", "Vm=2 um/s"], "unknown parameter 'Vm'"),
        (["steady", "--set", "V_m=2"], "a unit is required"),
        (["steady", "--set", "V_m=2 N"], "wrong dimension"),
        (["steady", "--atp", "-1"], "[ATP] = -1 mM"),
        (["steady", "--params", "/no/such.toml"], "no such parameter file"),
        (["steady", "--plot", "x.txt"], "must end in .png"),
        (["steady", "--velocity", "1 N"], "wrong dimension"),
        (["bogus"], "invalid choice"),
    ],
)
def test_user_errors_are_one_line(argv, fragment, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_console_script_runs_as_a_module():
    done = subprocess.run([sys.executable, "-m", "powerstroke", "steady", "--velocity", "0"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0 and "tension" in done.stdout


def test_run_writes_series_summary_and_figure(tmp_path):
    import json

    out = tmp_path / "run"
    assert main(["run", "examples/protocols/step_release_0p2ms.toml", "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "timeseries.csv").open()))
    assert {"time [ms]", "tension [T0]", "N_s [bridges]", "x_bar [nm]", "velocity [um/s]"} <= set(rows[0])
    summary = json.loads((out / "summary.json").read_text())
    step = summary["steps"][1]
    assert step["kind"] == "length_step"
    # T1 is the lowest tension written for the step (Sec. 5.2's definition; 5% margin as in t1_t2),
    # a release lowers it and the 1% floor bounds it
    start = step["start_ms"]
    during = [float(r["tension [T0]"]) for r in rows if start <= float(r["time [ms]"]) <= start + 0.21]
    assert step["T1_T0"] == pytest.approx(min(during), rel=1e-5)  # the CSV keeps 6 significant digits
    assert 0.01 - 1e-4 <= step["T1_T0"] < 1.0
    assert (out / "tension_length.png").read_bytes()[:4] == b"\x89PNG"
    import pyarrow.parquet as pq

    assert pq.read_table(out / "timeseries.parquet").num_rows == len(rows)


@pytest.mark.parametrize(
    "body, fragment",
    [('[[step]]\nkind = "hold"\nduration = "-1 ms"\n', "step[1].duration: must be positive"),
     ('[[step]]\nkind = "hold"\nduraton = "1 ms"\n', "step[1].duraton: unknown key"),
     ('[[step]]\nkind = "length_step"\namplitude = "-4 um/s"\nduration = "0.2 ms"\n', "wrong dimension"),
     ('[[step]]\nkind = "load_clamp"\nload = 3\nduration = "5 ms"\n', "step[1].load")],
)
def test_bad_protocol_is_refused_and_nothing_is_written(tmp_path, capsys, body, fragment):
    path = tmp_path / "bad.toml"
    path.write_text(body)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and fragment in err and err.count("\n") == 1
    assert not out.exists()


def test_steps_ladder_table(tmp_path):
    out = tmp_path / "ladder.csv"
    assert main(["steps", "--amplitude", "-2", "2", "--duration", "0.2", "--csv", str(out)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert [float(r["amplitude [nm]"]) for r in rows] == [-2.0, 2.0]
    assert all(0.85 <= float(r["T2/T0"]) <= 1.2 for r in rows)  # FHS: T2 near T0 for small steps
    assert main(["steps", "--amplitude", "-2", "--duration", "9"]) == 2
