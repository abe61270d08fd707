#!/usr/bin/python3
"""Faults of the distributed runtime (issue 6 §2, §4): the end of a stream and the loss of a peer.

  e2e_faults.py SCENARIO --repo R --build B --out DIR --domain N

Starts channel_shaper, slave_node and master_node (simulated arms) itself, as run.sh does (a
common start ~3 s ahead, config/cyclonedds/loopback.xml: 1 s participant lease), injects the
fault at a fixed experiment time and checks the summaries the survivors write:

  master_kill     forward delay constant 2 s. kill -9 of master_node at t = 5 s. The slave plays out
                  the samples in flight and enters "ended" only when the end marker the shaper
                  synthesises (lease expiry, ~1 s) is released behind them: the marker's due is the
                  latest due of the samples held (kill + 2 s), no earlier than the detection
                  (kill + ~1 s), so the entry is at kill + max(delay, lease) = kill + 2 s (+0.6 s
                  margin for the lease jitter and the VM's stalls), and not before the last sample
                  was delivered (every sample the shaper released reached the slave).
  shaper_restart  delays constant 0.1 s. kill -9 of channel_shaper at t = 5 s: both nodes enter
                  "channel_lost" within the lease + 0.6 s; a new shaper started with --join at
                  t = 7 s: both nodes are "live" again within 4 s of it (discovery), and the slave
                  tracks again: e_ps rms over the final 5 s < 2e-3 rad (e2e_run.py's bound).
  slave_restart   delays constant 0.1 s. kill -9 of slave_node at t = 5 s and a new one with --join at
                  t = 7 s: the master sees the slave's estimate stream end (a synthesised marker, lease
                  + 0.1 s + 0.6 s margin) and live again within 4 s of the restart; the new slave says
                  it joined at t ~ 7 s (+ discovery, < 4 s), held where its arm was until a q_m
                  arrived (safe_hold, then normal within 4 s), runs the remaining ticks and tracks:
                  e_ps rms over the final 5 s < 2e-3 rad.
  master_restart  delays constant 0.1 s. kill -9 of master_node at t = 5 s and a new one with --join at
                  t = 7 s: the slave sees the q_m stream end (the shaper's synthesised marker, lease
                  + 0.1 s + 0.6 s margin), holds, and is live again within 4 s of the restart; the new
                  master joined at t ~ 7 s (+ discovery, < 4 s), started its target where its arm was
                  (logged), runs the remaining ticks with no fault, and the slave tracks again: e_ps
                  rms over the final 5 s < 2e-3 rad.
  shaper_stop     delays constant 0.1 s. SIGSTOP of channel_shaper at t = 5 s for 3 s (lease 1 s):
                  both nodes enter "channel_lost" within lease + 0.6 s of the stop, and "live"
                  within 4 s of the SIGCONT (Cyclone rediscovers the stopped participant).
                  Measured (Cyclone 0.10.2, loopback, lease 1 s): the nodes drop the stopped shaper at
                  stop + 1.00 s (lease expiry fires: "channel_lost" at t = 6.00 s); after SIGCONT the
                  shaper itself first expires the nodes' proxies (it heard nothing for 3 s: both raw
                  writers "lost" at cont + 5 ms, end markers synthesised and released, but no node
                  is matched any more, so none receives them), then both sides rediscover each
                  other within ~25 ms, with new publication handles, and the nodes are "live" at
                  cont + 28 ms. Samples due while the shaper was stopped are released at SIGCONT,
                  before the nodes are matched again: they are lost (counted by the shaper as
                  released, missing from the nodes' arrivals).
  realtime_step   delays constant 0.3 s forward, 0.2 s backward, 10 s. The host's CLOCK_REALTIME is
                  corrected during the run, for all three processes alike (tests/e2e/realtime_skew.c,
                  LD_PRELOAD): from t = 0 it runs 5 ms/s fast (what the guest's clock did in a CI run
                  of stop 17), at t = 4 s it steps +200 ms and at t = 7 s -300 ms. The processes map
                  realtime onto CLOCK_MONOTONIC once when they load (runtime::stamp_ns), so none of it
                  reaches them: every tick runs, every sample arrives (none refused as a future stamp,
                  none stale, no stream transition), and each node's sample delay is the requested one
                  (mean within 10 ms, max within 0.25 s: a host stall). Measured with the binaries of
                  stop 17 (realtime stamps, the shaper on realtime): sample delay means 0.222 s (slave,
                  0.3 requested) and 0.093 s (master, 0.2): this test fails there.
                  A probe under the same shim afterwards checks that the shim did act on this host.
  tdpa_restart    controller.type tdpa on the linear plants of §6.1, smooth delays 0.05-0.45 s forward
                  and 0.05-0.75 s back (with constant delays the energy budgets do not bind), every
                  tick in telemetry.csv; the kill -9 and --join of master_restart, its checks but
                  arc's e_ps bound, and then, from the surviving slave's telemetry (tdpa_slave_end:
                  the reference q_r recovered from the coupling law, exact to ~1e-8 J here): its end
                  of the channel works again (has given out 0.1 mJ) within 2 s of the new master's
                  first sample, and from the master's end marker on it gives out no more than the new
                  master has put in (its telemetry: tau_fb times the displacement), as far as that
                  has arrived (the sample in use: t - delay_fwd_eff). Measured, 8 runs: it works
                  again 0.43-0.78 s after that sample; with the observers' old bookkeeping (counting
                  both sides' energies since each node's own start) 3.47-4.69 s (5 runs): this test fails there.
  tdpa_slave_restart  the same with the slave killed and restarted: the joining slave gives out no
                  more than the master has put in since the join (as far as it has arrived), and the
                  surviving master's end works again (0.1 mJ out) within 2 s of the new slave's
                  first sample. Measured, 7 runs: the joining slave within the master's input to
                  2.1e-8 J (rounding), the master's end again after 0.07-0.36 s; with the old
                  bookkeeping the joining slave gave out 0.229-0.242 J more (5 runs): this test
                  fails there. Both tolerate rows the telemetry ring dropped (at most 50, bridged;
                  its writer thread, starved under load, dropped 2 in one run here).

Every scenario: the survivors exit 0 after running all their ticks, no NaN in any telemetry.csv
(the delay_* columns only until a first sample arrived: no age yet; with tdpa the columns it has no
meaning for), and every stream transition is in node.log.
"""

