#!/usr/bin/python3
"""End-to-end checks of the distributed runtime (tests/e2e/CMakeLists.txt registers them).

  e2e_run.py runtime --repo R --build B --out DIR --domain N [--arm external] [--plot]
      launch_scripts/run.sh (real channel_shaper, slave_node, master_node, and fake_arm_driver
      with --arm external) for the E2E config, then checks DIR/summary.json.
  e2e_run.py sim --repo R --build B --out DIR --runtime-dir RDIR
      teleop_sim with the same config; checks its summary against the same bounds and against
      the runtime run in RDIR.
  e2e_run.py badconfig --build B --out DIR
      a node given a bad key exits 1 (exit_codes.hpp) and names the key.
  e2e_run.py interrupt --repo R --build B --out DIR --domain N
      SIGTERM to run.sh mid-run: every process stops, still writes its summary, run.sh merges
      them and exits 130.

The config: config/case1_sine.yaml, 25 s, smooth random delays of 0-0.5 s both ways, final
window 10 s. Bounds (justified from teleop_sim on this config, seeds 1-3: e_pm rms <= 5.4e-4,
e_ps rms <= 4.9e-4 rad per joint; the motion spans ~0.03 rad; theta_ext_hat K ~72 at 25 s):
  * e_pm and e_ps rms over the final window < 2e-3 rad per joint: ~4x the simulator's figures,
    room for one-tick arrival quantisation, while a loop whose tracking failed is off by the
    motion (~1e-2). With simulated arms the plant advances in lockstep with the loop, so host
    stalls cannot disturb it (the runtime reproduces the simulator to 4 digits here).
  * With external arms (fake_arm_driver, a separate process) the plant no longer waits for the
    loop: when the round trip command -> state misses its 0.9 ms the plant gets a one-tick
    actuation delay, which the sgn switching of (3.12)/(3.28) turns into a larger ripple and a
    faster drift of the unprojected arm-parameter estimates (digest 10; the simulator's own
    theta_s_hat_3 reaches 5 by 120 s). Measured without real-time scheduling: ~2 % of ticks
    missed, e_pm joint 2 95th percentile of |e| 1.7e-3, and one run under CPU contention from
    other jobs went unstable at 22 s. With SCHED_FIFO (run.sh --rt-priority 40: loops, publisher
    threads, drivers, Cyclone's receive thread) 0.7 % missed and e_pm rms 5.9e-4 (simulated
    arms: 5.3e-4). So this test runs with --rt-priority 40 (we run as root here; without the
    privilege the processes warn and run normally) and the external bounds are rms < 5e-3 and
    95th percentile of |e| in the final window (telemetry.csv) < 5e-3 rad: robust to a few
    stalls, still 2x below the motion amplitude (0.015 rad) and far below a failed loop, whose
    other symptoms (no tracking of the master, no estimate back) the checks below catch.
  * e_ps alone cannot see a dead forward channel (the slave then tracks q_m(0) = 0 perfectly),
    so the slave's position range in the final window must span the master's target range
    (within 25 %), and the master must use a received theta_ext_hat within 10 % of the
    slave's final one, with K_hat moved away from theta0 (50) by more than 10.
  * effective forward/backward delay within 20 ms + 10 % of the requested mean (smooth delays
    keep the order, so the sample in use is about as old as the requested delay).
  * every process exited 0, not diverged, message counts add up, shaper release-error median
    < 1 ms both ways (a median: robust to the VM's stalls), start skew < 100 ms, real-time
    factor within 5 % of 1.
"""

import argparse
import glob
import json
import math
import os
import shutil
import subprocess
import sys

