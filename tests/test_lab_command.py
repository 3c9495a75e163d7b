"""powerstroke experiment: the files it writes and the one-line refusals (exit 2), issue 27."""

import csv
import json

import pytest

from powerstroke.cli import main


def test_experiment_writes_data_analysis_and_figure(tmp_path, capsys):
    assert main(["experiment", "ktr", "--model", "thesis", "thesis_series", "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["ktr.json", "ktr_thesis.csv", "ktr_thesis.json", "ktr_thesis.png"]
    header = next(csv.reader(open(tmp_path / "ktr_thesis.csv")))
    assert header == ["time [ms]", "length [nm]", "commanded_length [nm]", "tension [T0]", "fit [T0]"]
    analysis = json.loads((tmp_path / "ktr_thesis.json").read_text())
    assert analysis["fit"]["k_tr [1/s]"] > 0
    summary = json.loads((tmp_path / "ktr.json").read_text())
    assert summary["ran"] == ["thesis"] and "thesis_series" in summary["cannot"]
    assert "thesis_series: cannot: k_tr: the thesis_series model" in capsys.readouterr().out


@pytest.mark.parametrize("argv, line", [
    (["sinusoid", "--frequencies", "20 kHz"], "--frequencies 20000 Hz: above what a trace sampled every --dt-ms 0.01 ms "
                                              "resolves: at most 1/(8 x 0.01 ms) = 12500 Hz"),
    (["force-pca", "--pca-max", "15"], "--pca-max 15: outside the models' pCa range [0, 14]"),
    (["ktr", "--release", "5"], "--release 5 nm in 0.5 ms does not slacken the thesis fibre"),
    (["ktr", "--loads", "0.3"], "--loads does not apply to the ktr experiment (it is an option of power-load)"),
    (["force-pca", "--model", "hill"], "force-pca: the hill model does not respond to pca"),
    (["power-load", "--loads", "0.2", "1.5", "0.4", "0.6"], "--loads 1.5: loads lie between 0 and 1 T0"),
])
def test_bad_options_are_one_line_exit_2(tmp_path, capsys, argv, line):
    out = tmp_path / "out"
    assert main(["experiment", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and line in err
    assert not out.exists()  # nothing written