import argparse
import bisect
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_run import Checker, add_common_args, finite, parse  # noqa: E402

CONFIG = "config/case1_sine.yaml"
LEASE_S = 1.0
START_LEAD_S = 3.0


class Run:
    def __init__(self, args, name, duration, sets):
        self.args, self.duration = args, duration
        self.out = os.path.abspath(os.path.join(args.out, name))
        shutil.rmtree(self.out, ignore_errors=True)
        os.makedirs(self.out)
        # The processes' stamp clock (runtime/experiment_clock.hpp): CLOCK_REALTIME mapped once onto
        # CLOCK_MONOTONIC, so the kill times below follow the processes' experiment time even while
        # the host's realtime clock is being stepped.
        self.rt_minus_mono_ns = time.time_ns() - time.monotonic_ns()
        self.start_ns = time.time_ns() + int(START_LEAD_S * 1e9)
        self.common = ["--config", os.path.join(args.repo, CONFIG), "--duration", str(duration),
                       "--set", f"dds.domain={args.domain}", "--set", f"dds.topic_prefix=faults_{name}",
                       "--set", "run.window_s=5"]
        for s in sets:
            self.common += ["--set", s]
        uri = "file://" + os.path.join(args.repo, "config/cyclonedds/loopback.xml")
        if args.domain > 232:  # ids 233..252 need another port base (config/cyclonedds/high_domains.xml)
            uri += ",file://" + os.path.join(args.repo, "config/cyclonedds/high_domains.xml")
        self.env = dict(os.environ, CYCLONEDDS_URI=uri)
        self.procs = {}

    def launch(self, name, binary, extra):
        cmd = [os.path.join(self.args.build, binary)] + self.common + ["--out", os.path.join(self.out, name),
                                                                        "--start-at-ns", str(self.start_ns)] + extra
        log = open(os.path.join(self.out, name + ".log"), "w")
        print("$ " + " ".join(cmd), flush=True)
        self.procs[name] = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env)

    def start_all(self):
        self.launch("shaper", "channel_shaper/channel_shaper", [])
        self.launch("slave", "slave_node/slave_node", [])
        self.launch("master", "master_node/master_node", [])

    def t_now(self):
        return (time.monotonic_ns() + self.rt_minus_mono_ns - self.start_ns) * 1e-9

    def at(self, t):
        """Sleeps until experiment time t; returns the experiment time reached."""
        while self.t_now() < t:
            time.sleep(min(0.01, max(0.0, t - self.t_now())))
        return self.t_now()

    def wait_all(self, timeout):
        codes = {}
        end = time.time() + timeout
        for name, p in self.procs.items():
            try:
                codes[name] = p.wait(timeout=max(1.0, end - time.time()))
            except subprocess.TimeoutExpired:
                p.kill()
                codes[name] = "hung"
        return codes

    def summary(self, name):
        path = os.path.join(self.out, name, "summary.json")
        if not os.path.isfile(path):
            return None
        with open(path) as f:
            return json.load(f)


def no_nan(c, run, sides=("master", "slave"), nan_columns=()):
    """Every value of every telemetry.csv finite; the delay columns (delay_*) are NaN by definition
    until a first sample has arrived (no age yet), and only there; a column named with a prefix in
    nan_columns is one the controller has no meaning for, and may be NaN."""
    for side in sides:
        path = os.path.join(run.out, side, "telemetry.csv")
        if not os.path.isfile(path):
            continue
        bad, rows, seen, cut = [], 0, set(), 0
        with open(path) as f:
            for row in csv.DictReader(f):
                if None in row.values() or "" in row.values():
                    cut += 1  # the last line of a killed process may be cut short
                    continue
                rows += 1
                for k, v in row.items():
                    x = float(v)
                    if math.isfinite(x):
                        seen.add(k)
                    elif any(k.startswith(p) for p in nan_columns):
                        continue
                    elif not k.startswith("delay_") or k in seen:
                        bad.append((row["t"], k))
        c.check(rows > 0 and not bad and cut <= 1, f"{side} telemetry.csv: {rows} rows, no NaN ({bad[:3]}), {cut} cut short")


def events(s, to):
    return [e["t"] for e in s.get("stream", {}).get("events", []) if e["to"] == to]


def safety_events(s, to):
    """Times at which the control core's safety state became `to` (summary "safety")."""
    return [e["t"] for e in (s.get("safety") or {}).get("transitions", []) if e["to"] == to]


