#!/usr/bin/python3
"""The same-host shared-memory transport (iceoryx) carries the data, and run.sh --shm says which
hops used it (CTest dds_shm_transport, label dds; run it under flock /tmp/teleop-dds.lock).

1. Ground truth, per sample: dds_latency_bench counts the samples Cyclone handed over on its
   network receive threads. With shared memory and KEEP_LAST, none of them (direct, and through
   the shaper, whose raw reader is then KEEP_LAST too: both hops); with shared memory and KEEP_ALL,
   all of them (Cyclone falls back to UDP); over loopback UDP, all of them (so the count can fail).
2. run.sh --shm: a short run exits 0 with its counts adding up, the summary's "transport" has all
   four hops (master -> shaper -> slave, slave -> shaper -> master) on shared memory, the shaper's
   raw readers report KEEP_LAST 256 with nothing missing, and RouDi is stopped afterwards. With
   --arm external all eight hops use shared memory (the four of the channel and each node's
   arm_state / arm_command with its driver).
3. A stalled shaper (SIGSTOP for STALL_S, far longer than its raw reader's STALL_DEPTH periods)
   while dds_feed sends at 1 kHz: over shared memory with KEEP_LAST the samples lost in the stall
   are counted in the shaper's summary (fwd.raw_reader.missing > 0, received + missing = sent);
   over UDP the same stall loses nothing, with KEEP_ALL (the default) and with KEEP_LAST on both
   ends alike (Cyclone's reliable writer keeps what the stopped reader has not acknowledged, whatever
   the depth, and the listener drains each retransmitted sample on arrival): the loss is iceoryx's.
Skipped (exit 77, the reason printed) where iox-roudi is missing, another RouDi runs on this host,
or RouDi cannot start here.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

SKIP = 77
STALL_DEPTH = 16      # the stalled shaper's --raw-keep-last (and the feed's KEEP_LAST)
STALL_S = 0.3         # 300 periods at 1 kHz: 19x the depth; the lease (1 s, loopback.xml) is far off:
                      # a stall of 1.0 s here lost the feed's writer and its last 1010 samples (stream restart)
STALL_COUNT = 3000    # samples the feed sends (3 s)
# A KEEP_ALL writer whose reliable reader stops acknowledging blocks once its history is full (about
# 0.65 s of this feed here: a SIGSTOP of 0.7 s made 2 of the feed's writes fail at a 10 ms limit). That
# back-pressure is how KEEP_ALL loses nothing, so the feed may block this long; a host stall on top of
# the SIGSTOP then delays the feed instead of failing it (CI, stop 27: exit 4 at 10 ms, a 0.4 s SIGSTOP).
# Measured: a 1.0 s SIGSTOP, no write failed, the longest write 303 ms.
FEED_MAX_BLOCKING_MS = 1000  # the most the DDS layer allows a writer (dds/src/writer.cpp)
# run.sh --arm external's stabilising keys and --rt-priority 40, as tests/e2e/e2e_run.py's external-arm
# run uses them (without, the loop went unstable under this VM's load: tests/e2e/e2e_options.py).
EXTERNAL_SETS = ["master.boundary_layer=0.05", "slave.boundary_layer=0.05", "safety.driver_deadline_periods=500"]


def skip(reason):
    print(f"SKIP: {reason}")
    sys.exit(SKIP)


def check(cond, what, failures):
    print(("ok:   " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


def bench(args, xml, keep_last, name):
    out = os.path.join(args.out, name)
    cmd = [args.bench, "--samples", "300", "--warmup", "100", "--domain", str(args.bench_domain),
           "--dds-config", xml, "--keep-last", str(keep_last), "--out", out, "--json", out + ".json"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        raise SystemExit(f"FAIL: dds_latency_bench ({name}) exited {p.returncode}")
    with open(out + ".json") as f:
        return json.load(f)


def stalled_shaper(args, xml, keep_last, name):
    """Shaper (raw reader KEEP_LAST keep_last, 0: KEEP_ALL) SIGSTOPped for STALL_S while dds_feed
    sends STALL_COUNT samples at 1 kHz; returns the shaper's fwd summary section."""
    import signal
    import time
    out = os.path.join(args.out, name)
    os.makedirs(out, exist_ok=True)
    yaml_path = os.path.join(out, "shaper.yaml")
    with open(yaml_path, "w") as f:
        f.write("run:\n  name: shm_stall\n  rate_hz: 1000\n"
                "channel:\n  forward: {process: constant, value_s: 0.0, loss: 0.0}\n"
                "  backward: {process: constant, value_s: 0.0, loss: 0.0}\n"
                f"dds:\n  domain: {args.bench_domain}\n  topic_prefix: shm_stall\n")
    shaper = os.path.join(args.build_dir, "channel_shaper", "channel_shaper")
    feed = os.path.join(os.path.dirname(args.bench), "dds_feed")
    with open(os.path.join(out, "shaper.log"), "w") as slog, open(os.path.join(out, "feed.log"), "w") as flog:
        sp = subprocess.Popen([shaper, "--config", yaml_path, "--out", os.path.join(out, "shaper"), "--duration", "60",
                               "--dds-config", xml, "--raw-keep-last", str(keep_last)], stderr=slog, stdout=slog)
        time.sleep(1.0)
        t0 = time.monotonic()
        fp = subprocess.Popen([feed, "--domain", str(args.bench_domain), "--prefix", "shm_stall", "--forward-only",
                               "--count", str(STALL_COUNT), "--keep-last", str(keep_last), "--dds-config", xml,
                               "--max-blocking-ms", str(FEED_MAX_BLOCKING_MS)],
                              stderr=flog, stdout=flog)
        time.sleep(1.5)  # matched (+0.2 s) and well into the sending
        sp.send_signal(signal.SIGSTOP)
        time.sleep(STALL_S)
        sp.send_signal(signal.SIGCONT)
        frc = fp.wait(timeout=60)
        feed_s = time.monotonic() - t0
        time.sleep(0.5)
        sp.send_signal(signal.SIGTERM)
        src = sp.wait(timeout=30)
    if frc != 0 or src != 0:
        raise SystemExit(f"FAIL: stall run {name}: dds_feed exited {frc}, channel_shaper {src} (logs in {out})")
    with open(os.path.join(out, "shaper", "summary.json")) as f:
        fwd = json.load(f)["fwd"]
    with open(os.path.join(out, "feed.log")) as f:
        longest = re.search(r"longest write ([0-9.]+) ms", f.read())
    fwd["feed_longest_write_ms"] = float(longest.group(1)) if longest else None
    print(f"{name}: feed took {feed_s:.2f} s, its longest write {fwd['feed_longest_write_ms']} ms; "
          f"shaper fwd received {fwd['received']}, raw_reader {fwd['raw_reader']}")
    return fwd


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", required=True)
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--bench", required=True, help="dds_latency_bench")
    ap.add_argument("--out", required=True)
    ap.add_argument("--bench-domain", type=int, default=216)
    ap.add_argument("--run-domain", type=int, default=217)
    args = ap.parse_args()
    roudi = os.path.join(args.repo, "launch_scripts", "roudi.sh")
    if shutil.which("iox-roudi") is None:
        skip("iox-roudi not installed (Debian package iceoryx; launch_scripts/setup.sh installs it)")
    if subprocess.run([roudi, "status"], capture_output=True).returncode == 0:
        skip("another RouDi already runs on this host (iceoryx 2.0 allows one per host)")
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    shm_xml = os.path.join(args.out, "shm.xml")
    subprocess.run([os.path.join(args.repo, "launch_scripts", "make_cyclonedds_xml.sh"), "--iface", "lo",
                    "--peer", "127.0.0.1", "--no-self", "--shm", "--out", shm_xml], check=True)
    udp_xml = os.path.join(args.repo, "config", "cyclonedds", "loopback.xml")
    failures = []

    # 1. per-sample ground truth
    rdir = os.path.join(args.out, "roudi")
    st = subprocess.run([roudi, "start", "--dir", rdir], capture_output=True, text=True)
    if st.returncode != 0:
        skip(f"RouDi cannot start here: {st.stderr.strip()}")
    try:
        shm = bench(args, shm_xml, 256, "shm_keep_last")
        shm_all = bench(args, shm_xml, 0, "shm_keep_all")
        stall_shm = stalled_shaper(args, shm_xml, STALL_DEPTH, "stall_shm_keep_last")
    finally:
        subprocess.run([roudi, "stop", "--dir", rdir], check=False)
    udp = bench(args, udp_xml, 256, "udp_keep_last")
    stall_udp = stalled_shaper(args, udp_xml, 0, "stall_udp_keep_all")
    stall_udp_kl = stalled_shaper(args, udp_xml, STALL_DEPTH, "stall_udp_keep_last")
    for hop in ("direct", "via_shaper"):
        r = shm[hop]
        check(r["received"] == 300 and r["on_network_thread"] == 0,
              f"shm, KEEP_LAST, {hop}: {r['received']}/300 received, {r['on_network_thread']} by a network thread "
              f"(want 300, 0)", failures)
    r = shm_all["direct"]
    check(r["received"] == 300 and r["on_network_thread"] == 300,
          f"shm enabled, KEEP_ALL, direct: {r['on_network_thread']}/{r['received']} by a network thread "
          "(Cyclone's UDP fallback; want 300/300)", failures)
    r = udp["direct"]
    check(r["received"] == 300 and r["on_network_thread"] == 300,
          f"loopback UDP, direct: {r['on_network_thread']}/{r['received']} by a network thread (want 300/300)",
          failures)

    # 3. the stalled shaper: counted loss over shared memory, none with KEEP_ALL over UDP
    rr = stall_shm["raw_reader"]
    check(rr["history"] == f"keep_last {STALL_DEPTH}" and rr["missing"] > 0 and rr["gaps"] >= 1,
          f"shm, KEEP_LAST {STALL_DEPTH}, shaper stalled {STALL_S} s: {rr['missing']} missing in {rr['gaps']} gap(s) "
          "counted (want > 0)", failures)
    check(stall_shm["received"] + rr["missing"] == STALL_COUNT,
          f"shm stall: received {stall_shm['received']} + missing {rr['missing']} = {STALL_COUNT} sent", failures)
    rr = stall_udp_kl["raw_reader"]
    check(rr["history"] == f"keep_last {STALL_DEPTH}" and rr["missing"] == 0 and stall_udp_kl["received"] == STALL_COUNT,
          f"UDP, KEEP_LAST {STALL_DEPTH}, shaper stalled {STALL_S} s: received {stall_udp_kl['received']}/{STALL_COUNT}, "
          f"missing {rr['missing']} (want all, 0: reliable UDP retransmits)", failures)
    rr = stall_udp["raw_reader"]
    check(rr["history"] == "keep_all" and rr["missing"] == 0 and stall_udp["received"] == STALL_COUNT,
          f"UDP, KEEP_ALL, shaper stalled {STALL_S} s: received {stall_udp['received']}/{STALL_COUNT}, "
          f"missing {rr['missing']}, stream restarts {stall_udp['stream']['restarts']} (want all, 0, 0; "
          f"the feed's longest write {stall_udp['feed_longest_write_ms']} ms)",
          failures)

    # 2. run.sh --shm
    run_dir = os.path.join(args.out, "run")
    p = subprocess.run([os.path.join(args.repo, "launch_scripts", "run.sh"), "--shm", "--duration", "3",
                        "--set", "run.window_s=1", "--set", f"dds.domain={args.run_domain}", "--no-build",
                        "--no-plot", "--build-dir", args.build_dir, "--out", run_dir],
                       capture_output=True, text=True, timeout=120, env={k: v for k, v in os.environ.items()
                                                                        if k != "CYCLONEDDS_URI"})
    print(p.stdout[-3000:], p.stderr[-2000:])
    check(p.returncode == 0, f"run.sh --shm exit status {p.returncode} (want 0)", failures)
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    check(summary.get("counts_check", {}).get("ok") is True, "run.sh --shm: counts_check ok", failures)
    tr = summary.get("transport", {})
    check(tr.get("requested") == "shm", f"summary transport.requested = {tr.get('requested')} (want shm)", failures)
    hops = {(h["topic"], h["writer"], h["reader"]): h for h in tr.get("hops", [])}
    want = [("teleop/master_state", "master", "shaper"), ("teleop/master_state_delayed", "shaper", "slave"),
            ("teleop/env_estimate", "slave", "shaper"), ("teleop/env_estimate_delayed", "shaper", "master")]
    for key in want:
        h = hops.get(key)
        check(h is not None and h["transport"] == "shm",
              f"hop {key[0]} {key[1]} -> {key[2]}: {h and h['transport']} "
              f"{h and h['blocked_by']} (want shm)", failures)
    for d in ("fwd", "bwd"):
        rr = summary.get("shaper", {}).get(d, {}).get("raw_reader", {})
        check(rr.get("history") == "keep_last 256" and rr.get("missing") == 0,
              f"run.sh --shm: shaper {d} raw reader {rr} (want keep_last 256, none missing)", failures)
    check(subprocess.run([roudi, "status"], capture_output=True).returncode == 2,
          "RouDi stopped after run.sh --shm", failures)

    # 4. run.sh --shm --arm external: all eight hops on shared memory (the channel's and the arm drivers')
    ext_dir = os.path.join(args.out, "run_external")
    cmd = [os.path.join(args.repo, "launch_scripts", "run.sh"), "--shm", "--arm", "external", "--rt-priority", "40",
           "--duration", "3",
           "--set", "run.window_s=1", "--set", f"dds.domain={args.run_domain}", "--no-build", "--no-plot",
           "--build-dir", args.build_dir, "--out", ext_dir]
    for kv in EXTERNAL_SETS:
        cmd += ["--set", kv]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120,
                       env={k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"})
    print(p.stdout[-2500:], p.stderr[-2000:])
    check(p.returncode == 0, f"run.sh --shm --arm external exit status {p.returncode} (want 0)", failures)
    with open(os.path.join(ext_dir, "summary.json")) as f:
        hops = {(h["topic"], h["writer"], h["reader"]): h for h in json.load(f).get("transport", {}).get("hops", [])}
    for key in want:
        h = hops.get(key)
        check(h is not None and h["transport"] == "shm", f"--arm external: hop {key[0]} {key[1]} -> {key[2]}: "
              f"{h and h['transport']} (want shm)", failures)
    for side in ("master", "slave"):
        for key in ((f"teleop/{side}/arm_command", side, f"arm_{side}"), (f"teleop/{side}/arm_state", f"arm_{side}", side)):
            h = hops.get(key)
            check(h is not None and h["transport"] == "shm",
                  f"--arm external: hop {key[0]} {key[1]} -> {key[2]}: {h and h['transport']} {h and h.get('blocked_by')} "
                  "(want shm: the arm drivers' hops too)", failures)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
