"""The table of bench/rates.sh: one row per (priority, rate) from bare_loop's --json and the run's merged summary.json.

Usage: rates_table.py BARE_JSON SUMMARY_JSON [BARE_JSON SUMMARY_JSON ...]
Late ticks are ticks started more than one period after their deadline, the same definition in the
bare loop (late_ticks) and the nodes (timing.late_wakeups); "x bare" is the node's late fraction over
the bare loop's (target <= 1.5). Period error is |period - 1/rate| (period_error_us) in both: the
same FixedRateLoop statistics. The shaper's release error is release - due; "late" counts releases
more than one period after due; ovf the samples dropped for want of room. "rx %" is the share of
the samples the nodes wrote that the shaper received (counts_check; the worse direction), "rcvbuf"
the host's UDP RcvbufErrors during the run (udp_counters.json, written by rates.sh beside the summary).
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from teleop_cli import EXIT_RUNTIME, EXIT_USAGE, fail  # noqa: E402


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail("rates_table.py", EXIT_RUNTIME, f"cannot read {path}: {e}")


def pct(n, ticks):
    return 100.0 * n / ticks if ticks else math.nan


def ratio(node_frac, bare_frac):
    if bare_frac == 0:
        return "inf" if node_frac > 0 else "1.0"
    return f"{node_frac / bare_frac:.2f}"


def shaper_cpu(sh):
    p = sh.get("process") or {}
    wall = p.get("wall_s") or 0.0
    return 100.0 * (p.get("cpu_user_s", 0.0) + p.get("cpu_system_s", 0.0)) / wall if wall else math.nan


# (header, width) per column; the two header lines are the same cells as the rows.
COLUMNS = [("prio", 4), ("rate Hz", 7), ("bare err p50", 12), ("p99 us", 7), ("late", 6), ("%", 6),
           ("master err p50", 14), ("p99 us", 7), ("late", 6), ("%", 6), ("x bare", 6), ("cpu %", 6),
           ("slave err p50", 13), ("p99 us", 7), ("late", 6), ("%", 6), ("x bare", 6), ("cpu %", 6),
           ("shaper cpu %", 12), ("fwd rel p50", 11), ("p99 us", 7), ("late %", 6), ("bwd rel p50", 11), ("p99 us", 7),
           ("late %", 6), ("ovf", 6), ("rx %", 6), ("rcvbuf", 7), ("counts", 6)]
X_BARE = [i for i, (h, _) in enumerate(COLUMNS) if h == "x bare"]  # the master's and the slave's ratio
RATE = 1


def node_error(t):
    """The node's period error block; older summaries held only the period (then: period - 1/rate)."""
    if "period_error_us" in t:
        return t["period_error_us"]["median"], t["period_error_us"]["p99"]
    nominal = 1e6 / t["rate_hz"]
    return abs(t["period_us"]["median"] - nominal), abs(t["period_us"]["p99"] - nominal)


def received_percent(m):
    """The share of the samples the nodes wrote that reached the shaper, the worse direction."""
    shares = []
    for d in ("fwd", "bwd"):
        c = m["counts_check"][d]
        shares.append(100.0 * c["received_by_shaper"] / c["sent"] if c.get("sent") else math.nan)
    return min(shares)


def rcvbuf_errors(summary_path):
    """The host's UDP RcvbufErrors during the run (bench/rates.sh's udp_counters.json beside the
    summary; '-' when absent)."""
    path = os.path.join(os.path.dirname(summary_path), "udp_counters.json")
    if not os.path.exists(path):
        return "-"
    return f"{load(path)['rcvbuf_errors']}"


def row(bare, m, summary_path):
    rate = m["rate_hz"]
    if abs(bare["rate_hz"] - rate) > 1e-9:
        fail("rates_table.py", EXIT_USAGE, f"bare loop at {bare['rate_hz']} Hz paired with a run at {rate} Hz")
    b_frac = bare["late_fraction"]
    cells = [f"{bare.get('rt_priority', 0)}", f"{rate:.0f}", f"{bare['period_error_us']['median']:.0f}",
             f"{bare['period_error_us']['p99']:.0f}", f"{bare['late_ticks']}", f"{100 * b_frac:.2f}"]
    for side in ("master", "slave"):
        t = m[side]["timing"]
        frac = t["late_wakeups"] / t["ticks"] if t["ticks"] else math.nan
        p50, p99 = node_error(t)
        cells += [f"{p50:.0f}", f"{p99:.0f}", f"{t['late_wakeups']}", f"{100 * frac:.2f}", ratio(frac, b_frac),
                  f"{t['cpu_percent']:.1f}"]
    sh = m["shaper"]
    cells.append(f"{shaper_cpu(sh):.1f}")
    overflow = 0
    for d in ("fwd", "bwd"):
        r = sh[d]["release_error_us"]
        late = 100.0 * r["late"] / r["count"] if r.get("count") and "late" in r else math.nan
        cells += [f"{r['median']:.0f}", f"{r['p99']:.0f}", f"{late:.2f}"]
        overflow += sh[d].get("overflow", 0)
    cells.append(f"{overflow}")
    cells.append(f"{received_percent(m):.1f}")
    cells.append(rcvbuf_errors(summary_path))
    cells.append("ok" if m["counts_check"]["ok"] and m["all_exited_ok"] else "FAIL")
    return cells


def line(cells):
    return " ".join(c.rjust(w) for c, (_, w) in zip(cells, COLUMNS))


def main(argv):
    if len(argv) < 2 or len(argv) % 2:
        fail("rates_table.py", EXIT_USAGE, "expected pairs BARE_JSON SUMMARY_JSON")
    print("prio: SCHED_FIFO priority (0: normal); err: period error |period - 1/rate| (bare loop, master, slave); "
          "late: ticks started > 1 period late; x bare: late fraction / the bare loop's (target <= 1.5); "
          "rel: the shaper's release error (late %: releases > 1 period after due); ovf: shaper overflows; "
          "rx %: the nodes' samples the shaper received (worse direction); rcvbuf: the host's UDP receive-buffer "
          "drops during the run (netstat -su; any process)")
    print(line([h for h, _ in COLUMNS]))
    verdicts = []
    for i in range(0, len(argv), 2):
        cells = row(load(argv[i]), load(argv[i + 1]), argv[i + 1])
        print(line(cells))
        worst = max(math.inf if c == "inf" else float(c) for c in (cells[i] for i in X_BARE))
        verdicts.append(f"{cells[RATE]} Hz prio {cells[0]} {'met' if worst <= 1.5 else 'missed'} ({worst:.2f})")
    print("late ticks <= 1.5x the bare loop's, the worse node: " + ", ".join(verdicts))
    print("(shaper cpu: over its whole process, start wait and grace included)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