def check_core_follows(c, side, s, stream_t, state, back_t=None):
    """The core entered `state` at the stream transition (the same tick, or the next) and, with
    back_t, returned to normal at the stream's return to live; no fault, commands within tau_max."""
    ent = safety_events(s, state)
    c.check(len(ent) >= 1 and stream_t is not None and abs(ent[0] - stream_t) <= 2e-3,
            f"{side} core entered {state} at {ent} s, with the stream transition at {stream_t} s")
    if back_t is not None:
        norm = [t for t in safety_events(s, "normal") if ent and t > ent[0]]
        c.check(len(norm) >= 1 and norm[-1] >= back_t - 2e-3,
                f"{side} core back to normal at {norm} s, not before the stream was live at {back_t} s")
    sf = s.get("safety") or {}
    c.check(sf.get("faulted") is False, f"{side} core not faulted ({(sf.get('fault') or {}).get('message')})")
    c.check((sf.get("safe_mode_s") or 0) > 0 if state == "safe_hold" else True,
            f"{side} core time in safe mode {sf.get('safe_mode_s')} s")


def telemetry_rows(run, side):
    with open(os.path.join(run.out, side, "telemetry.csv")) as f:
        return list(csv.DictReader(f))


def logged(run, side, word):
    path = os.path.join(run.out, side, "node.log")
    return os.path.isfile(path) and any(f"input stream {word}" in line for line in open(path))


def check_survivor(c, run, codes, side, planned):
    s = run.summary(side)
    c.check(s is not None, f"{side} wrote its summary")
    if s is None:
        return None
    c.check(codes.get(side) == 0, f"{side} exit status {codes.get(side)} == 0")
    c.check(s.get("stopped_by") == "completed" and s.get("steps") == planned,
            f"{side} ran all its ticks ({s.get('steps')} of {planned}, {s.get('stopped_by')})")
    return s


def constant_delays(fwd_s, bwd_s):
    return ["channel.forward.process=constant", f"channel.forward.value_s={fwd_s}",
            "channel.backward.process=constant", f"channel.backward.value_s={bwd_s}"]


def kill9(run, name):
    """kill -9 of process `name`; it is kept (as name_killed) out of the exit-status checks."""
    run.procs[name].send_signal(signal.SIGKILL)
    run.procs[name].wait()
    run.procs[name + "_killed"] = run.procs.pop(name)


def master_kill(args):
    run = Run(args, "master_kill", 14, constant_delays(2.0, 0.1))
    run.start_all()
    t_kill = run.at(5.0)
    run.procs["master"].send_signal(signal.SIGKILL)
    codes = run.wait_all(40)
    c = Checker("master_kill")
    c.check(codes.get("master") == -signal.SIGKILL, f"master killed ({codes.get('master')})")
    s = check_survivor(c, run, codes, "slave", 14000)
    sh = run.summary("shaper")
    if s is None or sh is None:
        c.check(sh is not None, "shaper wrote its summary")
        return c.done()
    ended = events(s, "ended")
    lo, hi = t_kill + 2.0 - 0.05, t_kill + max(2.0, LEASE_S) + 0.6
    c.check(len(ended) == 1 and lo <= ended[0] <= hi,
            f"slave entered 'ended' once at {ended} s, within [{lo:.3f}, {hi:.3f}] (kill at {t_kill:.3f} s + delay 2 s)")
    c.check(events(s, "channel_lost") == [] and events(s, "live") == [], "no other transition on the slave")
    c.check(s["stream"].get("state_at_end") == "ended", "slave's stream ended at the end of the run")
    fwd = sh["fwd"]
    c.check(fwd["stream"].get("ends_synthesised") == 1 and fwd["stream"].get("ends_released") == 1,
            f"the shaper synthesised one end marker and released it ({fwd['stream']})")
    rel_t = fwd["stream"].get("end_release_t", [])
    c.check(len(rel_t) == 1 and abs(rel_t[0] - ended[0]) < 0.05 if ended else False,
            f"the slave's entry {ended} is the marker's release {rel_t} (+ one tick)")
    c.check(s["messages"]["arrived"] == fwd["released"],
            f"every sample released before the marker reached the slave ({s['messages']['arrived']} of {fwd['released']})")
    c.check(logged(run, "slave", "ended"), "slave logged the transition")
    check_core_follows(c, "slave", s, ended[0] if ended else None, "safe_hold")
    safe_s = (s.get("safety") or {}).get("safe_mode_s") or 0
    c.check(ended and abs(safe_s - (14.0 - ended[0])) < 0.05,
            f"slave held from the end of the stream to the end of the run ({safe_s:.3f} s)")
    # Held with damping: q_s stays near the position at the entry, and every command is bounded.
    rows = telemetry_rows(run, "slave")
    if ended:
        held = [r for r in rows if float(r["t"]) >= ended[0] + 0.5]
        at = min(rows, key=lambda r: abs(float(r["t"]) - ended[0]))
        dev = [max(abs(float(r[f"q_s_{j}"]) - float(at[f"q_s_{j}"])) for r in held) for j in (1, 2)] if held else []
        # 0.1 rad: the thesis's disturbance (3 N m) against hold_kp = [20, 5] N m/rad moves a held
        # joint by at most 3/5 = 0.6 rad statically without damping; measured swing ~0.05 rad.
        c.check(len(dev) == 2 and all(d < 0.1 for d in dev), f"slave holds position in safe mode (|q_s - q_hold| max {dev} rad)")
    tau_max = (s.get("safety") or {}).get("tau_max", [100.0, 50.0])
    peak = [max(abs(float(r[f"tau_s_{j}"])) for r in rows) for j in (1, 2)]
    c.check(all(p <= m for p, m in zip(peak, tau_max)), f"slave commands within tau_max {tau_max}: peak {peak}")
    no_nan(c, run)
    return c.done()


EXIT_FAULT = 3  # teleop/exit_codes.hpp: a safe stop


