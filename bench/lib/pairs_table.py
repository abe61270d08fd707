"""The table of bench/pairs.sh: one row per pair count from bare_loop's --json and the pairs run's folder.

Usage: pairs_table.py BARE_JSON RUN_DIR [BARE_JSON RUN_DIR ...]
RUN_DIR is a run.sh folder of a pairs list (RUN_DIR/summary.json from tools/pairs_table, each pair's
merged summary beside it). Late ticks are ticks started more than one period after their deadline,
the same definition in the bare loop (late_ticks) and the nodes (timing.late_wakeups); "x bare" is
the worst node's late fraction over the bare loop's. CPU: each node process's (timing.cpu_percent),
each shaper process's over its whole life (start wait and grace included), and the sum of all 3N
processes in % of one CPU. Release error: the worst pair's and direction's p50 and p99. The target
(issue 9): every node <= 0.1 % late ticks and every release error p50 <= 50 us. A host whose own bare
loop is late more often than that cannot hold it with any load, so the table also judges the nodes
against the host ("vs host": every node <= max(0.1 %, 1.5x the bare loop's late ticks), the ratio the
issue sets for the rates, and the same release error bound).
"""
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from teleop_cli import EXIT_USAGE, fail  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rates_table import load, ratio, shaper_cpu  # noqa: E402

LATE_TARGET_PERCENT = 0.1
RELEASE_P50_TARGET_US = 50.0
HOST_RATIO = 1.5  # the rates target: nodes' late ticks at most 1.5x the bare loop's


def measure(bare, run_dir):
    """The row's numbers: {'pairs', 'bare_late', 'late_median', 'late_worst', 'cpu_node', ...}."""
    top = load(os.path.join(run_dir, "summary.json"))
    late, cpu_node, cpu_shaper, p50, p99 = [], [], [], [], []
    ok = 0
    rate = None
    for row in top["pairs"]:
        if not row.get("summary"):
            continue
        s = load(row["summary"])
        rate = s.get("rate_hz", rate)
        ok += 1 if row.get("ok") else 0
        for side in ("master", "slave"):
            t = s[side]["timing"]
            late.append(100.0 * t["late_wakeups"] / t["ticks"] if t["ticks"] else math.nan)
            cpu_node.append(t["cpu_percent"])
        cpu_shaper.append(shaper_cpu(s["shaper"]))
        for d in ("fwd", "bwd"):
            r = s["shaper"][d]["release_error_us"]
            p50.append(r["median"])
            p99.append(r["p99"])
    n = len(top["pairs"])
    if rate is not None and abs(bare["rate_hz"] - rate) > 1e-9:
        fail("pairs_table.py", EXIT_USAGE, f"bare loop at {bare['rate_hz']} Hz paired with a run at {rate} Hz")
    if not late:
        return {"pairs": n, "merged": 0}
    return {"pairs": n, "merged": len(late) // 2, "ok": ok, "bare_late": 100.0 * bare["late_fraction"],
            "bare_stalls": bare.get("stalls_over_10ms"), "late_median": statistics.median(late),
            "late_worst": max(late), "cpu_node": statistics.median(cpu_node), "cpu_shaper": statistics.median(cpu_shaper),
            "cpu_total": sum(cpu_node) + sum(cpu_shaper), "p50_worst": max(p50), "p50_median": statistics.median(p50),
            "p99_worst": max(p99)}


COLUMNS = [("pairs", 5), ("bare late %", 11), ("nodes late % p50", 16), ("worst", 6), ("x bare", 6),
           ("cpu node %", 10), ("shaper %", 8), ("total %", 7), ("rel err p50 med", 15), ("worst us", 8),
           ("p99 worst us", 12), ("pairs ok", 8), ("target", 6), ("vs host", 7)]


def line(cells):
    return " ".join(c.rjust(w) for c, (_, w) in zip(cells, COLUMNS))


def held(m, late_bound=LATE_TARGET_PERCENT):
    """Every pair merged and ok, every node's late ticks <= late_bound %, every release error p50 in bound."""
    return (m.get("merged") == m["pairs"] and m["ok"] == m["pairs"] and m["late_worst"] <= late_bound
            and m["p50_worst"] <= RELEASE_P50_TARGET_US)


def held_vs_host(m):
    """held() with the late-tick bound raised to HOST_RATIO x this host's bare loop where that is above 0.1 %."""
    return held(m, max(LATE_TARGET_PERCENT, HOST_RATIO * m["bare_late"]))


def main(argv):
    if len(argv) < 2 or len(argv) % 2:
        fail("pairs_table.py", EXIT_USAGE, "expected pairs BARE_JSON RUN_DIR")
    print(f"late: ticks started > 1 period late (nodes: median over the 2N nodes, and the worst); x bare: worst / "
          f"the bare loop's; cpu: % of one CPU; target: every node <= {LATE_TARGET_PERCENT} % late and every "
          f"release error p50 <= {RELEASE_P50_TARGET_US:.0f} us")
    print(line([h for h, _ in COLUMNS]))
    largest = largest_host = 0
    for i in range(0, len(argv), 2):
        m = measure(load(argv[i]), argv[i + 1])
        if not m.get("merged"):
            print(f"{m['pairs']:>5} no pair merged")
            continue
        ok, ok_host = held(m), held_vs_host(m)
        if ok:
            largest = max(largest, m["pairs"])
        if ok_host:
            largest_host = max(largest_host, m["pairs"])
        print(line([str(m["pairs"]), f"{m['bare_late']:.2f}", f"{m['late_median']:.2f}", f"{m['late_worst']:.2f}",
                    ratio(m["late_worst"], m["bare_late"]), f"{m['cpu_node']:.1f}", f"{m['cpu_shaper']:.1f}",
                    f"{m['cpu_total']:.0f}", f"{m['p50_median']:.0f}", f"{m['p50_worst']:.0f}",
                    f"{m['p99_worst']:.0f}", f"{m['ok']}/{m['pairs']}", "held" if ok else "missed",
                    "held" if ok_host else "missed"]))
    print(f"largest pair count that held the target: {largest if largest else 'none'}")
    print(f"largest pair count that held it against this host's own jitter (late <= max({LATE_TARGET_PERCENT} %, "
          f"{HOST_RATIO}x the bare loop's)): {largest_host if largest_host else 'none'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
