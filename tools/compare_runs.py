#!/usr/bin/python3
"""The differences between two run folders (teleop_sim --out, or a merged node run): per telemetry column
the largest absolute and relative difference, and whether the summaries' events match.

  compare_runs.py RUN_A RUN_B [--all]

Reads RUN/telemetry.csv and RUN/summary.json of both. Prints one row per telemetry column (only the columns
that differ, or every column with --all): max |a - b| and max |a - b| / max(|a|, |b|) over the rows (0 where
both are 0; a NaN where the other run has a number counts as an infinite difference), then the events: the
exit code teleop_sim returns for the summary (3 when diverged or faulted, else 0), diverged / faulted / fault /
divergence and each side's safety record (safe mode, transitions, faults, fault log, saturation, stream state).
Exit codes: 0 the events match (the telemetry may differ in value: the table says by how much); 1 bad command
line or a run folder without a readable telemetry.csv / summary.json (named); 2 the events differ, or the
telemetry has other columns or another row count.
"""

import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import teleop_cli  # noqa: E402

PROG = "compare_runs.py"
EVENT_KEYS = ("diverged", "divergence", "faulted", "fault")


def read_run(run):
    """(columns, rows as a float array [rows x columns], summary dict) of a run folder; a usage error if unreadable."""
    if not os.path.isdir(run):
        teleop_cli.fail(PROG, teleop_cli.EXIT_USAGE, f"{run}: not a run folder")
    csv_path, summary_path = os.path.join(run, "telemetry.csv"), os.path.join(run, "summary.json")
    try:
        with open(csv_path) as f:
            header = f.readline().strip()
            if not header:
                raise ValueError("no header line")
            columns = header.split(",")
            data = np.loadtxt(f, delimiter=",", ndmin=2)
        if data.size and data.shape[1] != len(columns):
            raise ValueError(f"{data.shape[1]} values per row, {len(columns)} columns in the header")
        data = data.reshape(-1, len(columns))
    except (OSError, ValueError) as e:
        teleop_cli.fail(PROG, teleop_cli.EXIT_USAGE, f"{csv_path}: {e}")
    try:
        with open(summary_path) as f:
            summary = json.load(f)
        if not isinstance(summary, dict):
            raise ValueError("not a JSON object")
    except (OSError, ValueError) as e:
        teleop_cli.fail(PROG, teleop_cli.EXIT_USAGE, f"{summary_path}: {e}")
    return columns, data, summary


def column_differences(a, b):
    """(max absolute, max relative) difference of two equally long columns; NaN against a number is inf."""
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    if np.any(nan_a != nan_b):
        return math.inf, math.inf
    both = ~nan_a
    a, b = a[both], b[both]
    if a.size == 0:
        return 0.0, 0.0
    same = a == b  # also equal infinities, whose difference would be NaN
    diff = np.where(same, 0.0, np.abs(a - b))
    scale = np.maximum(np.abs(a), np.abs(b))
    rel = np.where(same, 0.0, diff / np.where(scale > 0.0, scale, 1.0))
    return float(np.max(diff)), float(np.max(rel))


def exit_code(summary):
    """The exit code teleop_sim returns for this summary (sim/teleop_sim_main.cpp)."""
    return teleop_cli.EXIT_FAULT if summary.get("diverged") or summary.get("faulted") else teleop_cli.EXIT_OK


def events(summary):
    """The summary's events: exit code, divergence and faults, each side's safety record."""
    ev = {"exit_code": exit_code(summary)}
    for key in EVENT_KEYS:
        ev[key] = summary.get(key)
    for side, record in sorted((summary.get("safety") or {}).items()):
        for key, value in sorted(record.items()):
            if key != "tau_max":  # a limit from the config, not an event
                ev[f"safety.{side}.{key}"] = value
    return ev


def compare(run_a, run_b, show_all=False, out=sys.stdout):
    """Prints the table; returns the exit code (0 events match, 2 they or the telemetry's shape differ)."""
    cols_a, data_a, sum_a = read_run(run_a)
    cols_b, data_b, sum_b = read_run(run_b)
    status = teleop_cli.EXIT_OK
    if cols_a != cols_b:
        only_a = [c for c in cols_a if c not in cols_b]
        only_b = [c for c in cols_b if c not in cols_a]
        out.write(f"telemetry columns differ: only in A {only_a}, only in B {only_b}"
                  f"{' (same names, another order)' if not only_a and not only_b else ''}\n")
        status = 2
    elif data_a.shape[0] != data_b.shape[0]:
        out.write(f"telemetry rows differ: A {data_a.shape[0]}, B {data_b.shape[0]}\n")
        status = 2
    else:
        rows = []
        for i, name in enumerate(cols_a):
            abs_d, rel_d = column_differences(data_a[:, i], data_b[:, i])
            if show_all or abs_d > 0.0:
                rows.append((name, abs_d, rel_d))
        n_diff = sum(1 for r in rows if r[1] > 0.0)
        out.write(f"telemetry: {data_a.shape[0]} rows, {len(cols_a)} columns, {n_diff} differ\n")
        if rows:
            width = max(len("column"), max(len(r[0]) for r in rows))
            out.write(f"  {'column':<{width}}  {'max abs diff':>12}  {'max rel diff':>12}\n")
            for name, abs_d, rel_d in rows:
                out.write(f"  {name:<{width}}  {abs_d:12.3e}  {rel_d:12.3e}\n")
        worst_abs = max((r[1] for r in rows), default=0.0)
        worst_rel = max((r[2] for r in rows), default=0.0)
        out.write(f"  largest over all columns: abs {worst_abs:.3e}  rel {worst_rel:.3e}\n")
    ev_a, ev_b = events(sum_a), events(sum_b)
    differing = [k for k in sorted(set(ev_a) | set(ev_b)) if ev_a.get(k) != ev_b.get(k)]
    if differing:
        out.write("events differ:\n")
        for k in differing:
            out.write(f"  {k}: A {json.dumps(ev_a.get(k))}  B {json.dumps(ev_b.get(k))}\n")
        status = 2
    else:
        out.write(f"events: same (exit code {ev_a['exit_code']}, {len(ev_a)} entries compared)\n")
    return status


def main(argv):
    parser = teleop_cli.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("run_a", metavar="RUN_A", help="run folder with telemetry.csv and summary.json")
    parser.add_argument("run_b", metavar="RUN_B", help="the run folder to compare with")
    parser.add_argument("--all", action="store_true", help="print every column, also those that are identical")
    args = parser.parse_args(argv)
    return compare(args.run_a, args.run_b, args.all)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