def node_fault(args, side):
    """A safe stop of `side`'s node mid-run (its joint limit q_max[0] = 0.008 rad, which Case 1's
    motion passes at ~1.5 s): the fault ends its output stream there (END_OF_STREAM in-band,
    behind the fault tick's sample; node_run.hpp end_stream_at_fault), the shaper relays that marker
    behind the samples it holds, and the peer takes it as it takes a node's exit: the slave holds
    where its arm is for the rest of the run, the master keeps the last estimate (estimate_stale).
    Without it the peer went on following what the faulted node sent: a master arm no controller
    renders the environment on any more (the faulted side only holds)."""
    other = "slave" if side == "master" else "master"
    name = f"{side}_fault"
    fwd_s, bwd_s, duration = 0.3, 0.1, 8
    run = Run(args, name, duration, constant_delays(fwd_s, bwd_s) + [f"safety.{side}.q_max=[0.008, 2.9]"])
    run.start_all()
    codes = run.wait_all(40)
    c = Checker(name)
    f = run.summary(side)
    c.check(f is not None and codes.get(side) == EXIT_FAULT, f"the {side} stopped safely: exit {codes.get(side)} == {EXIT_FAULT}")
    s = check_survivor(c, run, codes, other, duration * 1000)
    sh = run.summary("shaper")
    if f is None or s is None or sh is None:
        c.check(sh is not None, "shaper wrote its summary")
        return c.done()
    fault = (f.get("safety") or {}).get("fault") or {}
    t_f = fault.get("t")  # the safety supervisor's record of the fault tick
    c.check(isinstance(t_f, (int, float)) and 0.3 < t_f < 4.0 and fault.get("kind") == "limit",
            f"the {side} faulted on its joint limit at t = {t_f} s ({fault.get('message')})")
    if not isinstance(t_f, (int, float)):
        return c.done()
    t_end = (f.get("stream") or {}).get("ended_at_fault_s")
    c.check(t_end == t_f, f"its summary says the fault ended its stream there ({t_end} s)")
    sent = (f.get("messages") or {}).get("sent")
    c.check(sent == round(t_f * 1000) + 1, f"the {side} sent the samples up to its fault tick and none after: {sent}")
    c.check((f.get("stream") or {}).get("end_marker_sent") is True, f"the {side}'s end marker was written")
    d = sh["fwd" if side == "master" else "bwd"]
    rel_t = d["stream"].get("end_release_t", [])
    delay = fwd_s if side == "master" else bwd_s
    c.check(d["stream"].get("ends_received") == 1 and d["stream"].get("ends_synthesised") == 0 and len(rel_t) == 1
            and t_f + delay - 0.01 <= rel_t[0] <= t_f + delay + 0.5,
            f"the shaper relayed the {side}'s marker behind its samples, at {rel_t} (fault {t_f:.3f} s + delay {delay} s): {d['stream']}")
    ended = events(s, "ended")
    c.check(len(ended) == 1 and len(rel_t) == 1 and abs(ended[0] - rel_t[0]) < 0.05,
            f"the {other}'s stream ended once, at {ended} s: the marker's release {rel_t}")
    c.check(events(s, "channel_lost") == [] and s["stream"].get("state_at_end") == "ended",
            f"no other transition on the {other}; its stream ended at the end of the run")
    state = "safe_hold" if other == "slave" else "estimate_stale"
    check_core_follows(c, other, s, ended[0] if ended else None, state)
    later = [t for t in safety_events(s, "normal") if ended and t > ended[0]]
    c.check(not later, f"the {other} never went back to normal after the end ({later})")
    safe_s = (s.get("safety") or {}).get("safe_mode_s") or 0
    if other == "slave":
        c.check(ended and abs(safe_s - (duration - ended[0])) < 0.05,
                f"the slave held from the end of the stream to the end of the run ({safe_s:.3f} s)")
    no_nan(c, run, (other,))
    return c.done()


def master_fault(args):
    return node_fault(args, "master")


def slave_fault(args):
    return node_fault(args, "slave")


def shaper_fault(args, name, inject, restore):
    run = Run(args, name, 16, constant_delays(0.1, 0.1))
    run.start_all()
    t_fault = run.at(5.0)
    inject(run)
    t_back = run.at(t_fault + 2.0 if name == "shaper_restart" else t_fault + 3.0)
    restore(run)
    codes = run.wait_all(40)
    c = Checker(name)
    print(f"  fault at t = {t_fault:.3f} s, restored at t = {t_back:.3f} s", flush=True)
    for side in ("slave", "master"):
        s = check_survivor(c, run, codes, side, 16000)
        if s is None:
            continue
        lost, live = events(s, "channel_lost"), events(s, "live")
        c.check(len(lost) >= 1 and t_fault + 0.3 <= lost[0] <= t_fault + LEASE_S + 0.6,
                f"{side} entered 'channel_lost' at {lost} s, within lease + 0.6 s of the fault at {t_fault:.3f} s")
        c.check(len(live) >= 1 and t_back <= live[-1] <= t_back + 4.0,
                f"{side} live again at {live} s, within 4 s of t = {t_back:.3f} s")
        c.check(s["stream"].get("state_at_end") == "live", f"{side} live at the end")
        c.check(logged(run, side, "channel_lost") and logged(run, side, "live"), f"{side} logged the transitions")
        check_core_follows(c, side, s, lost[0] if lost else None, "safe_hold" if side == "slave" else "estimate_stale",
                           live[-1] if live else t_back)
        if side == "slave":
            rms = s.get("e_ps_rms", [])
            c.check(len(rms) == 2 and all(x < 2e-3 for x in rms), f"slave tracks again: e_ps rms, final 5 s {rms} < 2e-3")
    no_nan(c, run)
    return c.done()


