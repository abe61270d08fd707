#!/usr/bin/python3
"""The 7-joint Panda through the distributed runtime (issue 8; tests/e2e/CMakeLists.txt registers it).

  e2e_panda.py --repo R --build B --out DIR --domain N

launch_scripts/run.sh (channel_shaper, slave_node, master_node with simulated arms) on
config/panda_sine.yaml for 20 s under its random delays of 0-2 s both ways (final window 10 s),
then teleop_sim on the same config and overrides, and checks:
  * every process exited 0, run.sh exited 0, the message counts add up (sent = delivered + lost
    + in flight + released after the receiver closed: nothing lost but what the loss model
    dropped), one sample per tick both ways, both loops ran every tick with no heap allocation and
    no invalid sample (every sample carried n_joints = 7), the shaper released on time (median
    < 1 ms), first ticks < 100 ms apart (e2e_run.check_run);
  * no safe stop: neither side faulted, no safe-mode time, not diverged;
  * e_ps RMS per joint over the final window < A w T_max = 0.05 * (2 pi / 20 s) * 2 s = 0.0314
    rad, the bound tests/sim/test_sim_panda.cpp argues from the design: the slave tracks the
    received q_m(t - T1), at most T_max = 2 s old, and over 2 s the design's motion A sin(w t)
    moves at most A w T_max (teleop_sim on this config: at most 9.0e-3, joint 5). A dead forward
    channel is caught apart: the slave's range in the final window must span >= 75 % of the
    master's target range (a slave holding q_m(0) spans only its ripple);
  * the runtime's e_ps RMS within 25 % + 5e-4 rad of teleop_sim's, per joint: same config, same
    delay seeds; the runtime differs by one-tick arrival quantisation and host stalls, which the
    sgn switching of (3.12)/(3.28) turns into a different ripple, not a different loop (a loop
    that failed is off by the motion, 0.05 rad). Measured at load 9.6 on the 2 vCPUs (half the
    ticks overran): at most 8 % apart (joint 7, 7.1e-3 vs 7.7e-3 rad);
  * the master uses a received theta_ext_hat within 10 % of the slave's final estimate.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import e2e_run  # noqa: E402  (Checker, check_run, add_common_args: the 2-link e2e's checks)

CONFIG = "config/panda_sine.yaml"
DURATION = 20
WINDOW = 10
SETS = [f"run.window_s={WINDOW}"]
JOINTS = 7
A, W, T_MAX = 0.05, 2.0 * math.pi / 20.0, 2.0  # the design's motion and the channel's largest delay
E_PS_BOUND = A * W * T_MAX
REL_TOL, ABS_TOL = 0.25, 5e-4


def load(path):
    with open(path) as f:
        return json.load(f)


def check_no_safe_stop(c, s, label):
    c.check(s.get("diverged") is False, f"{label}: not diverged ({s.get('divergence', '')})")
    c.check(not s.get("faulted") and s.get("fault") is None, f"{label}: no safe stop (fault {s.get('fault')})")


def check_tracking(c, s, label):
    v = s.get("e_ps_rms", [])
    c.check(len(v) == JOINTS and all(e2e_run.finite(x) and x < E_PS_BOUND for x in v),
            f"{label}: e_ps rms {[f'{x:.2e}' for x in v]} < A w T_max = {E_PS_BOUND:.4f} rad per joint")
    qd, qs = s.get("q_d_range", []), s.get("q_s_range", [])
    for j in range(min(len(qd), len(qs))):
        wd, ws = qd[j][1] - qd[j][0], qs[j][1] - qs[j][0]
        c.check(wd > 0.02 and ws >= 0.75 * wd, f"{label}: joint {j + 1} slave range {ws:.4f} rad spans >= 75 % of "
                                               f"the master's target range {wd:.4f} rad")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    e2e_run.add_common_args(ap, domain_default=217)
    args = e2e_run.parse(ap)
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    rt_out, sim_out = os.path.join(out, "runtime"), os.path.join(out, "sim")
    cmd = [os.path.join(args.repo, "launch_scripts", "run.sh"), CONFIG, "--duration", str(DURATION), "--out", rt_out,
           "--build-dir", args.build, "--no-build", "--no-plot"]
    for s in SETS + [f"dds.domain={args.domain}", "dds.topic_prefix=e2e_panda"]:
        cmd += ["--set", s]
    print("$ " + " ".join(cmd), flush=True)
    rc = subprocess.call(cmd, cwd="/")
    c = e2e_run.Checker("panda runtime")
    c.check(rc == 0, f"run.sh exit status {rc} == 0")
    rt = e2e_run.load_summary(c, rt_out)
    if rt is None:
        return c.done()
    e2e_run.check_run(c, rt, DURATION * 1000, {"master", "slave", "shaper"})
    check_no_safe_stop(c, rt, "runtime")
    for side in ("master", "slave"):
        sf = rt.get("safety", {}).get(side, {})
        c.check(sf.get("faulted") is False and sf.get("safe_mode_ticks") == 0,
                f"runtime {side}: no fault, no tick in safe mode ({sf.get('safe_mode_ticks')})")
    check_tracking(c, rt, "runtime")
    rx, est = rt.get("theta_ext_rx_final", []), rt.get("theta_ext_final", [])
    c.check(len(rx) == 3 and all(abs(a - b) <= 0.1 * abs(b) + 0.05 for a, b in zip(rx, est)),
            f"master uses theta_ext_hat {rx} ~ slave's final {est} (10 %)")

    sim = os.path.join(args.build, "sim", "teleop_sim")
    scmd = [sim, "--config", os.path.join(args.repo, CONFIG), "--duration", str(DURATION), "--out", sim_out, "--quiet"]
    for s in SETS:
        scmd += ["--set", s]
    print("$ " + " ".join(scmd), flush=True)
    src = subprocess.call(scmd)
    c.check(src == 0, f"teleop_sim exit status {src} == 0")
    ss = load(os.path.join(sim_out, "summary.json"))
    check_no_safe_stop(c, ss, "teleop_sim")
    check_tracking(c, ss, "teleop_sim")
    a, b = rt.get("e_ps_rms", []), ss.get("e_ps_rms", [])
    c.check(len(a) == len(b) == JOINTS and all(abs(x - y) <= REL_TOL * y + ABS_TOL for x, y in zip(a, b)),
            "runtime e_ps rms within 25 % + 5e-4 rad of teleop_sim's per joint: " +
            ", ".join(f"{x:.2e}/{y:.2e}" for x, y in zip(a, b)))
    for side in ("master", "slave"):
        w = rt[side]["timing"]["work_us"]
        print(f"  {side} work_us median {w['median']} p99 {w['p99']}; late wake-ups "
              f"{rt[side]['timing'].get('late_wakeups')}, overruns {rt[side]['timing'].get('overruns')}")
    return c.done()


if __name__ == "__main__":
    sys.exit(main())
