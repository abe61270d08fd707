#!/usr/bin/python3
"""End-to-end checks of the launchers' options together (issue 9; tests/e2e/CMakeLists.txt
registers them; README "What works with what").

  e2e_options.py pairs_shm --repo R --build B --out DIR --domain N
      run.sh with two pairs and --shm, 3 s: exit 0, per pair every process exited 0, all ticks, the
      counts add up (e2e_run.py's check_run), the pair's four hops (master -> shaper -> slave,
      slave -> shaper -> master) on shared memory in its summary's "transport" (tools/transport_report,
      from each process's Cyclone trace), its shaper's raw readers KEEP_LAST 256 with none missing;
      one RouDi served both pairs and is stopped afterwards. Exits 77 (skipped, the reason printed)
      without iox-roudi or when another RouDi runs on this host.
  e2e_options.py pairs_external --repo R --build B --out DIR --domain N
      run.sh with two pairs and --arm external, 3 s: exit 0, per pair five processes (the two
      fake_arm_drivers too) exited 0, check_run, each node got its own pair's arm state at every tick
      (its arm_link), and each driver ran on the pair's topic prefix.
  e2e_options.py pairs_secure --repo R --build B --out DIR --domain N
      run.sh with two pairs and --secure, 3 s: exit 0, per pair every process exited 0, check_run, each
      process ran with security enabled on its own pair's folder (its written config), the pairs share
      the run's identity CA, each identity certificate names its pair (OU=<pair>) and each pair's
      permissions name only its own topic prefix.
  e2e_options.py hosts_external --repo R --build B --out DIR --domain N
      run_hosts.sh on three loopback "hosts" (reach env, each its own runs_dir) with --arm external
      and --secure, 3 s: exit 0, five processes exited 0, check_run, the nodes got the arm state at
      every tick, each arm driver ran on its node's host (its folder in that host's runs_dir), and
      each host holds only its own processes' identities (no CA key, no other identity's key); and
      run_hosts.sh --shm is refused before anything starts, naming why.
"""

import argparse
import glob
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_pairs import fresh_dir, loopback_hosts, read_json  # noqa: E402
from e2e_run import Checker, add_common_args, check_run, parse  # noqa: E402

SKIP = 77
DURATION = "3"
TICKS = 3000
PAIRS = ("a", "b")
CONFIG = """# e2e_options.py: two pairs, short delays
run: {name: e2e_options, window_s: 1}
channel:
  forward: {process: constant, value_s: 0.05}
  backward: {process: constant, value_s: 0.05}
pairs:
  - {name: a, dds: {topic_prefix: e2e_opt_a}, run: {seed: 21}}
  - {name: b, dds: {topic_prefix: e2e_opt_b}, run: {seed: 22}}
"""
# The arm drivers' deadline raised as in e2e_run.py (the load of a 2-vCPU machine running five
# processes per pair); the boundary layer of e2e_run.py's external-arm run; and, as there, the
# processes real-time: without it, on this VM beside other jobs (load average 7-9), a node's arm
# state was older than a tick on 15-33 % of the ticks and the loop went unstable (qdot over its
# 3 rad/s limit, 2 of 4 runs; teleop_sim on the same config: |qdot| <= 0.05 rad/s).
EXTERNAL_SETS = ["master.boundary_layer=0.05", "slave.boundary_layer=0.05", "safety.driver_deadline_periods=500"]
EXTERNAL_RT = ["--rt-priority", "40"]
HOSTS = """hosts:
  h1: {{address: 127.0.0.1, iface: lo, reach: env, runs_dir: {out}/h1}}
  h2: {{address: 127.0.0.1, iface: lo, reach: env, runs_dir: {out}/h2}}
  h3: {{address: 127.0.0.1, iface: lo, reach: env, runs_dir: {out}/h3}}
roles: {{master: h1, slave: h2, shaper: h3}}
"""
HOPS = (("master_state", "master", "shaper"), ("master_state_delayed", "shaper", "slave"),
        ("env_estimate", "slave", "shaper"), ("env_estimate_delayed", "shaper", "master"))


def launch(cmd, cwd="/"):
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120)
    sys.stdout.write(p.stdout[-4000:])
    sys.stderr.write(p.stderr[-3000:])
    return p


def run_pairs(args, out, extra):
    config = os.path.join(out, "e2e_options.yaml")
    with open(config, "w") as f:
        f.write(CONFIG)
    run = os.path.join(out, "run")
    cmd = [os.path.join(args.repo, "launch_scripts", "run.sh"), config, "--duration", DURATION, "--out", run,
           "--build-dir", args.build, "--no-build", "--no-plot", "--set", f"dds.domain={args.domain}", *extra]
    return launch(cmd), run


def pair_summary(c, run, name):
    path = os.path.join(run, "pairs", name, "summary.json")
    return read_json(path) if c.check(os.path.isfile(path), f"{name}: merged summary {path}") else None