# The telemetry columns tdpa leaves NaN (docs/controllers/tdpa.md, deviation 6).
TDPA_NAN = ("q_d_", "e_pm_", "theta_", "tau_ext_hat_")


def node_restart(args, side, name=None, duration=16, sets=None, arc_tracking=True, nan_columns=()):
    """kill -9 of `side`'s node at t = 5 s, a new one with --join at t = 7 s; the checks every
    restart shares (arc_tracking: and arc's e_ps bound over the final 5 s). Returns the run, the
    checker, the new node's summary and the survivor's."""
    other = "master" if side == "slave" else "slave"
    name = name or f"{side}_restart"
    ticks = round(duration * 1000)
    run = Run(args, name, duration, constant_delays(0.1, 0.1) if sets is None else sets)
    run.start_all()
    t_kill = run.at(5.0)
    kill9(run, side)
    t_back = run.at(7.0)
    run.launch(side + "2", f"{side}_node/{side}_node", ["--join"])
    codes = run.wait_all(40)
    c = Checker(name)
    s = check_survivor(c, run, codes, other, ticks)
    n2 = run.summary(side + "2")
    c.check(n2 is not None and codes.get(side + "2") == 0, f"the restarted {side} exited {codes.get(side + '2')}")
    if s is not None:
        ended, live = events(s, "ended"), events(s, "live")
        c.check(len(ended) == 1 and t_kill + 0.3 <= ended[0] <= t_kill + LEASE_S + 0.1 + 0.6,
                f"{other}: the {side}'s stream ended at {ended} s (kill at {t_kill:.3f} s)")
        c.check(len(live) == 1 and t_back <= live[0] <= t_back + 4.0, f"{other}: live again at {live} s")
        check_core_follows(c, other, s, ended[0] if ended else None,
                           "estimate_stale" if other == "master" else "safe_hold", live[0] if live else t_back)
    if n2 is not None:
        j = n2.get("joined_at_s")
        c.check(isinstance(j, (int, float)) and t_back <= j <= t_back + 4.0, f"the new {side} joined at t = {j} s")
        planned = ticks - round(j * 1000) if isinstance(j, (int, float)) else -1
        c.check(n2.get("stopped_by") == "completed" and n2.get("steps") == planned,
                f"the new {side} ran the remaining {n2.get('steps')} of {planned} ticks")
        sf = n2.get("safety") or {}
        c.check(sf.get("faulted") is False, f"the new {side} is not faulted ({(sf.get('fault') or {}).get('message')})")
    if arc_tracking:  # e_ps (the slave's, of whichever slave ran to the end) over the final 5 s
        slave = s if side == "master" else n2
        rms = (slave or {}).get("e_ps_rms", [])
        c.check(len(rms) == 2 and all(x < 2e-3 for x in rms), f"the slave tracks after the restart: e_ps rms, final 5 s {rms} < 2e-3")
    no_nan(c, run, (other, side + "2"), nan_columns)
    return run, c, n2, s


def check_slave_joined(c, s2):
    """A join holds where the arm is until a q_m arrives, then ramps to it (SlaveLoopCore::join)."""
    if s2 is None:
        return
    j = s2.get("joined_at_s")
    tr = s2.get("safety", {}).get("transitions", [])
    c.check(len(tr) >= 2 and tr[0].get("to") == "safe_hold" and "joined" in tr[0].get("reason", "")
            and tr[1].get("to") == "normal" and isinstance(j, (int, float)) and j <= tr[1].get("t", -1) <= j + 4.0,
            f"the new slave held from its join, then tracked: {tr[:2]}")


def check_master_joined(c, run, m2):
    """MasterLoopCore::join: the scheme starts at rest where the arm is (logged)."""
    if m2 is None:
        return
    log = os.path.join(run.out, "master2", "node.log")
    c.check(os.path.isfile(log) and any("the target starts at rest where the arm is" in line for line in open(log)),
            "the new master logged that its target starts where its arm is")


def slave_restart(args):
    run, c, s2, _ = node_restart(args, "slave")
    check_slave_joined(c, s2)
    return c.done()


def master_restart(args):
    run, c, m2, _ = node_restart(args, "master")
    check_master_joined(c, run, m2)
    return c.done()


# tdpa across a restart (docs/controllers/tdpa.md, "A restart into a running experiment"): the
# linear plants of §6.1, varying delays (with constant ones the energy budgets do not bind and the
# observers' old and new bookkeeping behave alike), every tick in telemetry.csv.
TDPA_SETS = ["controller.type=tdpa", "arm.model=linear", "run.telemetry_rate_hz=1000",
             "channel.forward.process=smooth", "channel.forward.min_s=0.05", "channel.forward.max_s=0.45",
             "channel.backward.process=smooth", "channel.backward.min_s=0.05", "channel.backward.max_s=0.75"]
TDPA_DT = 1e-3
TDPA_WORKS_J = 1e-4      # "the port works again": it has given out 0.1 mJ (TdpaRestart's figure)
TDPA_WORKS_WITHIN_S = 2.0  # ... this long after the first sample of the new incarnation (TdpaRestart's bound)
TDPA_BUDGET_TOL_J = 1e-4   # a port's output beyond what the other side put in (rounding of the CSV: ~1e-7 J)


def tdpa_gains(run, side):
    with open(os.path.join(run.out, side, "config.yaml")) as f:
        t = yaml.safe_load(f)["controller"]["tdpa"]
    return [float(x) for x in t["kp"]], [float(x) for x in t["kd"]]


def complete_rows(run, side):
    return [r for r in telemetry_rows(run, side) if None not in r.values() and "" not in r.values()]


