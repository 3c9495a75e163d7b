"""What a figure plots, as data: panels of labelled series, written to CSV and drawn by matplotlib.

A figure builder returns a ``FigureData``; the same object is drawn (PNG, SVG) and written as
the CSV of exactly what is plotted, so the picture and the table cannot disagree.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import NumericalError

#: how a series is drawn: thesis captions speak of thick, thin and dotted lines, dots and squares
STYLES = {
    "thick": dict(ls="-", lw=2.0, marker=""),
    "thin": dict(ls="-", lw=0.9, marker=""),
    "dotted": dict(ls=":", lw=1.4, marker=""),
    "dashed": dict(ls="--", lw=1.0, marker=""),
    "dots": dict(ls="", marker="o", ms=4),
    "squares": dict(ls="", marker="s", ms=4),
    "crosses": dict(ls="", marker="x", ms=6),
}


@dataclass(frozen=True)
class Series:
    label: str
    x: np.ndarray
    y: np.ndarray
    style: str = "thin"
    color: str = "k"
    #: for reference facts drawn as error bars: half-width in x (e.g. +/-1 nm on an intercept)
    xerr: float = 0.0

    def __post_init__(self):
        if self.style not in STYLES:
            raise ValueError(f"unknown style {self.style!r}; allowed: {', '.join(STYLES)}")
        x, y = np.asarray(self.x, dtype=float), np.asarray(self.y, dtype=float)
        if x.shape != y.shape or x.ndim != 1:
            raise ValueError(f"series {self.label!r}: x and y must be 1-D of equal length")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "y", y)


@dataclass(frozen=True)
class Panel:
    xlabel: str
    ylabel: str
    series: tuple[Series, ...]
    title: str = ""
    xscale: str = "linear"
    ylim: tuple[float, float] | None = None
    xlim: tuple[float, float] | None = None
    hlines: tuple[float, ...] = ()


@dataclass(frozen=True)
class FigureData:
    number: str  #: "4.2"
    caption: str  #: the thesis's caption, verbatim (OCR repaired)
    conditions: str  #: what powerstroke ran: pCa, [ATP], temperature, protocol details
    panels: tuple[Panel, ...]
    notes: tuple[str, ...] = field(default_factory=tuple)  #: departures, missing data, known failures

    @property
    def stem(self) -> str:
        return f"fig_{self.number.replace('.', '_')}"

    def check_finite(self) -> None:
        """A NaN on a model curve is a numerical failure, never a gap in a picture."""
        for panel in self.panels:
            for s in panel.series:
                if not (np.all(np.isfinite(s.x)) and np.all(np.isfinite(s.y))):
                    raise NumericalError(f"Fig. {self.number}: series {s.label!r} contains NaN or infinity")


def write_csv(fig: FigureData, path: Path, header: dict[str, str]) -> None:
    """Long format, one row per plotted point: panel, series, x quantity, x, y quantity, y."""
    with open(path, "w", newline="") as fh:
        for key, value in {**header, "figure": fig.number, "caption": fig.caption,
                           "conditions": fig.conditions}.items():
            fh.write(f"# {key}: {value}\n")
        for note in fig.notes:
            fh.write(f"# note: {note}\n")
        w = csv.writer(fh)
        w.writerow(["panel", "series", "x_quantity", "x", "y_quantity", "y"])
        for i, panel in enumerate(fig.panels, start=1):
            for s in panel.series:
                for x, y in zip(s.x, s.y):
                    w.writerow([i, s.label, panel.xlabel, f"{x:.10g}", panel.ylabel, f"{y:.10g}"])


def draw(fig: FigureData, stem: Path) -> list[Path]:
    """PNG and SVG of the figure at ``stem``.png / .svg."""
    from matplotlib.figure import Figure  # no pyplot: the caller's backend stays theirs

    n = len(fig.panels)
    mfig = Figure(figsize=(6.4, 4.6 * n))
    axes = mfig.subplots(n, 1, squeeze=False)
    labels = [[s.label for s in panel.series] for panel in fig.panels]
    for i, (ax, panel) in enumerate(zip(axes[:, 0], fig.panels)):
        for s in panel.series:
            kw = dict(STYLES[s.style])
            if s.xerr:
                ax.errorbar(s.x, s.y, xerr=s.xerr, color=s.color, label=s.label, capsize=3, **kw)
            else:
                ax.plot(s.x, s.y, color=s.color, label=s.label, **kw)
        for h in panel.hlines:
            ax.axhline(h, color="0.8", lw=0.5)
        ax.set_xscale(panel.xscale)
        ax.set_xlabel(panel.xlabel)
        ax.set_ylabel(panel.ylabel)
        if panel.ylim:
            ax.set_ylim(*panel.ylim)
        if panel.xlim:
            ax.set_xlim(*panel.xlim)
        if panel.title:
            ax.set_title(panel.title, fontsize=9)
        # below the axes (fact labels are long and curves fill the plot), once for panels sharing series
        if i == n - 1 or labels[i] != labels[i + 1]:
            ax.legend(frameon=False, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    mfig.subplots_adjust(hspace=0.3 if len({tuple(x) for x in labels}) == 1 else 0.8)
    mfig.suptitle(f"Fig. {fig.number} (powerstroke)", fontsize=10)
    paths = [stem.with_suffix(".png"), stem.with_suffix(".svg")]
    mfig.savefig(paths[0], dpi=110, bbox_inches="tight")
    mfig.savefig(paths[1], bbox_inches="tight")
    return paths
