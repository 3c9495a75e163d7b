"""Writing a dynamic run to a folder: time series (CSV, Parquet), summary (JSON), figure (PNG)."""

from __future__ import annotations

import json
from pathlib import Path

from .analysis.summary import summarize
from .analysis.table import write_csv
from .analysis.timeseries import run_table


def write_run(result, out_dir: Path) -> list[Path]:
    """Write ``timeseries.csv``, ``timeseries.parquet`` (if pyarrow is installed), ``summary.json``
    and ``tension_length.png`` into ``out_dir``; returns the paths written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    columns, rows = run_table(result)
    written = [out_dir / "timeseries.csv"]
    write_csv(written[0], columns, rows)
    parquet = _write_parquet(out_dir / "timeseries.parquet", columns, rows)
    if parquet is not None:
        written.append(parquet)
    else:
        import sys

        print("note: timeseries.parquet not written; install pyarrow (pip install 'powerstroke[parquet]')",
              file=sys.stderr)
    summary = summarize(result)
    written.append(out_dir / "summary.json")
    written[-1].write_text(json.dumps(summary, indent=2) + "\n")
    written.append(out_dir / "tension_length.png")
    from .figures.transient import plot_run

    plot_run(result, written[-1])
    return written


def _write_parquet(path: Path, columns, rows):
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    table = pa.table({name: rows[:, i] for i, name in enumerate(columns)})
    pq.write_table(table, path)
    return path