def tdpa_slave_end(run, side, s):
    """The slave end's output per tick, F_s v_r dt where positive, summed over the joints, from the
    slave's telemetry: the coupling F_s = K_p (q_r - q_s) + K_d (v_r - qdot_s) (tau_s: no gravity on
    the linear arm) and q_r(k+1) = q_r(k) + v_r(k) dt give v_r = (tau_s + K_d qdot_s + K_p q_s -
    K_p q_r) / K_d, a stable recursion (errors decay by 1 - K_p dt / K_d per tick). q_r starts at the
    arm (the controller's first tick) and waits at q_hold in a hold (the q_m_rx column there). Rows
    the telemetry ring dropped under load (summary telemetry.dropped) are bridged with the last v_r.
    Returns [(t, output J, delay_fwd_eff s, input J)] over the ticks the scheme ran (not in a hold),
    the input the negative part of the same power (what the slave end puts into the channel)."""
    kp, kd = tdpa_gains(run, side)
    tr = (s.get("safety") or {}).get("transitions", [])
    n = len(kp)
    out, q_r, k_prev, v_prev = [], None, None, None
    for r in complete_rows(run, side):
        t = float(r["t"])
        k = round(t / TDPA_DT)
        dropped = 0 if k_prev is None else k - k_prev - 1
        k_prev = k
        state = "normal"
        for e in tr:
            if e["t"] <= t + 1e-9:
                state = e["to"]
        q = [float(r[f"q_s_{j + 1}"]) for j in range(n)]
        if state != "normal":
            q_r = [float(r[f"q_m_rx_{j + 1}"]) for j in range(n)]  # the hold's position (SlaveLoopCore)
            continue
        if q_r is None:
            q_r = q
        if dropped > 0 and v_prev is not None:  # the last row's v_r and output held over the dropped ones
            for j in range(n):
                q_r[j] += dropped * v_prev[0][j] * TDPA_DT
            out.append((t - TDPA_DT, dropped * v_prev[1], out[-1][2], dropped * v_prev[2]))
        w, w_in, v = 0.0, 0.0, []
        for j in range(n):
            f = float(r[f"tau_s_{j + 1}"])
            v_r = (f + kd[j] * float(r[f"qdot_s_{j + 1}"]) + kp[j] * q[j] - kp[j] * q_r[j]) / kd[j]
            w += max(f * v_r * TDPA_DT, 0.0)
            w_in += max(-f * v_r * TDPA_DT, 0.0)
            q_r[j] += v_r * TDPA_DT
            v.append(v_r)
        v_prev = (v, w, w_in)
        out.append((t, w, float(r["delay_fwd_eff"]), w_in))
    return out


def tdpa_master_port(run, side):
    """The master port's work per period from its telemetry, exact for the held F_m (tau_fb):
    w(k) = F_m(k-1) (q_m(k) - q_m(k-1)). Returns {tick: (t, input J through the tick, output J of
    the period ending there)}, the input summed over the joints' positive parts (E_m^in as sent at
    that tick). Across rows the telemetry ring dropped, F_m of the row before is taken as held."""
    rows = complete_rows(run, side)
    n = len([k for k in rows[0] if k.startswith("q_m_")]) if rows else 0
    res, e_in = {}, 0.0
    for a, b in zip(rows, rows[1:]):
        o = 0.0
        for j in range(n):
            w = float(a[f"tau_fb_{j + 1}"]) * (float(b[f"q_m_{j + 1}"]) - float(a[f"q_m_{j + 1}"]))
            e_in += max(w, 0.0)
            o += max(-w, 0.0)
        res[round(float(b["t"]) / TDPA_DT)] = (float(b["t"]), e_in, o)
    return res


def check_few_dropped(c, run, sides):
    """The measures below need (nearly) every tick: the telemetry ring (4096 rows) drops rows only
    when its writer thread was starved for seconds."""
    for side in sides:
        d = ((run.summary(side) or {}).get("telemetry") or {}).get("dropped")
        c.check(isinstance(d, int) and d <= 50, f"{side}: {d} telemetry rows dropped (<= 50)")


def works_again(port, t_first):
    """The first tick at or after t_first by which the port has given out TDPA_WORKS_J since t_first."""
    acc = 0.0
    for t, o, *_ in port:
        if t >= t_first - 1e-9:
            acc += o
            if acc > TDPA_WORKS_J:
                return t
    return None


def check_slave_within_budget(c, slave_end, master_port, t_from, what):
    """TDPN at the slave end from t_from on: what it gave out never exceeds what the master put in
    from t_from up to the send time of the sample in use (t - delay_fwd_eff). A tick missing from
    the master's telemetry takes the next one's input (more budget, never a false failure)."""
    if not master_port:
        c.check(False, f"{what}: no master telemetry")
        return
    ticks_m = sorted(master_port)
    def e_in_at(k):  # input through tick k (the first recorded at or after it)
        i = bisect.bisect_left(ticks_m, k)
        return master_port[ticks_m[min(i, len(ticks_m) - 1)]][1] if k >= ticks_m[0] else 0.0
    base = e_in_at(round(t_from / TDPA_DT))
    out, worst, ticks = 0.0, float("inf"), 0
    for t, o, age, _ in slave_end:
        if t < t_from - 1e-9:
            continue
        out += o
        budget = max(e_in_at(round((t - age) / TDPA_DT)) - base, 0.0) if math.isfinite(age) else 0.0
        worst = min(worst, budget - out)
        ticks += 1
    c.check(ticks > 1000 and worst >= -TDPA_BUDGET_TOL_J,
            f"{what}: the slave end gave out at most what the master put in since t = {t_from:.3f} s "
            f"(as far as it had arrived; margin min {worst:.3g} J over {ticks} ticks, out {out:.3g} J)")


