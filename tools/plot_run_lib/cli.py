"""Command line: plot_run RUN_DIR [--out DIR] [--format png] [--figures generic|thesis|all]."""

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
from .thesis_figures import render as render_thesis

FORMATS = ("png", "pdf", "svg")
FIGURE_SETS = ("generic", "thesis", "all")


def parse_args(argv):
    parser = ArgumentParser(
        prog="plot_run",
        description="Plot the telemetry of one teleoperation run: RUN_DIR/telemetry.csv (simulator) or "
                    "RUN_DIR/{master,slave}/telemetry.csv (distributed), plus RUN_DIR/shaper/delays.csv "
                    "and RUN_DIR/summary.json when present.")
    parser.add_argument("run_dir", metavar="RUN_DIR", help="directory of the run")
    parser.add_argument("--out", metavar="DIR", help="output directory (default: RUN_DIR/plots)")
    parser.add_argument("--format", choices=FORMATS, default="png", help="image format (default: png)")
    parser.add_argument("--figures", choices=FIGURE_SETS, default="generic",
                        help="generic: five overview figures (positions, tracking_errors, torques, estimates, "
                             "delays); thesis: one file per figure of the thesis's set (§4.5, Figures 4.1, "
                             "4.3-4.16, named fig4_NN_<content>) plus figx_<content> for qdot, tau_fb and "
                             "channel energy when logged; all: both (default: generic)")
    return parser.parse_args(argv)


def figures(run):
    """(file stem, title, rows) of every figure."""
    t_start, t_end = run.time_span()
    joints = run.joint_indices()
    return [
        ("positions", "Joint positions", position_rows(joints)),
        ("tracking_errors", "Tracking errors",
         error_rows(t_start, t_end, run.config_value("run.window_s"), joints)),
        ("torques", "Torques", torque_rows(joints)),
        ("estimates", "Parameter estimates", estimate_rows(run.theta_ext_true)),
        ("delays", "Communication delays", delay_rows(run.shaper)),
    ]


def render_generic(run, out_dir, fmt):
    """The five overview figures; returns the written paths."""
    written = []
    for stem, title, rows in figures(run):
        path = os.path.join(out_dir, f"{stem}.{fmt}")
        if render_figure(run, rows, f"{title} — run {run.name()} ({run.layout()})", path):
            written.append(path)
        else:
            warn(f"{stem}.{fmt} not written: none of its columns are present")
    return written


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
    written = []
    if args.figures in ("generic", "all"):
        written += render_generic(run, out_dir, args.format)
    if args.figures in ("thesis", "all"):
        written += render_thesis(run, out_dir, args.format)
    if run.missing:
        warn(f"absent telemetry column(s), their traces were skipped: {', '.join(sorted(run.missing))}")
    if not written:
        print(f"plot_run: error: {args.run_dir}: telemetry has no plottable column", file=sys.stderr)
        return EXIT_RUNTIME
    for path in written:
        print(f"plot_run: wrote {path}")
    return EXIT_OK
