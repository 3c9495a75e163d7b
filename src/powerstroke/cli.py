"""The command line: a thin layer over the library. Every user error is one line, exit code 2."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from .errors import InputError, PowerstrokeError
from .fitting.command import add_fit_parser, run_fit
from .parameters.overrides import add_parameter_options, parameters_from_args
from .units import to_internal

# In V_m: shortening to the zero-tension speed, then dense slow stretch around A66 (0.0157 V_m).
DEFAULT_SWEEP = np.unique(np.concatenate([
    np.linspace(-1.05, 0.0, 22), [0.005, 0.01, 0.015, 0.02, 0.03, 0.05, 0.075], np.linspace(0.1, 1.0, 10),
]))
SHOWN = ["velocity [um/s]", "tension [T0]", "N_s", "x_bar [nm]", "energy_rate [E0]", "F [1/s]", "G [1/s]", "T_am [ms]"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise InputError(message)


def _velocity(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        pass
    try:
        return to_internal(text, "nm/ms", "--velocity")  # "2.1 um/s" and the like
    except PowerstrokeError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="powerstroke", description="Cross-bridge model of skeletal muscle (thesis chapters 4-5).")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    steady = sub.add_parser("steady", help="steady-state relations of chapter 4 (table, CSV, figure)")
    steady.add_argument("--velocity", nargs="+", type=_velocity, metavar="V",
                        help="sliding velocities in um/s per half-sarcomere, positive for stretch "
                        "(default: 39 values from -1.05 V_m to V_m, dense near slow stretch)")
    steady.add_argument("--pca", type=float, default=4.5, help="pCa (default 4.5, saturating)")
    steady.add_argument("--atp", type=float, default=None, metavar="MM", help="[ATP] in mM (default: atp_ref, 5 mM)")
    steady.add_argument("--sarcomere-length", type=float, default=2.1, metavar="UM", help="sarcomere length in um (default 2.1)")
    steady.add_argument("--csv", type=Path, metavar="FILE", help="write the table to FILE")
    steady.add_argument("--plot", type=Path, metavar="FILE.png", help="write the force-velocity figure")
    steady.add_argument("--out", type=Path, metavar="DIR", help="write steady_state.csv and force_velocity.png into DIR")
    add_parameter_options(steady)

    run = sub.add_parser("run", help="run a protocol file through the dynamic model of chapter 5")
    run.add_argument("protocol", type=Path, metavar="PROTOCOL.toml")
    run.add_argument("--out", type=Path, required=True, metavar="DIR",
                     help="folder for timeseries.csv/.parquet, summary.json and tension_length.png")
    add_parameter_options(run)

    steps = sub.add_parser("steps", help="Ford-Huxley-Simmons ladder of length steps from an isometric tetanus")
    steps.add_argument("--amplitude", nargs="+", type=float, required=True, metavar="NM",
                       help="step amplitudes in nm per half-sarcomere (negative = release)")
    steps.add_argument("--duration", type=float, default=0.2, metavar="MS", help="duration of each step (default 0.2 ms)")
    steps.add_argument("--recovery", type=float, default=40.0, metavar="MS", help="isometric hold after it (default 40 ms)")
    steps.add_argument("--temperature", type=float, default=None, metavar="C", help="temperature in degC (default 1)")
    steps.add_argument("--csv", type=Path, metavar="FILE", help="write the table to FILE")
    add_parameter_options(steps)

    rep = sub.add_parser("reproduce", help="every figure of thesis chapters 4-5 with its checks, and an HTML report")
    rep.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                     help="folder for fig_*.png/.svg/.csv, report.html and the decoding record (default: results)")
    rep.add_argument("--figure", nargs="+", metavar="N", help="only these figures, e.g. 4.2 5.1 (default: all 19)")
    add_parameter_options(rep)

    params = sub.add_parser("params", help="list the parameter set with units, sources and bounds")
    add_parameter_options(params)
    add_fit_parser(sub)
    return parser


def _run_steady(args) -> int:
    from .analysis.table import format_table, steady_table, write_csv
    from .model.steady import steady_state

    p = parameters_from_args(args)
    velocities = np.array(args.velocity) if args.velocity else DEFAULT_SWEEP * p.V_m
    for path in (args.csv, args.plot):
        if path is not None and path.exists() and path.is_dir():
            raise InputError(f"{path} is a directory; give a file name")
    if args.plot is not None and args.plot.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise InputError(f"--plot {args.plot}: the figure must end in .png, .svg or .pdf")
    # Compute everything before writing anything, so a failure leaves no partial output.
    s = steady_state(velocities, pca=args.pca, atp_mM=args.atp, sarcomere_length_um=args.sarcomere_length, params=p)
    columns, rows = steady_table(s)
    targets = []
    if args.out is not None:
        if args.out.exists() and not args.out.is_dir():
            raise InputError(f"--out {args.out} exists and is not a directory")
        args.out.mkdir(parents=True, exist_ok=True)
        targets = [args.out / "steady_state.csv", args.out / "force_velocity.png"]
    csv_paths = [x for x in (args.csv, targets[0] if targets else None) if x is not None]
    plot_paths = [x for x in (args.plot, targets[1] if targets else None) if x is not None]
    for path in csv_paths:
        write_csv(path, columns, rows)
        print(f"wrote {path}")
    if plot_paths:
        from .figures.steady import plot_force_velocity

        for path in plot_paths:
            plot_force_velocity(s, path)
            print(f"wrote {path}")
    if not csv_paths and not plot_paths:
        print(format_table(columns, rows, SHOWN))
    if s.extrapolated.any():
        print(f"note: stretch faster than V_m = {p.V_m:g} um/s extrapolates the thesis's fits (column 'extrapolated')",
              file=sys.stderr)
    return 0


def _run_protocol(args) -> int:
    from .output import write_run
    from .protocols import load_protocol
    from .simulation import simulate

    protocol = load_protocol(args.protocol)  # validated before anything is written
    p = parameters_from_args(args)
    if args.out.exists() and not args.out.is_dir():
        raise InputError(f"--out {args.out} exists and is not a directory")
    result = simulate(protocol, p, progress=_progress if sys.stderr.isatty() else None)
    for path in write_run(result, args.out):
        print(f"wrote {path}")
    return 0


def _progress(done: float, total: float) -> None:
    width = 30
    filled = int(width * done / total) if total > 0 else width
    print(f"\r[{'#' * filled}{'.' * (width - filled)}] {done:9.1f} / {total:.1f} ms", end="", file=sys.stderr)
    if done >= total:
        print(file=sys.stderr)


def _run_steps(args) -> int:
    from .analysis.table import format_table, write_csv
    from .experiments import step_ladder

    p = parameters_from_args(args)
    columns, rows = step_ladder(args.amplitude, args.duration, recovery_ms=args.recovery,
                                temperature_C=args.temperature, params=p)
    if args.csv is not None:
        write_csv(args.csv, columns, rows)
        print(f"wrote {args.csv}")
    else:
        print(format_table(columns, rows))
    return 0


def _run_reproduce(args) -> int:
    from .report import reproduce

    p = parameters_from_args(args)
    show = sys.stderr.isatty()

    def progress(what, done, total):
        if show:
            print(f"\r[{done}/{total}] {what:<12}", end="", file=sys.stderr, flush=True)

    r = reproduce(args.out, p, args.figure, progress)
    if show:
        print(file=sys.stderr)
    print(f"wrote {len(r.written)} files to {args.out} in {r.seconds:.1f} s; open {args.out / 'report.html'}")
    for label, kinds in (("predictions and data", ("prediction", "data")),
                         ("consistency identities (not counted as reproduced)", ("identity",))):
        print(f"{label}: {r.count('pass', kinds)} pass, {r.count('fail', kinds)} fail, "
              f"{r.count('known', kinds)} known failures, {r.count('unexpected', kinds)} known failures now pass")
    return 0 if r.count("fail") == 0 else 1


def _run_params(args) -> int:
    from .model.isometric import isometric_constants

    p = parameters_from_args(args)
    print(f"{'name':<20} {'value':>12}  {'unit':<10} source")
    for name, spec in p.specs.items():
        print(f"{name:<20} {getattr(p, name):>12.6g}  {spec.unit:<10} {spec.source}")
    print("\nderived (Sec. 4.5):")
    for name, value in vars(isometric_constants(p)).items():
        print(f"{name:<20} {value:>12.6g}")
    return 0


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        commands = {"steady": _run_steady, "run": _run_protocol, "steps": _run_steps, "reproduce": _run_reproduce,
                    "params": _run_params, "fit": run_fit}
        return commands[args.command](args)
    except PowerstrokeError as err:
        print(f"powerstroke: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:
        print(f"powerstroke: error: {err.strerror or err}: {err.filename}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