CONFIG = "config/case1_sine.yaml"
# External arms: the boundary layer sat(delta/phi) instead of sgn (digest 10), the mitigation the
# README recommends for real arms, whose actuation is not in lockstep with the loop either. With
# sgn, 1 run in 3 failed the bounds here when a stall delayed commands (ripple and drift grow).
# The arm drivers' deadline (safety.driver_deadline_periods, 20 = 20 ms) is raised to 500 ms here:
# this test checks tracking through the external-arm path, and this shared 2-vCPU VM stalls all
# processes for ~100 ms about once per 25 s run under load (measured 101-106 ms, twice in a row),
# which at 20 periods correctly puts the drivers into their safe action (the run then ends, as a
# real arm would stop). The deadline itself is tested by e2e_driver_deadline.
EXTERNAL_SETS = ["master.boundary_layer=0.05", "slave.boundary_layer=0.05", "safety.driver_deadline_periods=500"]
# Not here: safety.<side>.limit_rate (libfranka's limitRate at 1000 N m/s). With it this run failed
# 1 of 2 times (the master's fault at 3.4 s, 56 / 66 joint-ticks limited; the run that passed
# limited 1-2): the bound adds lag to a loop whose actuation a host stall already delays.
DURATION = "25"
SETS = [
    "channel.forward.process=smooth", "channel.forward.max_s=0.5",
    "channel.backward.process=smooth", "channel.backward.max_s=0.5",
    "run.window_s=10",
]
RMS_BOUND = 2e-3
RMS_BOUND_EXTERNAL = 5e-3
P95_BOUND_EXTERNAL = 5e-3


class Checker:
    def __init__(self, label):
        self.label = label
        self.failures = []

    def check(self, ok, what):
        print(f"  [{'ok' if ok else 'FAIL'}] {self.label}: {what}")
        if not ok:
            self.failures.append(what)
        return ok

    def done(self):
        if self.failures:
            print(f"{self.label}: {len(self.failures)} check(s) failed", file=sys.stderr)
            return 1
        print(f"{self.label}: all checks passed")
        return 0


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


def joint_abs_columns(csv_path, prefix, t_from=-math.inf):
    """[|prefix_1|, |prefix_2|] over the rows of telemetry.csv with t >= t_from."""
    import csv
    cols = [[], []]
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            if float(row["t"]) >= t_from:
                for j in range(2):
                    cols[j].append(abs(float(row[f"{prefix}_{j + 1}"])))
    return cols


def window_p95(csv_path, prefix, t_from):
    """95th percentile of |prefix_j| per joint over rows with t >= t_from (telemetry.csv)."""
    out = []
    for v in joint_abs_columns(csv_path, prefix, t_from):
        v.sort()
        out.append(v[min(len(v) - 1, int(math.ceil(0.95 * len(v))) - 1)] if v else float("nan"))
    return out


def check_interaction_peaks(c, s, out):
    """The interaction torque's bound (safety.<side>.tau_interaction_max) sees what the arm measured:
    its peak over every tick (tau_interaction_seen_max) is at least that of the telemetry's rows (a
    subset of the ticks, 9 digits), within 10 % of it (a smooth signal sampled at 100 Hz), and below
    the bound (no safe stop here)."""
    for side, name in (("master", "tau_hum"), ("slave", "tau_ext")):
        lim = s.get("safety", {}).get(side) or {}
        seen, bound = lim.get("tau_interaction_seen_max", []), lim.get("tau_interaction_max", [])
        rows = [max(v, default=0.0) for v in joint_abs_columns(os.path.join(out, side, "telemetry.csv"), name)]
        c.check(len(seen) == len(bound) == 2 and all(
            finite(x) and r <= x * (1 + 1e-8) and x <= 1.1 * r + 1e-6 and x < b for x, r, b in zip(seen, rows, bound)),
            f"{side}: peak |{name}| over the ticks {seen} N m matches the telemetry's {rows} and is below {bound}")


