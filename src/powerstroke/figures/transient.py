"""Tension and length against time for a dynamic run."""

from __future__ import annotations

from pathlib import Path


def plot_run(result, path: str | Path) -> None:
    from matplotlib.figure import Figure  # no pyplot: the caller's backend stays theirs

    fig = Figure(figsize=(7, 6))
    ax_t, ax_l = fig.subplots(2, 1, sharex=True)
    ax_t.plot(result.t, result.tension / result.T0, "k-", lw=1)
    ax_t.set_ylabel("tension / T0")
    ax_l.plot(result.t, result.length, "k-", lw=1)
    ax_l.set_ylabel("length change [nm / half-sarcomere]")
    ax_l.set_xlabel("time [ms]")
    for seg in result.segments[1:]:
        for ax in (ax_t, ax_l):
            ax.axvline(seg.t0, color="0.85", lw=0.5)
    title = result.protocol.name or (result.protocol.source or "protocol")
    fig.suptitle(f"{title} ({result.protocol.temperature_C:g} C)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
