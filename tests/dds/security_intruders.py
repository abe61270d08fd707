#!/usr/bin/python3
"""The secure DDS profile keeps intruders off the delayed forward topic (README "Secure profile").

  security_intruders.py --repo R --shaper EXE --intruder EXE --reader EXE --out DIR --domain N

With security.enabled, the real channel_shaper relays a legitimate master stream (dds_intruder
with the master identity on <prefix>/master_state, q_m amplitude 0.01 rad) to a reader with the
slave identity (dds_probe_reader, the slave's QoS) on <prefix>/master_state_delayed, while these
publish plausible samples (amplitude 0.2 rad, issue 6's 0.21 rad figure) on that same topic:
  plain        no DDS Security at all;
  rogue        a complete second make_security.sh folder (its own CAs, an identity named shaper,
               permissions granting the delayed topics): self-consistent, but not our CA;
  wrong_perms  our valid master identity and its real permissions (no grant for the topic: Cyclone
               refuses already the topic, which needs a publish or subscribe grant);
  forged       our valid master identity with permissions granting the topic, signed by the rogue
               permissions CA (passes its own local checks, so only the remote checks stop it);
  control      our valid shaper identity (allowed to write the topic): its samples must arrive,
               which shows the reader would have counted an intruder's.
Checks: the reader gets nothing from plain, rogue, forged (none of them ever matches anyone) and
wrong_perms (refused locally: "Not Allowed By Security"); the shaper's stream arrives
in full (every sample it released, at least 98 % of the master's); no sample from the intruders'
0.2 rad range arrives through anyone but the control; make_security.sh is idempotent.
"""

import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import time

PREFIX = "sectest"
RATE = 500
DURATION_S = 8.0       # the shaper's run; the master writes 6 s of it
MASTER_COUNT = 3000    # 6 s at 500 Hz
INTRUDER_COUNT = 2500  # 5 s at 500 Hz
LEAD_S = 6.0           # secure participants need ~0.3 s each to match; start well after


class Checker:
    def __init__(self):
        self.failures = []

    def check(self, ok, what):
        print(f"  [{'ok' if ok else 'FAIL'}] {what}")
        if not ok:
            self.failures.append(what)


def digest_folder(path):
    out = {}
    for root, _, files in os.walk(path):
        for f in sorted(files):
            p = os.path.join(root, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, path)] = hashlib.sha256(fh.read()).hexdigest()
    return out


def make_security(repo, out, domain):
    subprocess.run([os.path.join(repo, "launch_scripts/make_security.sh"), "--out", out, "--prefix", PREFIX,
                    "--domain", str(domain)], check=True)


def forge_permissions(rogue, out_dir):
    """The rogue shaper's grant (publish the delayed topics) for subject CN=master, signed by the rogue CA."""
    with open(os.path.join(rogue, "shaper_permissions.xml")) as f:
        xml = f.read()
    with open(os.path.join(rogue, "master_permissions.xml")) as f:
        master_subject = f.read().split("<subject_name>")[1].split("</subject_name>")[0]
    shaper_subject = xml.split("<subject_name>")[1].split("</subject_name>")[0]
    xml = xml.replace(shaper_subject, master_subject).replace('grant name="shaper"', 'grant name="master"')
    os.makedirs(out_dir, exist_ok=True)
    src = os.path.join(out_dir, "master_permissions.xml")
    with open(src, "w") as f:
        f.write(xml)
    p7s = os.path.join(out_dir, "master_permissions.p7s")
    subprocess.run(["openssl", "smime", "-sign", "-in", src, "-text", "-out", p7s, "-signer",
                    os.path.join(rogue, "permissions_ca.pem"), "-inkey", os.path.join(rogue, "ca/permissions_ca_key.pem")],
                   check=True)
    return p7s


def start(cmd, log):
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=open(log, "w"), text=True)


def finish(name, proc, timeout):
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
        print(f"{name}: killed after {timeout} s")
    line = out.strip().splitlines()[-1] if out.strip() else "{}"
    try:
        res = json.loads(line)
    except json.JSONDecodeError:
        res = {}
    print(f"{name}: exit {proc.returncode}: {line}")
    return proc.returncode, res


