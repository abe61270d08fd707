"""Command line: teleop_study STUDY --out DIR [--jobs N] [--duration S] [--quick] [--sim PATH]."""

import json
import os
import shlex
import sys
import time

from teleop_cli import EXIT_OK, EXIT_RUNTIME, ArgumentParser

from . import studies
from .evaluate import evaluate
from .figures import study_figures
from .runner import Capabilities, SimNotFound, find_sim, run_all
from .tables import load_thesis_values, write_metrics_csv, write_table_md
from .traces import record_ch6_traces

PROG = "teleop_study"


def positive_int(text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise ValueError(f"--jobs must be a whole number >= 1, got {text!r}")
    return value


def parse_args(argv):
    parser = ArgumentParser(
        prog=PROG,
        description="Run one study of the thesis's evaluation (teleop_sim runs in parallel) and write "
                    "DIR/<study>/{<run folders>, metrics.csv, table.md, figures/}.")
    parser.add_argument("study", choices=studies.STUDIES + ("all",), help="the study (all: every one)")
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument("--jobs", default=str(os.cpu_count() or 1), metavar="N",
                        help="parallel runs (default: the core count)")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="every run lasts S seconds (final window S/3 at most); not with --quick")
    parser.add_argument("--quick", action="store_true", help="short runs (CI smoke test): 3-10 s each; not with --duration")
    parser.add_argument("--sim", metavar="PATH", help="teleop_sim binary (default: $TELEOP_SIM, then build/sim/teleop_sim)")
    parser.add_argument("--no-figures", action="store_true", help="tables and metrics only")
    args = parser.parse_args(argv)
    try:
        args.jobs = positive_int(args.jobs)
    except ValueError as err:
        parser.error(str(err))
    if args.duration is not None and not 0.1 <= args.duration <= 86400:
        parser.error(f"--duration must be in [0.1, 86400] s, got {args.duration:g}")
    if args.quick and args.duration is not None:
        # studies.Durations: --duration S replaces every run's length, --quick's short ones too.
        parser.error(f"--quick and --duration {args.duration:g} cannot be combined: --duration sets every run "
                     "to S seconds, --quick to the short per-study lengths (3-10 s); give one of them")
    return args


def settings_of(study, study_dir, durations):
    if study == "ch4":
        return studies.ch4(durations)
    if study == "ch5.1":
        return studies.ch5_1(durations)
    if study == "ch5.2":
        return studies.ch5_2(durations)
    if study == "ch5.3":
        return studies.ch5_3(durations)
    if study == "ch6":
        duration, _ = durations.of("ch6")
        return studies.ch6(durations, record_ch6_traces(os.path.join(study_dir, "traces"), duration))
    if study == "rate":
        return studies.rate(durations)
    if study == "command_path":
        return studies.command_path(durations)
    return studies.contact(durations)


def run_study(study, args, sim, caps, thesis_values, command):
    study_dir = os.path.join(args.out, study)
    os.makedirs(study_dir, exist_ok=True)
    t0 = time.monotonic()
    settings = settings_of(study, study_dir, studies.Durations(args.quick, args.duration))
    for s in settings:
        s.available = caps.available(s.variant)
    codes = run_all(sim, settings, study_dir, args.jobs, caps.key_known, f"{PROG} {study}")
    rows = [(s, evaluate(s, os.path.join(study_dir, s.name), codes.get(s.name))) for s in settings]
    write_metrics_csv(os.path.join(study_dir, "metrics.csv"), rows)
    write_table_md(os.path.join(study_dir, "table.md"), study, rows, thesis_values, command)
    figures = [] if args.no_figures else study_figures(study, study_dir, settings, codes,
                                                       os.path.join(study_dir, "figures"))
    wall = time.monotonic() - t0
    with open(os.path.join(study_dir, "study.json"), "w", encoding="utf-8") as handle:
        json.dump({"study": study, "command": command, "wall_s": wall, "runs": len(codes), "jobs": args.jobs,
                   "quick": args.quick, "duration": args.duration, "sim": sim,
                   "controllers": {c: caps.available(c) for c in studies.VARIANTS},
                   "unavailable_reason": caps.messages,
                   "figures": [os.path.relpath(f, study_dir) for f in figures]}, handle, indent=2)
    bad = {n: c for n, c in codes.items() if c not in (0, 3)}
    print(f"{PROG}: {study}: {len(codes)} runs in {wall:.1f} s -> {study_dir}/table.md")
    for name, code in sorted(bad.items()):
        print(f"{PROG}: error: {study}/{name}: teleop_sim exit {code} (see {study_dir}/{name}/sim.log)",
              file=sys.stderr)
    return not bad


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    try:
        sim = find_sim(args.sim)
    except SimNotFound as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return EXIT_RUNTIME
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as err:
        print(f"{PROG}: error: cannot create {args.out}: {err.strerror}", file=sys.stderr)
        return EXIT_RUNTIME
    caps = Capabilities(sim).probe(studies.VARIANTS)
    if not caps.available("arc"):  # the thesis scheme always exists: the simulator itself is broken
        print(f"{PROG}: error: {sim} does not run the thesis scheme (arc): {caps.messages.get('arc')}", file=sys.stderr)
        return EXIT_RUNTIME
    for ctrl, why in caps.messages.items():
        print(f"{PROG}: {ctrl} not available in this build ({why}); its rows say so",
              file=sys.stderr)
    command = " ".join(["tools/teleop_study"] + [shlex.quote(a) for a in argv])
    thesis_values = load_thesis_values()
    ok = True
    for study in (studies.STUDIES if args.study == "all" else (args.study,)):
        ok = run_study(study, args, sim, caps, thesis_values, command) and ok
    return EXIT_OK if ok else EXIT_RUNTIME