def check_convergence(c, s, rms_bound=RMS_BOUND):
    """Bounds every run of this config must meet (simulator or runtime)."""
    c.check(s.get("diverged") is False, f"not diverged ({s.get('divergence', '')})")
    for key in ("e_pm_rms", "e_ps_rms"):
        v = s.get(key, [])
        c.check(len(v) == 2 and all(finite(x) and x < rms_bound for x in v), f"{key} {v} < {rms_bound} rad per joint")
    qd, qs = s.get("q_d_range"), s.get("q_s_range")
    for j in range(2):
        wd, ws = qd[j][1] - qd[j][0], qs[j][1] - qs[j][0]
        c.check(wd > 0.005 and abs(ws - wd) < 0.25 * wd,
                f"joint {j + 1}: slave range {ws:.4f} rad spans the master's target range {wd:.4f} rad (25 %)")
    rx, est = s.get("theta_ext_rx_final"), s.get("theta_ext_final")
    c.check(all(finite(x) for x in rx + est) and all(abs(a - b) <= 0.1 * abs(b) + 0.05 for a, b in zip(rx, est)),
            f"master uses theta_ext_hat {rx} ~ slave's final {est} (10 %)")
    c.check(est[1] > 60.0, f"K_hat moved from theta0 50 towards 100 (final {est[1]:.1f})")
    for d in ("delay_fwd", "delay_bwd"):
        req, eff = s[d].get("requested_mean_s"), s[d].get("effective_mean_s")
        c.check(finite(req) and finite(eff) and abs(eff - req) <= 0.02 + 0.1 * req,
                f"{d}: effective mean {eff} ~ requested mean {req}")


def load_summary(c, out):
    """OUT/summary.json, or None (a failed check) when it was not written."""
    path = os.path.join(out, "summary.json")
    c.check(os.path.isfile(path), f"{path} written")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return json.load(f)


def check_run(c, s, ticks, expected_codes):
    """What every distributed run's merged summary must show, whatever its config: each process
    exited 0, the message counts add up with one sample sent per tick, the shaper released on time
    (median < 1 ms), both loops ran all ticks without a heap allocation or an invalid sample, and
    the nodes' first ticks were < 100 ms apart."""
    codes = s.get("exit_codes", {})
    c.check(set(codes) == expected_codes and s.get("all_exited_ok") is True, f"every process exited 0: {codes}")
    cc = s.get("counts_check", {})
    c.check(cc.get("ok") is True, "message counts add up: " +
            ", ".join(f"{d}: sent {cc[d]['sent']} = delivered {cc[d]['delivered']} + lost {cc[d]['lost']} + "
                      f"in flight {cc[d]['in_flight_at_end']} + after close {cc[d]['released_after_receiver_closed']}"
                      for d in ("fwd", "bwd") if d in cc))
    for d in ("fwd", "bwd"):
        sent = cc.get(d, {}).get("sent", 0)
        c.check(sent == ticks, f"{d}: the sender published one sample per tick ({sent} of {ticks})")
        med = s["shaper"][d]["release_error_us"]["median"]
        c.check(finite(med) and med < 1000.0, f"shaper {d} release error median {med} us < 1 ms")
    for side in ("master", "slave"):
        p = s[side]
        c.check(p.get("stopped_by") == "completed" and p.get("steps") == ticks, f"{side} ran all {ticks} ticks")
        c.check(p["timing"].get("loop_heap_allocations") == 0 and p["timing"].get("alloc_counter_active") is True,
                f"{side} loop made no heap allocation (counted)")
        c.check(p["messages"].get("dropped_invalid") == 0, f"{side}: no invalid sample")
    c.check(finite(s.get("start_skew_us")) and s["start_skew_us"] < 1e5, f"start skew {s.get('start_skew_us')} us")


