"""`powerstroke reproduce`: all 19 figures, their CSVs, checks.csv and the report, whose check table is
the validation list's (the same `run_checks` the validation tests assert on)."""

import csv
import html
import re
from pathlib import Path

import pytest

from powerstroke.cli import main
from powerstroke.errors import NumericalError
from powerstroke.figures import catalog
from powerstroke.report import reproduce
from powerstroke.parameters import PARAMETER_SETS
from powerstroke.report.checktable import PER_SET, check_rows, columns, counted, status, summary_lines
from powerstroke.report.html import IDENTITY_NOTE
from powerstroke.validation import ALL_CHECKS, run_checks

THESIS_FIGURES = [f"4.{i}" for i in range(2, 9)] + [f"5.{i}" for i in range(1, 13)]


@pytest.fixture(scope="module")
def full_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    return out, reproduce(out)


def test_catalog_is_the_thesis_list():
    assert list(catalog.FIGURES) == THESIS_FIGURES


def test_every_figure_is_written_with_its_csv(full_run):
    out, r = full_run
    for fig in r.figures:
        for suffix in (".png", ".svg", ".csv"):
            assert (out / f"{fig.stem}{suffix}").stat().st_size > 0
        with open(out / f"{fig.stem}.csv") as fh:
            rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
        plotted = sum(len(s.x) for panel in fig.panels for s in panel.series)
        assert len(rows) == plotted  # the CSV holds exactly what is drawn, point for point
    assert len(r.figures) == 19
    assert (out / "report.html").exists() and (out / "thesis-decoding.md").stat().st_size > 1000


@pytest.fixture(scope="module")
def fresh(full_run):
    """The checks run again here under each parameter set, independently of the report."""
    return {name: run_checks(p, checks=ALL_CHECKS) for name, p in PARAMETER_SETS.items()}


def test_report_table_is_the_validation_list(full_run, fresh):
    """The report renders every check once under each set, with the status `run_checks` gives it here; its
    summary counts, per set, the thesis's predictions and data apart from the identities and fitted
    quantities, and neither with the checks of a section beyond the thesis (Check.section)."""
    out, r = full_run
    assert list(r.results) == list(PARAMETER_SETS)
    text = (out / "report.html").read_text()
    for name, results in fresh.items():
        assert [x.check.name for x in r.results[name]] == [c.name for c in ALL_CHECKS]
        assert [status(x) for x in r.results[name]] == [status(x) for x in results]
        numbers = re.search(f"<b>{name}</b>: predictions and data <b>(\\d+)</b> pass, <b>(\\d+)</b> fail, "
                            f"<b>(\\d+)</b> are known failures", text)
        statuses = [status(x) for x in results if x.kind in ("prediction", "data") and not x.check.section]
        assert tuple(map(int, numbers.groups())) == tuple(statuses.count(s) for s in ("pass", "fail", "known")), name
    for number in THESIS_FIGURES:
        assert f"id='fig{number}'" in text


def test_one_count_everywhere(full_run, fresh, capsys):
    """The CLI's closing lines are the counts of the rows made here, thesis and beyond apart; the README
    quotes the same lines (so that its numbers are today's)."""
    out, r = full_run
    lines = summary_lines(check_rows(fresh))
    assert r.summary() == lines
    assert any(line.startswith("thesis-printed, thesis:") for line in lines)
    assert any(line.startswith("thesis-reidentified, beyond the thesis:") for line in lines)
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    for line in lines:
        assert line in readme, line


def test_identities_and_fitted_are_tabulated_apart(full_run):
    """In every section, the rows that count under no set come after the note that they are not counted, the
    predictions and data (under some set) before it."""
    out, r = full_run
    sections = (out / "report.html").read_text().split("<h2 id=")[1:]
    claims = {row["claim"]: counted(row) for row in r.rows}
    for section in sections:
        split = section.find(IDENTITY_NOTE)
        for name, counts in claims.items():
            at = section.find(f"<td>{html.escape(name, quote=True)}</td>")
            if at >= 0:
                assert (not counts) == (0 <= split < at), name


def test_checks_csv_is_the_same_table(full_run, fresh):
    """checks.csv holds one row per check, with each set's columns, equal to the rows made from run_checks'
    results here."""
    out, _ = full_run
    with open(out / "checks.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames) == columns(PARAMETER_SETS)
        written = list(reader)
    expected = check_rows(fresh)
    assert len(written) == len(expected) == len(ALL_CHECKS)
    for got, want in zip(written, expected):
        flat = {k: v for k, v in want.items() if k != "sets"}
        flat.update({f"{f}:{n}": s[f] for n, s in want["sets"].items() for f in PER_SET})
        for key, value in flat.items():
            assert (float(got[key]) if isinstance(value, float) else got[key]) == value, (want["id"], key)


def test_report_tabulates_the_re_identification(full_run):
    """Every identification group appears in the report's fit table (run, or said why not)."""
    from powerstroke.fitting.groups import GROUPS

    out, _ = full_run
    text = (out / "report.html").read_text()
    section = text[text.index("id='fits'"):]
    for name in GROUPS:
        assert f"<td>{name}</td>" in section
    assert (out / "fitting.md").stat().st_size > 1000


def test_a_figure_subset_and_bad_input(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path / "a"), "--figure", "4.3"]) == 0
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == [
        "checks.csv", "fig_4_3.csv", "fig_4_3.png", "fig_4_3.svg", "fitting.md", "report.html", "thesis-decoding.md"]
    assert main(["reproduce", "--out", str(tmp_path / "b"), "--figure", "4.1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "4.1" in err and "5.12" in err
    (tmp_path / "file").write_text("x")
    assert main(["reproduce", "--out", str(tmp_path / "file"), "--figure", "4.3"]) == 2
    assert not (tmp_path / "b").exists()


def test_a_failure_writes_nothing(tmp_path, monkeypatch):
    """A numerical failure in any figure leaves the output folder untouched."""
    def broken(p):
        raise NumericalError("solver failure (test)")

    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_text("keep")
    monkeypatch.setitem(catalog.FIGURES, "4.4", broken)
    with pytest.raises(NumericalError):
        reproduce(out, figures=["4.3", "4.4"])
    assert [p.name for p in out.iterdir()] == ["mine.txt"]
    assert not any(p.name.startswith(".powerstroke-") for p in tmp_path.iterdir())
