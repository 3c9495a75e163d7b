"""The self-contained HTML reproduction report: a summary, then each figure with its checks.

Pictures are embedded (base64 PNG), so the file can be mailed or archived alone; the SVG and
CSV beside it are linked.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

from .checktable import STATUS

STATUS_KEY = {word: key for key, word in STATUS.items()}  #: table word -> CSS class and count key
IDENTITY_WHAT = "a definition, the thesis's own arithmetic from its parameters, or a value a parameter was set to meet"
IDENTITY_NOTE = (f"Consistency identities ({IDENTITY_WHAT}): they check that powerstroke reads the thesis as it "
                 "computed, and are not counted as reproduced.")


def expected_text(row: dict) -> str:
    e, tol = row["reference"], row["tolerance"]
    return {"rel": f"{e:.6g} &plusmn; {100 * tol:.3g}%", "abs": f"{e:.6g} &plusmn; {tol:.3g}",
            "max": f"&le; {e:.4g}", "min": f"&ge; {e:.4g}"}[row["comparison"]]


def _esc(text: str) -> str:
    return html.escape(str(text), quote=True)


def _check_table(rows: list[dict]) -> str:
    out = []
    for row in rows:
        key = STATUS_KEY[row["status"]]
        why = _esc(row["reason"]) + (f" <em>Known failure: {_esc(row['known_failure'])}</em>" if row["known_failure"] else "")
        out.append(f"<tr class='{key}'><td>{_esc(row['claim'])}</td><td>{_esc(row['where'])}</td>"
                   f"<td>{expected_text(row)}</td><td>{row['model']:.5g}</td><td class='status'>{_esc(row['status'])}</td>"
                   f"<td>{_esc(row['source'])}</td><td>{why}</td></tr>")
    return ("<table class='checks'><tr><th>quantity</th><th>where</th><th>thesis or data</th><th>powerstroke</th>"
            "<th>result</th><th>source</th><th>tolerance: reason</th></tr>" + "".join(out) + "</table>")


def _check_tables(rows: list[dict]) -> str:
    """Predictions and data first; consistency identities in their own table, said not to count."""
    reproduced = [r for r in rows if r["kind"] != "identity"]
    identities = [r for r in rows if r["kind"] == "identity"]
    parts = [_check_table(reproduced)] if reproduced else []
    if identities:
        parts += [f"<p class='note'>{IDENTITY_NOTE}</p>", _check_table(identities)]
    return "".join(parts) or "<p class='note'>No quantitative check belongs here.</p>"


def fit_section(fits) -> str:
    """The re-identification table: each group's estimates beside the printed values.

    ``fits``: (group name, FitResult or None, note) in order; None when the group was not run.
    """
    rows = []
    for name, fit, note in fits:
        if fit is None:
            rows.append(f"<tr><td>{_esc(name)}</td><td colspan='6' class='note'>{_esc(note)}</td></tr>")
            continue
        for i, par in enumerate(fit.names):
            dev = fit.deviation[i]
            flag = fit.identifiability[i] if fit.not_identifiable[i] else ""
            big = abs(dev) > 0.10
            rows.append(
                f"<tr><td>{_esc(name) if i == 0 else ''}</td><td>{_esc(par)} [{_esc(fit.units[i])}]</td>"
                f"<td>{fit.estimates[i]:.4g}</td><td>{fit.standard_errors[i]:.2g}</td><td>{fit.printed[i]:.4g}</td>"
                f"<td>{'<b>' if big else ''}{100 * dev:+.1f}%{'</b>' if big else ''}</td><td>{_esc(flag)}</td></tr>")
    return ("<h2 id='fits'>Re-identification from the reference data</h2>"
            "<p>Each thesis group refitted (Levenberg-Marquardt, <code>powerstroke fit</code>) to the bundled "
            "reference data, starting from the thesis's values. Deviations above 10% are in bold; each is "
            "explained in <a href='fitting.md'>the fitting record</a> (section 'Deviations above 10 %'). "
            "The SEs of feature fits scale with the assumed tolerances.</p>"
            "<table><tr><th>group</th><th>parameter</th><th>estimate</th><th>SE</th><th>printed</th>"
            "<th>deviation</th><th>not identifiable</th></tr>" + "".join(rows) + "</table>")


def _counts(rows: list[dict]) -> dict[str, int]:
    counts = dict.fromkeys(STATUS, 0)
    for row in rows:
        counts[STATUS_KEY[row["status"]]] += 1
    return counts


def _summary_row(label: str, c: dict[str, int]) -> str:
    return (f"<tr><td>{label}</td><td>{sum(c.values())}</td><td>{c['pass']}</td>"
            f"<td>{c['fail']}</td><td>{c['known']}</td><td>{c['unexpected']}</td></tr>")


SUMMARY_HEAD = ("<tr><th>{}</th><th>checks</th><th>pass</th><th>fail</th><th>known failure</th>"
                "<th>unexpected pass</th></tr>")


CSS = """
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; line-height: 1.4; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.5em; vertical-align: top; text-align: left; }
tr.pass td.status { color: #1a7f37; } tr.fail td.status { color: #fff; background: #cf222e; }
tr.known td.status { color: #9a6700; } tr.unexpected td.status { color: #fff; background: #bf8700; }
img { max-width: 100%; } .caption { font-style: italic; } .note { color: #555; font-size: 0.9em; }
"""


def write_report(path: Path, figures, rows: list[dict], meta: dict[str, str], extra_sections=()) -> None:
    """``figures``: FigureData in order, drawn beside ``path`` as <stem>.png/.svg/.csv; ``rows``: checktable.check_rows."""
    by_figure: dict[str, list[dict]] = {}
    for row in rows:
        by_figure.setdefault(row["figure"], []).append(row)
    reproduced = _counts([r for r in rows if r["kind"] != "identity"])
    identity = _counts([r for r in rows if r["kind"] == "identity"])
    kind_rows = [_summary_row(kind, _counts([r for r in rows if r["kind"] == kind]))
                 for kind in ("prediction", "data", "identity")]
    figure_rows = [(f"#fig{fig.number}", f"Fig. {fig.number}", fig.number) for fig in figures]
    figure_rows.append(("#other", "values without a figure", ""))
    summary_rows = [_summary_row(f"<a href='{href}'>{label}</a>", _counts(by_figure.get(key, [])))
                    for href, label, key in figure_rows]
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>powerstroke reproduction report</title>",
        f"<style>{CSS}</style></head><body>",
        "<h1>Reproduction of the thesis's chapters 4 and 5</h1>",
        "<p>" + "<br>".join(f"<b>{_esc(k)}</b>: {_esc(v)}" for k, v in meta.items()) + "</p>",
        "<p>Every curve is computed from the model's equations and the identified parameters; nothing is tuned "
        "to a target. How the OCR'd thesis was read, and where powerstroke departs from it, is in the "
        "<a href='thesis-decoding.md'>decoding record</a>. The checks below are the same list the test suite "
        "runs (<code>powerstroke.validation</code>), and the same rows as <a href='checks.csv'>checks.csv</a>.</p>",
        "<h2>Summary</h2>",
        f"<p>Predictions and data: <b>{reproduced['pass']}</b> checks pass, <b>{reproduced['fail']}</b> fail, "
        f"<b>{reproduced['known']}</b> are known failures (documented non-reproductions), "
        f"<b>{reproduced['unexpected']}</b> known failures now pass.</p>",
        f"<p>Consistency identities: <b>{identity['pass']}</b> hold, <b>{identity['fail']}</b> fail, "
        f"<b>{identity['known']}</b> are known failures, <b>{identity['unexpected']}</b> known failures now pass. "
        f"They are not counted as reproduced: each is {IDENTITY_WHAT}.</p>",
        "<table>" + SUMMARY_HEAD.format("kind") + "".join(kind_rows) + "</table>",
        "<table>" + SUMMARY_HEAD.format("figure") + "".join(summary_rows) + "</table>",
        *extra_sections,
    ]
    for fig in figures:
        png = (path.parent / f"{fig.stem}.png").read_bytes()
        parts += [
            f"<h2 id='fig{fig.number}'>Fig. {fig.number}</h2>",
            f"<p class='caption'>Thesis caption: {_esc(fig.caption)}</p>",
            f"<p>Conditions: {_esc(fig.conditions)}</p>",
            *(f"<p class='note'>Note: {_esc(n)}</p>" for n in fig.notes),
            f"<img alt='Fig. {fig.number}' src='data:image/png;base64,{base64.b64encode(png).decode()}'>",
            f"<p><a href='{fig.stem}.svg'>SVG</a> &middot; <a href='{fig.stem}.csv'>CSV of the plotted data</a></p>",
            _check_tables(by_figure.get(fig.number, [])),
        ]
    parts += ["<h2 id='other'>Values without a figure</h2>", _check_tables(by_figure.get("", [])), "</body></html>"]
    path.write_text("\n".join(parts))
