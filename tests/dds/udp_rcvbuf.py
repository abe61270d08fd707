#!/usr/bin/python3
"""The runtime's Cyclone configs ask for UDP receive buffers sized for 10 kHz and the processes
get them (CTest dds_udp_rcvbuf, label dds; run it under flock /tmp/teleop-dds.lock).

1. The configs carry Internal/SocketReceiveBufferSize max >= 4 MiB with min "default"
   (config/cyclonedds/loopback.xml, and make_cyclonedds_xml.sh's renderings for several hosts
   and for shared memory). Why 4 MiB: the kernel doubles the request (8 MiB); a loopback datagram
   costs ~1.3 KB of it, so it holds ~6500 datagrams, 0.33 s of the shaper's 20 000 datagrams/s at
   10 kHz, above this VM's host stalls (10-75 ms). Cyclone's own default asks for 1 MiB (2 MiB:
   82 ms of the shaper's datagrams at 10 kHz).
2. A short run.sh (1 kHz, 3 s): every process exits 0, the counts check holds, and each
   process's log reports the receive buffers its own UDP sockets really have
   (node_common/udp_buffers.hpp, read back from the kernel): at least twice
   min(4 MiB, net.core.rmem_max).
3. The same run has `--cpus M/S/-` (master and slave on different CPUs where the host has two): while
   it runs, every thread of the master and of the slave is allowed only its CPU, the shaper's what
   this test was allowed.
A 10 kHz run is not part of the test: on this shared 2-vCPU VM its counts check does not hold
reliably (with --rt-priority the shaper's receive thread is starved; README, "Benchmarks"); it is
measured by bench/rates.sh instead.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

MIN_REQUEST = 4 * 1024 * 1024
NS = "{https://cdds.io/config}"
UNITS = {"B": 1, "kB": 1024, "KiB": 1024, "MB": 1 << 20, "MiB": 1 << 20, "GB": 1 << 30, "GiB": 1 << 30}
DURATION = "3"


def check(cond, what, failures):
    print(("ok:   " if cond else "FAIL: ") + what, flush=True)
    if not cond:
        failures.append(what)


def size_bytes(text):
    m = re.fullmatch(r"\s*(\d+)\s*([A-Za-z]+)\s*", text or "")
    return int(m.group(1)) * UNITS[m.group(2)] if m and m.group(2) in UNITS else None


def rcvbuf_of(xml_text):
    """(min, max) attributes of Domain/Internal/SocketReceiveBufferSize, or None."""
    root = ET.fromstring(xml_text)
    el = root.find(f"{NS}Domain/{NS}Internal/{NS}SocketReceiveBufferSize")
    return None if el is None else (el.get("min"), el.get("max"))


def check_config(name, xml_text, failures):
    got = rcvbuf_of(xml_text)
    check(got is not None, f"{name}: Domain/Internal/SocketReceiveBufferSize present", failures)
    if got is None:
        return
    lo, hi = got
    check(lo == "default", f"{name}: min={lo!r} is 'default' (a host with a lower rmem_max still runs)", failures)
    b = size_bytes(hi)
    check(b is not None and b >= MIN_REQUEST, f"{name}: max={hi!r} >= {MIN_REQUEST} bytes", failures)


def rendered(repo, *args):
    p = subprocess.run([os.path.join(repo, "launch_scripts", "make_cyclonedds_xml.sh"), *args],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"FAIL: make_cyclonedds_xml.sh {' '.join(args)}: {p.stderr}")
    return p.stdout


def check_configs(repo, failures):
    with open(os.path.join(repo, "config", "cyclonedds", "loopback.xml")) as f:
        check_config("loopback.xml", f.read(), failures)
    check_config("make_cyclonedds_xml.sh (two hosts)",
                 rendered(repo, "--iface", "127.0.0.1", "--peer", "10.0.0.2"), failures)
    check_config("make_cyclonedds_xml.sh --shm",
                 rendered(repo, "--iface", "lo", "--peer", "127.0.0.1", "--no-self", "--shm"), failures)


def buffer_line(log_path):
    """(sockets, min_bytes) from a process log's 'UDP receive buffers' line, or None."""
    try:
        with open(log_path, errors="replace") as f:
            text = f.read()
    except OSError:
        return None
    m = re.search(r"UDP receive buffers: (\d+) socket\(s\), (\d+)-(\d+) bytes", text)
    return (int(m.group(1)), int(m.group(2))) if m else None


BINARY = {"master": b"master_node", "slave": b"slave_node", "shaper": b"channel_shaper"}


def thread_cpus(out, role):
    """{Cpus_allowed_list of each thread} of the running process of `role` in run folder `out`, or None.
    Only the node binary itself counts: for a few ms the same argv belongs to `taskset`, which run.sh
    execs first and which is not pinned until it pins itself and execs the node."""
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
            if os.path.join(out, role).encode() not in argv or b"--out" not in argv:
                continue
            if os.path.basename(argv[0]) != BINARY[role]:
                continue
            cpus = set()
            for tid in os.listdir(f"/proc/{pid}/task"):
                with open(f"/proc/{pid}/task/{tid}/status") as f:
                    cpus |= {line.split()[1] for line in f if line.startswith("Cpus_allowed_list:")}
            return cpus
        except OSError:
            continue
    return None


def check_run(args, failures):
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    cmd = [os.path.join(args.repo, "launch_scripts", "run.sh"), "config/case1_sine.yaml", "--duration", DURATION,
           "--out", out, "--build-dir", args.build_dir, "--no-build", "--no-plot", "--set", "run.window_s=2",
           "--set", f"dds.domain={args.domain}", "--set", "dds.topic_prefix=rcvbuf"]
    ncpu = os.cpu_count() or 1
    master_cpu, slave_cpu = str(min(1, ncpu - 1)), "0"
    cmd += ["--cpus", f"{master_cpu}/{slave_cpu}/-"]
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.Popen(cmd, cwd="/")
    seen = {}
    while p.poll() is None and len(seen) < 3:  # each process's thread affinities, once all three run
        for role in ("master", "slave", "shaper"):
            if role not in seen:
                cpus = thread_cpus(out, role)
                if cpus:
                    seen[role] = cpus
        time.sleep(0.2)
    rc = p.wait()
    with open("/proc/self/status") as f:  # unpinned: the shaper keeps the mask it was started with
        everything = next(line.split()[1] for line in f if line.startswith("Cpus_allowed_list:"))
    for role, want in (("master", {master_cpu}), ("slave", {slave_cpu}), ("shaper", {everything})):
        check(seen.get(role) == want, f"{role}: its threads' CPUs {seen.get(role)} == {want} (--cpus)", failures)
    check(rc == 0, f"run.sh exit status {rc} == 0", failures)
    try:
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        check(False, f"merged summary readable ({e})", failures)
        return
    cc = s.get("counts_check", {})
    check(bool(cc.get("ok")), f"counts check ok (fwd {cc.get('fwd')}, bwd {cc.get('bwd')})", failures)
    with open("/proc/sys/net/core/rmem_max") as f:
        want = 2 * min(MIN_REQUEST, int(f.read()))
    for name, log in (("master", "master/node.log"), ("slave", "slave/node.log"), ("shaper", "shaper.log")):
        got = buffer_line(os.path.join(out, log))
        check(got is not None and got[0] > 0 and got[1] >= want,
              f"{name}: its UDP sockets' receive buffers {got} (sockets, smallest bytes) >= {want}", failures)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", required=True)
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--domain", type=int, required=True)
    args = ap.parse_args()
    failures = []
    check_configs(args.repo, failures)
    check_run(args, failures)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