def joiner_input(master_port):
    """[(t, input J of the period)] from tdpa_master_port's cumulative input."""
    res, prev = [], 0.0
    for _, (t, e_in, _) in sorted(master_port.items()):
        res.append((t, e_in - prev))
        prev = e_in
    return res


def print_tdpa_recovery(run, names, survivor_port, cut_label, joiner_in, t_first, t_works):
    """What a failed "works again" check needs to be read after the run is gone (CI keeps no run
    folder): each node's stream and safety transitions, then per 0.5 s from 0.5 s before the new
    incarnation's first sample: what the surviving end gave out, the share of its ticks that were
    cut (survivor_port: [(t, output J, cut)]; cut_label says what cut means), and what the joining
    end put into the channel (joiner_in: [(t, input J)]), the survivor's budget."""
    for side in names:
        s = run.summary(side) or {}
        st = [(e["t"], e["to"]) for e in (s.get("stream") or {}).get("events", [])]
        sf = [(e["t"], e["to"], e.get("reason", "")) for e in (s.get("safety") or {}).get("transitions", [])]
        print(f"  tdpa diagnosis, {side}: joined_at_s {s.get('joined_at_s')}, stream {st}, safety {sf}", flush=True)
    t_end = (t_works if t_works is not None else t_first + 5.0) + 0.5
    w0 = t_first - 0.5
    while w0 < t_end:
        w1 = w0 + 0.5
        win = [x for x in survivor_port if w0 <= x[0] < w1]
        out = sum(x[1] for x in win)
        idle = sum(1 for x in win if x[2]) / len(win) if win else float("nan")
        j_in = sum(i for t, i in joiner_in if w0 <= t < w1)
        print(f"  tdpa diagnosis, t {w0:6.2f}-{w1:6.2f} s: survivor's end out {out:.3g} J over {len(win)} ticks, "
              f"{100 * idle:.0f} % of them {cut_label}; joining end in {j_in:.3g} J", flush=True)
        w0 = w1


def tdpa_restart(args):
    """tdpa, master_node killed at 5 s and restarted with --join at 7 s (node_restart's checks), then:
    the surviving slave's end of the channel works again (gives out 0.1 mJ) within
    TDPA_WORKS_WITHIN_S of the new master's first sample, and gives out no more than the new master
    has put in."""
    run, c, m2, s = node_restart(args, "master", name="tdpa_restart", duration=16, sets=TDPA_SETS,
                                 arc_tracking=False, nan_columns=TDPA_NAN)
    check_master_joined(c, run, m2)
    if s is None or m2 is None:
        return c.done()
    check_few_dropped(c, run, ("slave", "master2"))
    ended, live = events(s, "ended"), events(s, "live")
    slave_end = tdpa_slave_end(run, "slave", s)
    master2_port = tdpa_master_port(run, "master2")
    before = sum(o for t, o, *_ in slave_end if t < 5.0)
    c.check(before > TDPA_WORKS_J, f"the slave end gave out {before:.3g} J before the kill (the measure sees it)")
    if live:
        t_works = works_again([(t, o) for t, o, *_ in slave_end], live[0])
        after = None if t_works is None else t_works - live[0]
        print(f"  tdpa: the new master's first sample at the slave t = {live[0]:.3f} s, the slave end works again "
              f"at {t_works} s: {after} s later", flush=True)
        if not c.check(after is not None and after <= TDPA_WORKS_WITHIN_S,
                       f"the slave end works again {after} s after the new master's first sample (<= {TDPA_WORKS_WITHIN_S} s)"):
            print_tdpa_recovery(run, ("slave", "master", "master2"), [(t, o, o == 0.0) for t, o, *_ in slave_end],
                                "giving out nothing", joiner_input(master2_port), live[0], t_works)
    if ended:
        check_slave_within_budget(c, slave_end, master2_port, ended[0], "the surviving slave")
    return c.done()


def tdpa_slave_restart(args):
    """tdpa, slave_node killed at 5 s and restarted with --join at 7 s (node_restart's checks), then:
    the joining slave gives out no more than the master has put in since its join, and the surviving
    master's end works again within TDPA_WORKS_WITHIN_S of the new slave's first sample."""
    run, c, s2, m = node_restart(args, "slave", name="tdpa_slave_restart", duration=16, sets=TDPA_SETS,
                                 arc_tracking=False, nan_columns=TDPA_NAN)
    check_slave_joined(c, s2)
    if s2 is None or m is None:
        return c.done()
    check_few_dropped(c, run, ("master", "slave2"))
    master_port = tdpa_master_port(run, "master")
    slave_end = tdpa_slave_end(run, "slave2", s2)
    j = s2.get("joined_at_s")
    if isinstance(j, (int, float)):
        check_slave_within_budget(c, slave_end, master_port, j, "the joining slave")
    live = events(m, "live")
    before = sum(o for t, _, o in master_port.values() if t < 5.0)
    c.check(before > TDPA_WORKS_J, f"the master end gave out {before:.3g} J before the kill (the measure sees it)")
    if live:
        t_works = works_again([(t, o) for t, _, o in sorted(master_port.values())], live[0])
        after = None if t_works is None else t_works - live[0]
        print(f"  tdpa: the new slave's first sample at the master t = {live[0]:.3f} s, the master end works again "
              f"at {t_works} s: {after} s later", flush=True)
        if not c.check(after is not None and after <= TDPA_WORKS_WITHIN_S,
                       f"the master end works again {after} s after the new slave's first sample (<= {TDPA_WORKS_WITHIN_S} s)"):
            fb_zero = {round(float(r["t"]) / TDPA_DT): all(float(v) == 0.0 for k, v in r.items() if k.startswith("tau_fb_"))
                       for r in complete_rows(run, "master")}
            port = [(t, o, fb_zero.get(k - 1, False)) for k, (t, _, o) in sorted(master_port.items())]
            print_tdpa_recovery(run, ("master", "slave", "slave2"), port, "with tau_fb = 0",
                                [(t, i) for t, _, _, i in slave_end], live[0], t_works)
    return c.done()


