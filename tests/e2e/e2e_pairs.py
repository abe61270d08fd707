#!/usr/bin/python3
"""End-to-end checks of a pairs list (issue 9 "Many pairs"; tests/e2e/CMakeLists.txt registers them).

  e2e_pairs.py run --repo R --build B --out DIR --domain N
      launch_scripts/run.sh on a three-pair config (below) for 8 s, simulated arms, and teleop_sim on
      each pair's expanded config. Checks:
        * run.sh exits 0; one table row per pair (a, b, c) in its output; DIR/summary.json says all ok;
        * per pair: every process exited 0, ran all 8000 ticks, no fault, the message counts add up
          (merge_summaries' counts_check), the nodes used the pair's own topic prefix, the merged
          summary has the pair's seed;
        * per pair: e_ps rms over the final 4 s within 25 % + 1e-4 rad of teleop_sim's on the same
          expanded config (the bound of e2e_controllers.py: with simulated arms the runtime differs
          from the simulator only by when a delayed sample arrives), and below 2e-3 rad (e2e_run.py);
        * the seeds took effect: a and b have the same delay process and differ only by the seed, so
          their shapers' drawn delays (delays.csv) and their slaves' telemetry must differ; c's
          constant 0.2 s forward delay is what its shaper applied (every delay 0.2 s) and what its
          slave saw (effective mean within 20 ms).
  e2e_pairs.py hosts --repo R --build B --out DIR --domain N
      launch_scripts/run_hosts.sh with config/pairs/three_pairs.yaml (8 s) on three "hosts" that are
      this machine (reach `env`, loopback, each its own runs_dir), pair c placed by the hosts file's
      pairs entry: run_hosts.sh exits 0, one row per pair, every pair's counts ok and processes 0;
      each process ran on its host (its folder and the config sent to it in that host's runs_dir:
      c's slave on h3, the others' on h2) and the config sent is the pair's expanded config.
  e2e_pairs.py refuse --repo R --build B --out DIR --domain N
      bad pairs lists are refused before any process starts (no process folder, no process log):
      two pairs with one topic prefix (run.sh exits 1 naming both pairs and dds.topic_prefix); a
      pair with a key out of range (naming the pair and the key); and a program given a config that
      still has `pairs` refuses it, saying the launcher expands it.
"""

import argparse
import csv
import glob
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_run import Checker, add_common_args, finite, parse  # noqa: E402

DURATION = "8"
TICKS = 8000
E_PS_REL = 0.25
E_PS_ABS = 1e-4
RMS_BOUND = 2e-3
PAIRS = ("a", "b", "c")
SEEDS = {"a": 11, "b": 12, "c": 13}
CONFIG = """# e2e_pairs.py: three pairs, a and b differ only by the seed, c by its delays
run: {name: e2e_pairs, window_s: 4}
channel:
  forward: {process: smooth, max_s: 0.5}
  backward: {process: smooth, max_s: 0.5}
pairs:
  - name: a
    dds: {topic_prefix: e2e_pair_a}
    run: {seed: 11}
  - name: b
    dds: {topic_prefix: e2e_pair_b}
    run: {seed: 12}
  - name: c
    dds: {topic_prefix: e2e_pair_c}
    run: {seed: 13}
    channel:
      forward: {process: constant, value_s: 0.2}
      backward: {process: uniform, min_s: 0.0, max_s: 0.3}
"""


def run_sh(repo, build, config, out, domain, extra=()):
    cmd = [os.path.join(repo, "launch_scripts", "run.sh"), config, "--duration", DURATION, "--out", out,
           "--build-dir", build, "--no-build", "--no-plot", "--set", f"dds.domain={domain}", *extra]
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, cwd="/", capture_output=True, text=True)
    sys.stdout.write(p.stdout)
    sys.stderr.write(p.stderr)
    return p


def fresh_dir(path):
    """path, absolute, emptied."""
    out = os.path.abspath(path)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    return out