def run_runtime(args):
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    cmd = [os.path.join(args.repo, "launch_scripts", "run.sh"), CONFIG, "--duration", DURATION, "--out", out,
           "--build-dir", args.build, "--no-build", "--arm", args.arm]
    if not args.plot:
        cmd.append("--no-plot")
    sets = SETS + [f"dds.domain={args.domain}", f"dds.topic_prefix=e2e_{args.arm}"]
    if args.arm == "external":
        cmd += ["--rt-priority", "40"]
        sets += EXTERNAL_SETS
    for s in sets:
        cmd += ["--set", s]
    print("$ " + " ".join(cmd), flush=True)
    rc = subprocess.call(cmd, cwd="/")  # run.sh must work from any directory
    c = Checker(f"runtime ({args.arm} arms)")
    c.check(rc == 0, f"run.sh exit status {rc} == 0")
    s = load_summary(c, out)
    if s is None:
        return c.done()
    external = args.arm == "external"
    check_convergence(c, s, RMS_BOUND_EXTERNAL if external else RMS_BOUND)
    if external:
        t_from = s["duration_s"] - s["window_s"]
        for side, prefix in (("master", "e_pm"), ("slave", "e_ps")):
            p95 = window_p95(os.path.join(out, side, "telemetry.csv"), prefix, t_from)
            c.check(all(finite(x) and x < P95_BOUND_EXTERNAL for x in p95),
                    f"{prefix} 95th percentile of |e| in the final window {p95} < {P95_BOUND_EXTERNAL} rad")
    expected = {"master", "slave", "shaper"} | ({"arm_master", "arm_slave"} if args.arm == "external" else set())
    check_run(c, s, 25000, expected)
    if args.arm == "external":
        for side in ("master", "slave"):
            link = s[side].get("arm_link", {})
            c.check(link.get("states_received", 0) >= 25000 and link.get("ticks_without_state") == 0,
                    f"{side} got the external arm's state at every tick ({link.get('states_received')} states)")
            c.check(link.get("states_invalid") == 0,  # incl. the position jump bound (2 qdot_max |dt| + margin)
                    f"{side}: no arm state refused ({link.get('states_invalid_by_kind')})")
            # The arm saw no larger step than the node says it wrote: the driver's own measurement
            # (commands.step_max, between commands of consecutive ticks) against the node's
            # tau_rate_seen_max (N m/s) times dt.
            lim = s.get("safety", {}).get(side) or {}
            wrote = [r / s["rate_hz"] for r in lim.get("tau_rate_seen_max", [])]
            with open(os.path.join(out, "arm_" + side, "summary.json")) as f:
                cmds = json.load(f)["commands"]
            saw = cmds.get("step_max", [])
            c.check(len(wrote) == len(saw) > 0 and all(finite(x) and x <= w * (1 + 1e-9) for x, w in zip(saw, wrote)) and
                    cmds.get("consecutive_steps", 0) > 20000,
                    f"{side}: the driver's largest step between consecutive commands {saw} N m <= the node's "
                    f"{wrote} ({cmds.get('consecutive_steps')} steps seen)")
    check_interaction_peaks(c, s, out)
    fades = (s.get("safety", {}).get("slave") or {}).get("reference_fades") or {}
    c.check(fades.get("after_refusal") == 0 and fades.get("after_gap") == 0,
            f"slave: every q_m taken as it came, none faded in ({fades})")
    rf = s.get("realtime_factor")
    c.check(finite(rf) and abs(rf - 1.0) < 0.05, f"real-time factor {rf} ~ 1")
    if args.plot:
        pngs = glob.glob(os.path.join(out, "plots", "*.png"))
        c.check(len(pngs) > 0, f"figures rendered ({len(pngs)} png in {out}/plots)")
    return c.done()