def realtime_step(args):
    fwd_s, bwd_s, duration = 0.3, 0.2, 10
    run = Run(args, "realtime_step", duration, constant_delays(fwd_s, bwd_s))
    s0 = run.start_ns  # real CLOCK_REALTIME ns of t = 0: the processes load ~3 s before
    skew_env = {"LD_PRELOAD": os.path.join(args.build, "tests", "e2e", "librealtime_skew.so"),
                "TELEOP_TEST_RT_RAMP_FROM_NS": str(s0), "TELEOP_TEST_RT_RAMP_RATE": "0.005",
                "TELEOP_TEST_RT_STEPS": f"{s0 + 4_000_000_000}:200000000,{s0 + 7_000_000_000}:-300000000"}
    run.env = dict(run.env, **skew_env)
    run.start_all()
    codes = run.wait_all(duration + START_LEAD_S + 30)
    c = Checker("realtime_step")
    # The shim acted: realtime as a process under it sees it, against the real one, now.
    probe = subprocess.run([sys.executable, "-c", "import time; print(time.time_ns(), time.monotonic_ns())"],
                           env=run.env, capture_output=True, text=True)
    real_minus_mono = time.time_ns() - time.monotonic_ns()
    try:
        rt, mono = (int(x) for x in probe.stdout.split())
        seen = (rt - mono - real_minus_mono) * 1e-9
    except ValueError:
        seen = float("nan")
    want = 0.005 * (time.time_ns() - s0) * 1e-9 + 0.2 - 0.3
    c.check(abs(seen - want) < 0.01, f"the shim moved realtime by {seen:.4f} s (ramp and steps: {want:.4f} s)")
    c.check(codes.get("shaper") == 0, f"shaper exit status {codes.get('shaper')} == 0")
    sh = run.summary("shaper") or {}
    for d in ("fwd", "bwd"):
        x = sh.get(d) or {}
        c.check(x.get("received") == duration * 1000 and x.get("released") == duration * 1000 and x.get("lost") == 0
                and x.get("stamp_regressions") == 0 and x.get("stamp_mismatch") == 0,
                f"shaper {d}: received and released every sample, no stamp regression or mismatch "
                f"({ {k: x.get(k) for k in ('received', 'released', 'lost', 'stamp_regressions', 'stamp_mismatch')} })")
    for side, key, want_s in (("slave", "delay_fwd", fwd_s), ("master", "delay_bwd", bwd_s)):
        sm = check_survivor(c, run, codes, side, duration * 1000)
        if sm is None:
            continue
        d, msg = sm.get(key) or {}, sm.get("messages") or {}
        mean, mx = d.get("sample_mean_s"), d.get("sample_max_s")
        c.check(finite(mean) and want_s <= mean <= want_s + 0.01,
                f"{side}: sample delay mean {mean} s within 10 ms above the requested {want_s} s")
        c.check(finite(mx) and mx <= want_s + 0.25, f"{side}: sample delay max {mx} s <= {want_s} + 0.25 s (a host stall)")
        due = round((duration - want_s) * 1000)  # the samples due before the receiver's last tick
        c.check((msg.get("arrived") or 0) >= due and msg.get("dropped_invalid") == 0,
                f"{side}: {msg.get('arrived')} samples arrived (>= the {due} due before its last tick), "
                f"none refused ({msg.get('invalid_by_kind')})")
        c.check(d.get("dropped_stale") == 0, f"{side}: none stale ({d.get('dropped_stale')})")
        c.check(sm.get("stream", {}).get("events") == [], f"{side}: no stream transition ({sm.get('stream', {}).get('events')})")
        sf = sm.get("safety") or {}
        c.check(sf.get("transitions_total") == 0 and not sf.get("faulted"), f"{side}: the core stayed normal ({sf.get('transitions')})")
    no_nan(c, run)
    return c.done()


def shaper_restart(args):
    return shaper_fault(args, "shaper_restart", lambda run: kill9(run, "shaper"),
                        lambda run: run.launch("shaper2", "channel_shaper/channel_shaper", ["--join"]))


def shaper_stop(args):
    return shaper_fault(args, "shaper_stop", lambda run: run.procs["shaper"].send_signal(signal.SIGSTOP),
                        lambda run: run.procs["shaper"].send_signal(signal.SIGCONT))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", choices=["master_kill", "shaper_restart", "slave_restart", "master_restart", "shaper_stop",
                                         "realtime_step", "tdpa_restart", "tdpa_slave_restart", "master_fault", "slave_fault"])
    add_common_args(ap)
    args = parse(ap)
    return {"master_kill": master_kill, "shaper_restart": shaper_restart, "slave_restart": slave_restart,
            "master_restart": master_restart,
            "shaper_stop": shaper_stop, "realtime_step": realtime_step,
            "tdpa_restart": tdpa_restart, "tdpa_slave_restart": tdpa_slave_restart,
            "master_fault": master_fault, "slave_fault": slave_fault}[args.scenario](args)


if __name__ == "__main__":
    sys.exit(main())