def table_rows(c, stdout, n):
    """The first words of the n lines after the one table's header (tools/pairs_table)."""
    lines = stdout.splitlines()
    head = [i for i, ln in enumerate(lines) if ln.startswith("pair ")]
    c.check(len(head) == 1, f"one table (header lines: {len(head)})")
    return [ln.split()[0] for ln in lines[head[0] + 1:head[0] + 1 + n] if ln.split()] if len(head) == 1 else []


def column(path, name):
    with open(path) as f:
        return [float(r[name]) for r in csv.DictReader(f)]


def requested_delays(path):
    """{(direction, seq): requested delay} from a shaper's delays.csv."""
    with open(path) as f:
        return {(r["direction"], int(r["seq"])): float(r["requested_delay"]) for r in csv.DictReader(f)}


def read_json(path):
    with open(path) as f:
        return json.load(f)


def check_pair(c, build, out, name, domain):
    d = os.path.join(out, "pairs", name)
    s = read_json(os.path.join(d, "summary.json"))
    codes = s.get("exit_codes", {})
    c.check(codes == {"master": 0, "slave": 0, "shaper": 0}, f"{name}: every process exited 0 ({codes})")
    c.check(s.get("counts_check", {}).get("ok") is True, f"{name}: message counts add up")
    c.check(s.get("faulted") is False, f"{name}: no fault ({s.get('fault')})")
    c.check(s.get("seed") == SEEDS[name], f"{name}: the merged summary has the pair's seed {SEEDS[name]} ({s.get('seed')})")
    for side in ("master", "slave"):
        p = s.get(side, {})
        c.check(p.get("steps") == TICKS, f"{name}: {side} ran all {TICKS} ticks ({p.get('steps')})")
        for k in ("topic_out", "topic_in"):
            t = p.get("messages", {}).get(k, "")
            c.check(t.startswith(f"e2e_pair_{name}/"), f"{name}: {side} {k} {t} on the pair's prefix")
    # The simulator on the pair's expanded config: the same seed, delays and run keys.
    sim_out = os.path.join(out, "sim", name)
    cmd = [os.path.join(build, "sim", "teleop_sim"), "--config", os.path.join(d, "config.yaml"), "--duration",
           DURATION, "--set", f"dds.domain={domain}", "--out", sim_out, "--quiet"]
    rc = subprocess.call(cmd, stdout=subprocess.DEVNULL)
    c.check(rc == 0, f"{name}: teleop_sim runs the pair's config.yaml (exit {rc})")
    if rc != 0:
        return s
    e_sim, e_rt = read_json(os.path.join(sim_out, "summary.json")).get("e_ps_rms", []), s.get("e_ps_rms", [])
    ok = len(e_sim) == len(e_rt) > 0 and all(finite(a) and finite(b) for a, b in zip(e_sim, e_rt))
    ok = ok and all(abs(b - a) <= E_PS_REL * a + E_PS_ABS and b < RMS_BOUND for a, b in zip(e_sim, e_rt))
    c.check(ok, f"{name}: e_ps rms {e_rt} within {E_PS_REL:.0%} + {E_PS_ABS} rad of teleop_sim's {e_sim} "
                f"and < {RMS_BOUND}")
    return s


