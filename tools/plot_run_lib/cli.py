"""Command line: plot_run RUN_DIR [--out DIR] [--format png]."""

import os
import sys

from teleop_cli import EXIT_OK, EXIT_RUNTIME, ArgumentParser

from .fig_delays import delay_rows
from .fig_errors import error_rows
from .fig_estimates import estimate_rows
from .fig_positions import position_rows
from .fig_torques import torque_rows
from .panels import render_figure
from .run_data import RunData, RunDataError, warn

FORMATS = ("png", "pdf", "svg")


def parse_args(argv):
    parser = ArgumentParser(
        prog="plot_run",
        description="Plot the telemetry of one teleoperation run: RUN_DIR/telemetry.csv (simulator) or "
                    "RUN_DIR/{master,slave}/telemetry.csv (distributed), plus RUN_DIR/shaper/delays.csv "
                    "and RUN_DIR/summary.json when present.")
    parser.add_argument("run_dir", metavar="RUN_DIR", help="directory of the run")
    parser.add_argument("--out", metavar="DIR", help="output directory (default: RUN_DIR/plots)")
    parser.add_argument("--format", choices=FORMATS, default="png", help="image format (default: png)")
    return parser.parse_args(argv)


def figures(run):
    """(file stem, title, rows) of every figure."""
    t_start, t_end = run.time_span()
    return [
        ("positions", "Joint positions", position_rows()),
        ("tracking_errors", "Tracking errors", error_rows(t_start, t_end)),
        ("torques", "Torques", torque_rows()),
        ("estimates", "Parameter estimates", estimate_rows(run.theta_ext_true)),
        ("delays", "Communication delays", delay_rows(run.shaper)),
    ]


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        run = RunData(args.run_dir)
    except RunDataError as err:
        print(f"plot_run: error: {err}", file=sys.stderr)
        return EXIT_RUNTIME
    out_dir = args.out or os.path.join(args.run_dir, "plots")
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as err:
        print(f"plot_run: error: cannot create output directory {out_dir}: {err.strerror}", file=sys.stderr)
        return EXIT_RUNTIME
    run_name = os.path.basename(os.path.normpath(os.path.abspath(args.run_dir)))
    written = []
    for stem, title, rows in figures(run):
        path = os.path.join(out_dir, f"{stem}.{args.format}")
        if render_figure(run, rows, f"{title} — run {run_name} ({run.layout()})", path):
            written.append(path)
        else:
            warn(f"{stem}.{args.format} not written: none of its columns are present")
    if run.missing:
        warn(f"absent telemetry column(s), their traces were skipped: {', '.join(sorted(run.missing))}")
    if not written:
        print(f"plot_run: error: {args.run_dir}: telemetry has no plottable column", file=sys.stderr)
        return EXIT_RUNTIME
    for path in written:
        print(f"plot_run: wrote {path}")
    return EXIT_OK