def cmd_pairs_shm(args):
    roudi = os.path.join(args.repo, "launch_scripts", "roudi.sh")
    if shutil.which("iox-roudi") is None:
        print("SKIP: iox-roudi not installed (Debian package iceoryx)")
        return SKIP
    if subprocess.run([roudi, "status"], capture_output=True).returncode == 0:
        print("SKIP: another RouDi already runs on this host (iceoryx 2.0 allows one per host)")
        return SKIP
    c = Checker("pairs + --shm")
    out = fresh_dir(args.out)
    env_uri = os.environ.pop("CYCLONEDDS_URI", None)  # run.sh renders its own shared-memory config
    try:
        p, run = run_pairs(args, out, ["--shm"])
    finally:
        if env_uri is not None:
            os.environ["CYCLONEDDS_URI"] = env_uri
    c.check(p.returncode == 0, f"run.sh --shm with {len(PAIRS)} pairs: exit status {p.returncode} == 0")
    for name in PAIRS:
        s = pair_summary(c, run, name)
        if s is None:
            continue
        check_run(c, s, TICKS, {"master", "slave", "shaper"})
        tr = s.get("transport", {})
        hops = {(h["topic"], h["writer"], h["reader"]): h for h in tr.get("hops", [])}
        for topic, w, r in HOPS:
            h = hops.get((f"e2e_opt_{name}/{topic}", w, r))
            c.check(h is not None and h["transport"] == "shm",
                    f"{name}: hop {topic} {w} -> {r} on {h and h['transport']} {h and h['blocked_by']} (want shm)")
        for d in ("fwd", "bwd"):
            rr = s.get("shaper", {}).get(d, {}).get("raw_reader", {})
            c.check(rr.get("history") == "keep_last 256" and rr.get("missing") == 0,
                    f"{name}: shaper {d} raw reader {rr} (keep_last 256, none missing)")
    c.check(subprocess.run([roudi, "status"], capture_output=True).returncode == 2, "RouDi stopped after the run")
    return c.done()


def check_arm_links(c, s, who):
    for side in ("master", "slave"):
        link = s.get(side, {}).get("arm_link", {})
        c.check(link.get("states_received", 0) >= TICKS and link.get("ticks_without_state") == 0,
                f"{who}: {side} got its external arm's state at every tick ({link.get('states_received')} states, "
                f"{link.get('ticks_without_state')} ticks without)")


def cmd_pairs_external(args):
    c = Checker("pairs + --arm external")
    out = fresh_dir(args.out)
    extra = ["--arm", "external", *EXTERNAL_RT, "--shaper-rt-priority", "40"]
    for s in EXTERNAL_SETS:
        extra += ["--set", s]
    p, run = run_pairs(args, out, extra)
    c.check(p.returncode == 0, f"run.sh --arm external with {len(PAIRS)} pairs: exit status {p.returncode} == 0")
    for name in PAIRS:
        s = pair_summary(c, run, name)
        if s is None:
            continue
        check_run(c, s, TICKS, {"master", "slave", "shaper", "arm_master", "arm_slave"})
        check_arm_links(c, s, name)
        for side in ("master", "slave"):
            log = os.path.join(run, "pairs", name, f"arm_{side}.log")
            text = open(log).read() if os.path.isfile(log) else ""
            c.check(f"e2e_opt_{name}/{side}/arm_" in text,
                    f"{name}: arm_{side} ran on the pair's topics e2e_opt_{name}/{side}/arm_* (its log)")
    return c.done()