def cmd_run(args):
    c = Checker("pairs")
    out = fresh_dir(args.out)
    config = os.path.join(out, "e2e_pairs.yaml")
    with open(config, "w") as f:
        f.write(CONFIG)
    p = run_sh(args.repo, os.path.abspath(args.build), config, os.path.join(out, "run"), args.domain)
    run = os.path.join(out, "run")
    c.check(p.returncode == 0, f"run.sh exit status {p.returncode} == 0")
    rows = table_rows(c, p.stdout, len(PAIRS))
    c.check(rows == list(PAIRS), f"one row per pair, in order: {rows}")
    summary = os.path.join(run, "summary.json")
    if not c.check(os.path.isfile(summary), f"{summary} written"):
        return c.done()
    top = read_json(summary)
    c.check(top.get("all_ok") is True and [r["name"] for r in top.get("pairs", [])] == list(PAIRS),
            f"summary.json: all_ok {top.get('all_ok')}, pairs {[r.get('name') for r in top.get('pairs', [])]}")
    for name in PAIRS:
        if c.check(os.path.isfile(os.path.join(run, "pairs", name, "summary.json")), f"{name}: merged summary"):
            check_pair(c, os.path.abspath(args.build), run, name, args.domain)
    # Seeds: a and b draw their delays from the same process with different seeds.
    da, db = (requested_delays(os.path.join(run, "pairs", x, "shaper", "delays.csv")) for x in ("a", "b"))
    both = sorted(set(da) & set(db))
    same = sum(1 for k in both if da[k] == db[k])
    c.check(len(both) > 1000 and same < len(both) // 10,
            f"a and b: the shapers drew other delays for the same samples ({same} of {len(both)} equal)")
    ta = column(os.path.join(run, "pairs", "a", "slave", "telemetry.csv"), "e_ps_1")
    tb = column(os.path.join(run, "pairs", "b", "slave", "telemetry.csv"), "e_ps_1")
    c.check(len(ta) > 100 and ta != tb, "a and b: the slaves' telemetry (e_ps_1) differs")
    dc = requested_delays(os.path.join(run, "pairs", "c", "shaper", "delays.csv"))
    fwd = [v for (d, _), v in dc.items() if d == "fwd"]
    c.check(len(fwd) > 1000 and all(abs(x - 0.2) < 1e-9 for x in fwd),
            f"c: its shaper delayed every forward sample by 0.2 s ({len(fwd)} samples)")
    eff = read_json(os.path.join(run, "pairs", "c", "summary.json")).get("delay_fwd", {}).get("effective_mean_s")
    c.check(finite(eff) and abs(eff - 0.2) < 0.02, f"c: slave's effective forward delay {eff} s ~ 0.2 s")
    return c.done()


def nothing_started(c, run, what):
    started = glob.glob(os.path.join(run, "pairs", "*", "*", "")) + glob.glob(os.path.join(run, "pairs", "*", "*.log"))
    c.check(not started, f"{what}: no process started (process folders or logs: {started[:3]})")


def cmd_refuse(args):
    c = Checker("pairs refused")
    out = fresh_dir(args.out)
    build = os.path.abspath(args.build)
    dup = os.path.join(out, "dup_prefix.yaml")
    with open(dup, "w") as f:
        f.write(CONFIG.replace("topic_prefix: e2e_pair_c", "topic_prefix: e2e_pair_a"))
    p = run_sh(args.repo, build, dup, os.path.join(out, "dup"), args.domain)
    c.check(p.returncode == 1, f"duplicate prefix: run.sh exit status {p.returncode} == 1")
    c.check("pairs[2] (c)" in p.stderr and "dds.topic_prefix 'e2e_pair_a'" in p.stderr and "pair 'a'" in p.stderr,
            f"duplicate prefix: the message names both pairs and the key: {p.stderr.strip()[-300:]}")
    nothing_started(c, os.path.join(out, "dup"), "duplicate prefix")

    bad = os.path.join(out, "bad_key.yaml")
    with open(bad, "w") as f:
        f.write(CONFIG.replace("backward: {process: uniform, min_s: 0.0, max_s: 0.3}",
                               "backward: {process: uniform, min_s: 0.0, max_s: -0.3}"))
    p = run_sh(args.repo, build, bad, os.path.join(out, "bad"), args.domain)
    c.check(p.returncode == 1, f"bad key: run.sh exit status {p.returncode} == 1")
    c.check("pair 'c'" in p.stderr and "channel.backward.max_s" in p.stderr,
            f"bad key: the message names the pair and channel.backward.max_s: {p.stderr.strip()[-300:]}")
    nothing_started(c, os.path.join(out, "bad"), "bad key")

    for prog in (os.path.join(build, "master_node", "master_node"), os.path.join(build, "sim", "teleop_sim")):
        cmd = [prog, "--config", dup, "--out", os.path.join(out, "direct"), "--start-at-ns", "1"]
        if prog.endswith("teleop_sim"):
            cmd = cmd[:-2]
        q = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        c.check(q.returncode == 1 and "pairs:" in q.stderr and "launcher" in q.stderr,
                f"{os.path.basename(prog)} refuses a config with pairs (exit {q.returncode}): {q.stderr.strip()[:240]}")
    return c.done()


