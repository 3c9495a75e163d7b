"""Tension and length against time for a dynamic run, with a zoomed panel for each length step."""

from __future__ import annotations

from pathlib import Path

import numpy as np

MAX_ZOOMS = 6  #: length steps shown zoomed (a long ladder would make the panels unreadable)


def plot_run(result, path: str | Path) -> None:
    from matplotlib.figure import Figure  # no pyplot: the caller's backend stays theirs

    zooms = _length_steps(result)
    shown = zooms[:MAX_ZOOMS]
    rows = 3 if shown else 2
    fig = Figure(figsize=(max(7, 2.4 * len(shown)), 8.5 if shown else 6))
    grid = fig.add_gridspec(rows, max(len(shown), 1), height_ratios=[1, 1, 1.1][:rows])
    ax_t = fig.add_subplot(grid[0, :])
    ax_l = fig.add_subplot(grid[1, :], sharex=ax_t)
    ax_t.plot(result.t, result.tension / result.T0, "k-", lw=1)
    ax_t.set_ylabel("tension / T0")
    ax_t.set_xlabel("time [ms]")  # every panel its own label: the two are read apart
    ax_l.plot(result.t, result.length, "k-", lw=1)
    ax_l.set_ylabel("length change\n[nm / half-sarcomere]")
    ax_l.set_xlabel("time [ms]")
    for seg in result.segments[1:]:
        for ax in (ax_t, ax_l):
            ax.axvline(seg.t0, color="0.85", lw=0.5)
    for k, (number, step, start) in enumerate(shown):
        _zoom(fig.add_subplot(grid[2, k]), result, number, step, start)
    title = result.protocol.name or (result.protocol.source or "protocol")
    more = f"; zoomed: the first {MAX_ZOOMS} of {len(zooms)} length steps" if len(zooms) > MAX_ZOOMS else ""
    where = [] if result.model.name == "thesis" else [f"model {result.model.name}"]
    if "temperature_C" in result.model.conditions:
        where.append(f"{result.protocol.temperature_C:g} C")
    fig.suptitle(f"{title}{' (' + ', '.join(where) + ')' if where else ''}{more}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def _length_steps(result) -> list[tuple[int, object, float]]:
    """(step number from 1, LengthStep, start time [ms]) of every length step of the protocol."""
    found = []
    for index, step in enumerate(result.protocol.steps):
        starts = [s.t0 for s in result.segments if s.step_index == index]
        if step.kind == "length_step" and starts:
            found.append((index + 1, step, min(starts)))
    return found


def _zoom(ax, result, number: int, step, start: float) -> None:
    """Tension (black) and length (grey, right axis) from just before the step to its early recovery
    (phases 1-3 of Huxley and Simmons 1971 span a few ms at 1 C; at least 5 ms or 20 step durations)."""
    lo = start - max(step.duration, 0.5)
    hi = min(start + step.duration + max(20 * step.duration, 5.0), result.t[-1])
    inside = (result.t >= lo) & (result.t <= hi)
    ax.plot(result.t[inside], result.tension[inside] / result.T0, "k-", lw=1)
    ax.axvspan(start, start + step.duration, color="0.92", lw=0)
    right = ax.twinx()
    right.plot(result.t[inside], result.length[inside], "-", color="0.6", lw=0.8)
    right.tick_params(axis="y", colors="0.5", labelsize=7)
    right.set_ylabel("length change [nm] (grey)", fontsize=7, color="0.5")
    ax.tick_params(labelsize=7)
    ax.set_xlim(lo, hi)
    ax.set_xlabel("time [ms]", fontsize=8)
    ax.set_ylabel("tension / T0 (black)", fontsize=7)
    ax.set_title(f"step {number}: {step.amplitude:+g} nm in {step.duration:g} ms", fontsize=8)
    ax.set_ylim(*_padded(result.tension[inside] / result.T0))


def _padded(y: np.ndarray) -> tuple[float, float]:
    lo, hi = float(np.min(y)), float(np.max(y))
    pad = 0.05 * (hi - lo) or 0.05
    return lo - pad, hi + pad