def cmd_hosts_external(args):
    c = Checker("run_hosts + --arm external --secure")
    out, hosts = loopback_hosts(args.out, HOSTS)
    base = [os.path.join(args.repo, "launch_scripts", "run_hosts.sh"), hosts, "config/case1_sine.yaml",
            "--duration", DURATION, "--set", "run.window_s=1", "--set", f"dds.domain={args.domain}",
            "--set", "dds.topic_prefix=e2e_opt_hosts", "--build-dir", args.build, "--no-plot"]
    for s in EXTERNAL_SETS:
        base += ["--set", s]
    refused = launch(base + ["--out", os.path.join(out, "refused"), "--shm"], cwd=args.repo)
    c.check(refused.returncode == 1 and "same host" in refused.stderr and "run.sh --shm" in refused.stderr,
            f"run_hosts.sh --shm refused (exit {refused.returncode}), saying why: {refused.stderr.strip()[-200:]}")
    c.check(not os.path.exists(os.path.join(out, "refused", "hosts.json")), "--shm: nothing checked or started")
    run = os.path.join(out, "run")
    p = launch(base + ["--out", run, "--arm", "external", "--secure", *EXTERNAL_RT, "--shaper-rt-priority", "40",
                           "--shaper-spin-us", "50"],
               cwd=args.repo)
    c.check(p.returncode == 0, f"run_hosts.sh --arm external --secure: exit status {p.returncode} == 0")
    log = os.path.join(run, "shaper.log")
    text = open(log).read() if os.path.isfile(log) else ""
    c.check("every thread of shaper SCHED_FIFO 40" in text,
            f"--shaper-rt-priority reached the shaper's host (start_process.sh ran it under chrt -f 40: {log})")
    sh = os.path.join(run, "shaper", "summary.json")
    spin = read_json(sh).get("release_thread", {}) if os.path.isfile(sh) else {}
    c.check(spin.get("spin_us") == 50 and spin.get("spins", 0) > 0,
            f"--shaper-spin-us reached the shaper (its release thread spun to the due times: {spin.get('spin_us')} us, "
            f"{spin.get('spins')} spins)")
    path = os.path.join(run, "summary.json")
    if not c.check(os.path.isfile(path), f"merged summary {path}"):
        return c.done()
    s = read_json(path)
    check_run(c, s, TICKS, {"master", "slave", "shaper", "arm_master", "arm_slave"})
    check_arm_links(c, s, "run_hosts")
    where = {"master": "h1", "arm_master": "h1", "slave": "h2", "arm_slave": "h2", "shaper": "h3"}
    for kind, host in where.items():
        ran = glob.glob(os.path.join(out, host, "*", kind, "summary.json"))
        c.check(len(ran) == 1, f"{kind} ran on {host} (its summary in {host}'s runs_dir: {len(ran)})")
        sec = glob.glob(os.path.join(out, host, "*", f"security_{kind}"))
        files = sorted(os.listdir(sec[0])) if len(sec) == 1 else []
        want = sorted(["identity_ca.pem", "permissions_ca.pem", "governance.p7s", f"{kind}_cert.pem",
                       f"{kind}_key.pem", f"{kind}_permissions.p7s"])
        c.check(files == want, f"{host} holds for {kind} only the shared files and its own identity: {files}")
    keys = [os.path.basename(k) for h in ("h1", "h2", "h3") for k in glob.glob(os.path.join(out, h, "*", "*", "*_key.pem"))]
    c.check(not any("ca" in k.split("_")[0] for k in keys) and not glob.glob(os.path.join(out, "h*", "*", "*", "ca")),
            f"no CA key on any host ({sorted(keys)})")
    import yaml
    for kind in ("master", "slave"):
        cfg = os.path.join(run, kind, "config.yaml")  # the node's resolved config, brought home
        sec = (yaml.safe_load(open(cfg)) or {}).get("security", {}) if os.path.isfile(cfg) else {}
        c.check(sec.get("enabled") is True and str(sec.get("dir", "")).endswith(f"security_{kind}"),
                f"{kind} ran with the secure profile on its host's folder ({sec})")
    return c.done()


def cmd_pairs_secure(args):
    c = Checker("pairs + --secure")
    out = fresh_dir(args.out)
    p, run = run_pairs(args, out, ["--secure"])
    c.check(p.returncode == 0, f"run.sh --secure with {len(PAIRS)} pairs: exit status {p.returncode} == 0")
    cas = set()
    for name in PAIRS:
        s = pair_summary(c, run, name)
        if s is None:
            continue
        check_run(c, s, TICKS, {"master", "slave", "shaper"})
        sec = os.path.join(run, "pairs", name, "security")
        other = [q for q in PAIRS if q != name]
        for role in ("master", "slave"):
            cfg = open(os.path.join(run, "pairs", name, role, "config.yaml")).read()
            c.check("enabled: true" in cfg and f'dir: "{sec}"' in cfg,
                    f"{name}: {role} ran with security enabled on {sec} (its config.yaml)")
        for role in ("master", "slave", "shaper"):
            cert = os.path.join(sec, f"{role}_cert.pem")
            subj = subprocess.run(["openssl", "x509", "-noout", "-subject", "-in", cert],
                                  capture_output=True, text=True).stdout
            c.check(f"OU = {name}," in subj or f"OU={name}," in subj, f"{name}: {role}'s identity names its pair ({subj.strip()})")
            perm = open(os.path.join(sec, f"{role}_permissions.xml")).read()
            c.check(f"e2e_opt_{name}/" in perm and not any(f"e2e_opt_{q}/" in perm for q in other),
                    f"{name}: {role}'s permissions name e2e_opt_{name}/ and no other pair's prefix")
        with open(os.path.join(sec, "identity_ca.pem"), "rb") as f:
            cas.add(f.read())
    c.check(len(cas) == 1, f"the pairs share the run's identity CA ({len(cas)} distinct)")
    return c.done()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=["pairs_shm", "pairs_external", "pairs_secure", "hosts_external"])
    add_common_args(ap)
    args = parse(ap)
    return {"pairs_shm": cmd_pairs_shm, "pairs_external": cmd_pairs_external,
            "pairs_secure": cmd_pairs_secure, "hosts_external": cmd_hosts_external}[args.mode](args)


if __name__ == "__main__":
    sys.exit(main())