def main():
    ap = argparse.ArgumentParser()
    for a in ("--repo", "--shaper", "--intruder", "--reader", "--out"):
        ap.add_argument(a, required=True)
    ap.add_argument("--domain", type=int, required=True)
    args = ap.parse_args()
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    c = Checker()

    sec, rogue = os.path.join(out, "sec"), os.path.join(out, "rogue")
    make_security(args.repo, sec, args.domain)
    before = digest_folder(sec)
    make_security(args.repo, sec, args.domain)
    c.check(digest_folder(sec) == before, "make_security.sh run twice leaves every file unchanged")
    make_security(args.repo, rogue, args.domain)
    forged = forge_permissions(rogue, os.path.join(out, "forged"))

    start_ns = time.time_ns() + int(LEAD_S * 1e9)
    delayed = f"{PREFIX}/master_state_delayed"
    d = ["--domain", str(args.domain)]
    procs = {}
    procs["shaper"] = start(
        [args.shaper, "--config", os.path.join(args.repo, "config/case1_sine.yaml"), "--out", os.path.join(out, "shaper"),
         "--start-at-ns", str(start_ns), "--duration", str(DURATION_S), "--set", "run.window_s=1",
         "--set", f"dds.domain={args.domain}", "--set", f"dds.topic_prefix={PREFIX}",
         "--set", "security.enabled=true", "--set", f"security.dir={sec}",
         "--set", "channel.forward.process=constant", "--set", "channel.forward.value_s=0.05",
         "--set", "channel.backward.process=constant", "--set", "channel.backward.value_s=0.05"],
        os.path.join(out, "shaper.log"))
    procs["reader"] = start([args.reader, *d, "--topic", delayed, "--security-dir", sec, "--identity", "slave",
                             "--duration", str(LEAD_S + DURATION_S + 1.0)], os.path.join(out, "reader.log"))
    common = [*d, "--rate", str(RATE), "--start-at-ns", str(start_ns), "--match-wait", "3"]
    procs["master"] = start([args.intruder, *common, "--topic", f"{PREFIX}/master_state", "--count", str(MASTER_COUNT),
                             "--amplitude", "0.01", "--security-dir", sec, "--identity", "master"],
                            os.path.join(out, "master.log"))
    intr = [args.intruder, *common, "--topic", delayed, "--count", str(INTRUDER_COUNT), "--amplitude", "0.2"]
    intruders = {
        "plain": [],
        "rogue": ["--security-dir", rogue, "--identity", "shaper"],
        "wrong_perms": ["--security-dir", sec, "--identity", "master"],
        "forged": ["--security-dir", sec, "--identity", "master", "--permissions-ca", os.path.join(rogue, "permissions_ca.pem"),
                   "--governance", os.path.join(rogue, "governance.p7s"), "--permissions", forged],
        "control": ["--security-dir", sec, "--identity", "shaper"],
    }
    for name, extra in intruders.items():
        procs[name] = start(intr + extra, os.path.join(out, f"{name}.log"))

    wait_s = LEAD_S + DURATION_S + 20.0
    res = {name: finish(name, p, wait_s) for name, p in procs.items()}
    shaper_rc, _ = res["shaper"]
    with open(os.path.join(out, "shaper.log")) as f:
        lines = [l for l in f.read().splitlines() if l.strip()]
    print(f"shaper log ({len(lines)} lines, in {out}/shaper.log), first 3:", *lines[:3], sep="\n  ")
    summary = {}
    if os.path.exists(os.path.join(out, "shaper/summary.json")):
        with open(os.path.join(out, "shaper/summary.json")) as f:
            summary = json.load(f)

    c.check(shaper_rc == 0, f"channel_shaper with the secure profile exited 0 (got {shaper_rc})")
    m_rc, m = res["master"]
    c.check(m_rc == 0 and m.get("written") == MASTER_COUNT and m.get("matched_max", 0) >= 1,
            f"the master (identity master) matched the shaper and wrote {MASTER_COUNT} samples "
            f"(wrote {m.get('written')}, matched {m.get('matched_max')})")
    r_rc, r = res["reader"]
    by = r.get("by_participant", {})
    c.check(r_rc == 0 and r.get("created"), "the slave-side reader (identity slave) ran")
    got = {name: by.get(res[name][1].get("guid", "-"), {}).get("count", 0) for name in intruders}
    for name in ("plain", "rogue", "forged"):
        rc, j = res[name]
        c.check(rc == 0 and j.get("created") and j.get("written") == INTRUDER_COUNT,
                f"{name}: its participant and writer exist and it wrote {INTRUDER_COUNT} samples (wrote {j.get('written')})")
        c.check(j.get("matched_max") == 0, f"{name}: no reader ever matched its writer (max {j.get('matched_max')})")
        c.check(got[name] == 0, f"{name}: the slave-side reader received 0 of its samples (got {got[name]})")
    rc, j = res["wrong_perms"]
    c.check(rc == 4 and not j.get("created") and "Not Allowed By Security" in j.get("error", ""),
            f"wrong_perms: its topic or writer is refused with 'Not Allowed By Security' (exit {rc}, {j.get('error')})")
    c.check(got["wrong_perms"] == 0, f"wrong_perms: the reader received 0 of its samples (got {got['wrong_perms']})")
    c_rc, cj = res["control"]
    c.check(c_rc == 0 and got["control"] >= 0.98 * INTRUDER_COUNT,
            f"control (identity shaper, allowed): the reader received its samples ({got['control']} of {cj.get('written')})")

    intruder_guids = {res[n][1].get("guid") for n in intruders}
    others = {g: v for g, v in by.items() if g not in intruder_guids}
    released = summary.get("fwd", {}).get("released", -1)
    c.check(len(others) == 1, f"apart from the control, samples came from exactly one participant, the shaper ({len(others)})")
    shaper_count = sum(v["count"] for v in others.values())
    q_max = max([v["q_abs_max"] for v in others.values()] or [0.0])
    c.check(shaper_count == released and shaper_count >= 0.98 * MASTER_COUNT,
            f"the shaper's legitimate stream arrived: {shaper_count} samples, released {released}, master wrote {MASTER_COUNT}")
    c.check(q_max <= 0.0101, f"every sample outside the control has |q_m| <= 0.01 rad, the master's range (max {q_max:.4g})")

    if c.failures:
        print(f"FAILED: {len(c.failures)} check(s); files in {out}")
        return 1
    print(f"all checks passed; files in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
