"""report.html is made through templates that escape every value (report/html.py: fill, join)."""

from types import SimpleNamespace

from powerstroke.report.checktable import STATUS
from powerstroke.report.html import Html, fill, fit_section, join, write_report

HOSTILE = "<script>alert('x')</script> & co"
ESCAPED = "&lt;script&gt;alert(&#x27;x&#x27;)&lt;/script&gt; &amp; co"
STEM = "fig <i>&'"  #: a file name (no slash)


def row(kind="prediction", status=STATUS["pass"], known_failure="", **changes):
    base = {"id": "x", "figure": "4.3", "section": "", "where": "line 1", "claim": "a claim", "reference": 1.0,
            "comparison": "rel", "tolerance": 0.05, "source": "thesis", "reason": "printed to 2 digits",
            "sets": {"a set": {"kind": kind, "model": 1.01, "status": status, "known_failure": known_failure}}}
    return {**base, **changes}


def test_fill_escapes_text_and_keeps_its_own_markup():
    inner = fill("<b>$x</b>", x="a < b & c")
    assert inner == "<b>a &lt; b &amp; c</b>"
    assert fill("<p>$x</p>", x=inner) == "<p><b>a &lt; b &amp; c</b></p>"  # Html made here is not escaped twice
    assert join(["<i>", Html("<br>")]) == "&lt;i&gt;<br>"


def test_every_value_in_the_report_is_escaped(tmp_path):
    """A hostile caption, note, conditions, check (claim, where, source, reason, known failure), figure
    number and file name, parameter-set name, and fit group, parameter, unit and flag: each appears
    escaped in report.html, and no <script> reaches the page."""
    fig = SimpleNamespace(number="4.3" + HOSTILE, stem=STEM, caption=HOSTILE, conditions=HOSTILE,
                          notes=[HOSTILE])
    (tmp_path / f"{fig.stem}.png").write_bytes(b"\x89PNG")
    rows = [row(figure=fig.number, claim=HOSTILE, where=HOSTILE, source=HOSTILE, reason=HOSTILE),
            row(figure="", kind="identity", claim=HOSTILE, known_failure=HOSTILE, status=STATUS["known"]),
            row(figure="", section=HOSTILE)]
    fit = SimpleNamespace(names=[HOSTILE], units=[HOSTILE], estimates=[1.0], standard_errors=[9e9], printed=[1.0],
                          deviation=[0.5], not_identifiable=[True], identifiability=[HOSTILE])
    fits = fit_section([(HOSTILE, fit, ""), ("group " + HOSTILE, None, HOSTILE)])
    write_report(tmp_path / "report.html", [fig], rows, {"parameters": HOSTILE, HOSTILE: "x"}, [fits])
    text = (tmp_path / "report.html").read_text()
    assert "<script>" not in text and "alert('x')" not in text
    # 19 hostile fields (figure 4, checks 7, meta 2, fits 6), the figure number and section used several times
    assert text.count(ESCAPED) >= 19
    assert f"<h2 id='{ESCAPED}'>{ESCAPED}</h2>" in text
    assert f"id='fig4.3{ESCAPED}'" in text and "href='fig &lt;i&gt;&amp;&#x27;.svg'" in text
    assert f"<p class='caption'>Thesis caption: {ESCAPED}</p>" in text
    assert f"<b>parameters</b>: {ESCAPED}" in text
    assert "<td><b>+50.0%</b></td>" in text  # the report's own markup is kept
