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
    for column in ("velocity [um/s]", "tension [pN]", "N_s", "x_bar [nm]", "energy_rate [pN*nm/ms]",
                   "F [1/s]", "G [1/s]", "T_am [ms]", "N_am"):
        assert column in rows[0]
    assert float(rows[1]["tension [T0]"]) == pytest.approx(1.015, abs=0.01)  # isometric, see validation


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