HOSTS = """hosts:
  h1: {{address: 127.0.0.1, iface: lo, reach: env, runs_dir: {out}/h1}}
  h2: {{address: 127.0.0.1, iface: lo, reach: env, runs_dir: {out}/h2}}
  h3: {{address: 127.0.0.1, iface: lo, reach: env, runs_dir: {out}/h3}}
roles: {{master: h1, slave: h2, shaper: h3}}
pairs:
  c: {{slave: h3, shaper: h2}}
"""


def loopback_hosts(out, template):
    """(out emptied, OUT/hosts.yaml written from template with {out} filled in)."""
    out = fresh_dir(out)
    hosts = os.path.join(out, "hosts.yaml")
    with open(hosts, "w") as f:
        f.write(template.format(out=out))
    return out, hosts


def cmd_hosts(args):
    c = Checker("pairs on hosts")
    out, hosts = loopback_hosts(args.out, HOSTS)
    run = os.path.join(out, "run")
    cmd = [os.path.join(args.repo, "launch_scripts", "run_hosts.sh"), hosts, "config/pairs/three_pairs.yaml",
           "--duration", DURATION, "--set", "run.window_s=4", "--set", f"dds.domain={args.domain}",
           "--build-dir", os.path.abspath(args.build), "--out", run, "--no-plot"]
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, cwd=args.repo, capture_output=True, text=True)
    sys.stdout.write(p.stdout)
    sys.stderr.write(p.stderr)
    c.check(p.returncode == 0, f"run_hosts.sh exit status {p.returncode} == 0")
    rows = table_rows(c, p.stdout, len(PAIRS))
    c.check(rows == list(PAIRS), f"one row per pair, in order: {rows}")
    for name in PAIRS:
        path = os.path.join(run, "pairs", name, "summary.json")
        if not c.check(os.path.isfile(path), f"{name}: merged summary"):
            continue
        s = read_json(path)
        c.check(s.get("counts_check", {}).get("ok") is True, f"{name}: message counts add up")
        c.check(s.get("exit_codes") == {"master": 0, "slave": 0, "shaper": 0},
                f"{name}: every process exited 0 ({s.get('exit_codes')})")
        c.check(s.get("master", {}).get("steps") == TICKS, f"{name}: master ran all {TICKS} ticks")
        where = {"master": "h1", "slave": "h3" if name == "c" else "h2", "shaper": "h2" if name == "c" else "h3"}
        for role, host in where.items():
            sent = glob.glob(os.path.join(out, host, "*", "pairs", name, "config.yaml"))
            ran = glob.glob(os.path.join(out, host, "*", "pairs", name, role, "summary.json"))
            c.check(len(sent) == 1 and len(ran) == 1, f"{name}: {role} ran on {host} with the config sent there")
            if sent:
                with open(sent[0]) as f:
                    got = yaml_load(f.read())
                with open(os.path.join(run, "pairs", name, "config.yaml")) as f:
                    want = yaml_load(f.read())
                c.check(got == want, f"{name}: the config sent to {host} is the pair's expanded config")
    return c.done()


def yaml_load(text):
    import yaml
    return yaml.safe_load(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=["run", "hosts", "refuse"])
    add_common_args(ap)
    args = parse(ap)
    return {"run": cmd_run, "hosts": cmd_hosts, "refuse": cmd_refuse}[args.mode](args)


if __name__ == "__main__":
    sys.exit(main())