def run_sim(args):
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    sim = os.path.join(args.build, "sim", "teleop_sim")
    cmd = [sim, "--config", os.path.join(args.repo, CONFIG), "--duration", DURATION, "--out", out, "--quiet"]
    for s in SETS:
        cmd += ["--set", s]
    print("$ " + " ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    c = Checker("teleop_sim vs runtime")
    c.check(rc == 0, f"teleop_sim exit status {rc} == 0")
    with open(os.path.join(out, "summary.json")) as f:
        sim_s = json.load(f)
    check_convergence(c, sim_s)
    rpath = os.path.join(os.path.abspath(args.runtime_dir), "summary.json")
    if not os.path.isfile(rpath):
        c.check(False, f"runtime summary {rpath} exists (the runtime test ran first)")
        return c.done()
    with open(rpath) as f:
        rt = json.load(f)
    check_convergence(c, rt)
    # Same config, same delay-process seeds: the two estimates end up close.
    se, re_ = sim_s["theta_ext_final"], rt["theta_ext_final"]
    c.check(all(abs(a - b) <= 0.1 * abs(b) + 0.05 for a, b in zip(re_, se)),
            f"runtime theta_ext_hat {re_} within 10 % of the simulator's {se}")
    for d in ("delay_fwd", "delay_bwd"):
        a, b = rt[d]["requested_mean_s"], sim_s[d]["requested_mean_s"]
        c.check(abs(a - b) <= 0.1 * b, f"{d}: runtime requested mean {a:.4f} s ~ simulator's {b:.4f} s (same seed)")
    return c.done()


def run_badconfig(args):
    c = Checker("bad config")
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    cases = [
        ("master_node/master_node", "master.K1=oops", "master.K1"),
        ("slave_node/slave_node", "slave.bogus=1", "slave.bogus"),
        ("fake_arm_driver/fake_arm_driver", "run.rate_hz=-5", "run.rate_hz"),
    ]
    import time
    start = str(time.time_ns() + 30_000_000_000)
    for binary, bad, key in cases:
        cmd = [os.path.join(args.build, binary), "--config", os.path.join(args.repo, CONFIG), "--set", bad,
               "--start-at-ns", start]
        cmd += ["--side", "slave"] if "fake_arm" in binary else ["--out", out]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        name = os.path.basename(binary)
        c.check(p.returncode == 1, f"{name} --set {bad}: exit status {p.returncode} == 1 (exit_codes.hpp: config error)")
        c.check(key in p.stderr, f"{name} names the key '{key}' (stderr: {p.stderr.strip()[:200]})")
    return c.done()


def run_interrupt(args):
    import signal
    import time
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    cmd = [os.path.join(args.repo, "launch_scripts", "run.sh"), CONFIG, "--duration", "30", "--out", out,
           "--build-dir", args.build, "--no-build", "--no-plot",
           "--set", f"dds.domain={args.domain}", "--set", "dds.topic_prefix=e2e_interrupt", "--set", "run.window_s=5"]
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.Popen(cmd, cwd="/")
    time.sleep(8.0)  # the run started ~3 s after launch: interrupt ~5 s in
    p.send_signal(signal.SIGTERM)
    rc = p.wait(timeout=60)
    c = Checker("interrupt")
    c.check(rc == 130, f"run.sh exit status {rc} == 130 after SIGTERM")
    for side in ("master", "slave"):
        path = os.path.join(out, side, "summary.json")
        if not os.path.isfile(path):
            c.check(False, f"{side} wrote its summary")
            continue
        with open(path) as f:
            s = json.load(f)
        c.check(s.get("stopped_by") == "SIGTERM", f"{side} stopped by SIGTERM (stopped_by {s.get('stopped_by')})")
        c.check(0 < s.get("steps", 0) < 30000, f"{side} ran part of the run ({s.get('steps')} ticks)")
    path = os.path.join(out, "summary.json")
    if os.path.isfile(path):
        with open(path) as f:
            m = json.load(f)
        c.check(m.get("shaper", {}).get("exit_reason") == "SIGTERM", "the shaper stopped on SIGTERM")
        c.check(m.get("all_exited_ok") is True, f"every process exited 0 after SIGTERM: {m.get('exit_codes')}")
        c.check(m.get("counts_check", {}).get("ok") is True, "message counts add up after the interrupt")
    else:
        c.check(False, "run.sh merged the summaries")
    return c.done()


def add_common_args(ap, domain_default=None):
    """--repo, --build, --out, --domain: the options every e2e script takes."""
    ap.add_argument("--repo", default=os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
    ap.add_argument("--build", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--domain", type=int, default=domain_default, required=domain_default is None)


def parse(ap):
    args = ap.parse_args()
    args.build = os.path.abspath(args.build)
    return args


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=["runtime", "sim", "badconfig", "interrupt"])
    add_common_args(ap, domain_default=211)
    ap.add_argument("--arm", choices=["simulated", "external"], default="simulated")
    ap.add_argument("--plot", action="store_true")
    ap.add_argument("--runtime-dir")
    args = parse(ap)
    return {"runtime": run_runtime, "sim": run_sim, "badconfig": run_badconfig,
            "interrupt": run_interrupt}[args.mode](args)


if __name__ == "__main__":
    sys.exit(main())
