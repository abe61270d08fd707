"""launch_scripts/lib/hosts_file.py: the hosts file's schema errors name the key, the defaults, the
domain's UDP ports, and the clock offset measured through a reach command (a fake host whose clock
runs 50 ms ahead)."""

import json
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.realpath(os.path.join(HERE, "..", ".."))
HELPER = os.path.join(REPO, "launch_scripts", "lib", "hosts_file.py")
CONFIG = os.path.join(REPO, "config", "case1_sine.yaml")
sys.path.insert(0, os.path.join(HERE, "..", "..", "launch_scripts", "lib"))
import hosts_file as hf  # noqa: E402

GOOD = """
hosts:
  a: {address: 10.0.0.1, reach: "ssh -p 2222 lab@a"}
  b: {address: lab-b.example, iface: eth1, repo: /srv/teleop, build_dir: /opt/build}
roles: {master: a, slave: b, shaper: a}
"""

# A host for Session: answers every clock question with its own clock + 50 ms, ignores the rest.
FAKE_HOST = textwrap.dedent("""
    import sys, time
    for line in sys.stdin:
        if "EPOCHREALTIME" in line:
            ns = time.time_ns() + 50_000_000
            print(f"{ns // 10**9}.{(ns % 10**9) // 1000:06d}", flush=True)
        elif line.startswith("exit"):
            break
""")


class HostsFileTest(unittest.TestCase):
    def load(self, text):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write(text)
        self.addCleanup(os.unlink, f.name)
        return hf.load_hosts(f.name, "/home/me/teleop")

    def error(self, text):
        with self.assertRaises(hf.HostsError) as e:
            self.load(text)
        return str(e.exception)

    def test_defaults_and_reach(self):
        p = self.load(GOOD)
        a, b = p["hosts"]["a"], p["hosts"]["b"]
        self.assertEqual(a["reach"], ["ssh", "-p", "2222", "lab@a"])
        self.assertEqual(a["iface"], "10.0.0.1")
        self.assertEqual(a["repo"], "/home/me/teleop")
        self.assertEqual(a["build_dir"], "/home/me/teleop/build")
        self.assertEqual(a["runs_dir"], "/home/me/teleop/runs/remote")
        self.assertEqual(b["reach"], ["ssh", "-o", "BatchMode=yes", "b"])
        self.assertEqual(b["build_dir"], "/opt/build")
        self.assertEqual(p["max_clock_offset_ms"], 1.0)
        self.assertEqual(hf.peers_of(p, "master"), ["lab-b.example"])
        self.assertEqual(hf.peers_of(p, "slave"), ["10.0.0.1"])

    def test_external_arms_need_the_driver_on_the_nodes_hosts_only(self):
        host = {"repo": "/r", "build_dir": "/b"}

        def probed(roles, external):
            return [ln.split("[ -x ")[1].split(" ]")[0] for ln in hf.probe_script(host, roles, "c.yaml", external)
                    if ln.startswith("[ -x ")]
        self.assertEqual(probed(["master", "shaper"], False), ["/b/master_node/master_node",
                                                               "/b/channel_shaper/channel_shaper"])
        self.assertIn("/b/fake_arm_driver/fake_arm_driver", probed(["slave"], True))
        self.assertIn("/b/fake_arm_driver/fake_arm_driver", probed(["master", "shaper"], True))
        self.assertEqual(probed(["shaper"], True), ["/b/channel_shaper/channel_shaper"])

    def test_errors_name_the_key(self):
        self.assertIn("hosts.a.address: required", self.error("hosts: {a: {iface: eth0}}\nroles: {master: a}"))
        self.assertIn("hosts.a: unknown key 'adress'", self.error("hosts: {a: {adress: 1.2.3.4}}\nroles: {master: a}"))
        self.assertIn("roles.shaper: 'c' is not a host", self.error(GOOD.replace("shaper: a", "shaper: c")))
        self.assertIn("roles.slave: required", self.error(GOOD.replace("slave: b, ", "")))
        self.assertIn("all three on host 'a'", self.error(GOOD.replace("slave: b", "slave: a")))
        self.assertIn("hosts.b.iface: required", self.error(GOOD.replace("iface: eth1, ", "")))
        self.assertIn("hosts.b.repo: must be an absolute path", self.error(GOOD.replace("/srv/teleop", "srv")))
        self.assertIn("max_clock_offset_ms: must be a finite positive", self.error(GOOD + "max_clock_offset_ms: -1\n"))
        self.assertIn("hosts.a.reach", self.error(GOOD.replace('"ssh -p 2222 lab@a"', "[]")))

    def test_addresses_must_be_valid_and_each_hosts_own(self):
        for bad in ("999.1.1.1", "10.0.0.256", "1.2.3", "01.2.3.4", "a..b", "-lab", "lab-.example"):
            self.assertIn(f"hosts.a.address: '{bad}' is not a valid IPv4 address (four numbers 0..255) or host name",
                          self.error(GOOD.replace("address: 10.0.0.1", f"address: '{bad}', iface: eth0")))
        self.assertIn("hosts.a.iface: '999.0.0.1' is not a valid IPv4 address",
                      self.error(GOOD.replace("address: 10.0.0.1", "address: 10.0.0.1, iface: 999.0.0.1")))
        self.assertIn("hosts.b.address: '10.0.0.1' is also host 'a''s: each host needs its own address",
                      self.error(GOOD.replace("address: lab-b.example", "address: 10.0.0.1")))
        self.assertIn("hosts.b.address: 'lab.example' is also host 'a''s",
                      self.error(GOOD.replace("address: 10.0.0.1", "address: lab.example, iface: eth0")
                                     .replace("address: lab-b.example", "address: lab.example")))
        # Several "hosts" that are this machine (the e2e tests' loopback hosts) share 127.0.0.1.
        p = self.load(GOOD.replace("10.0.0.1", "127.0.0.1").replace("address: lab-b.example", "address: 127.0.0.1"))
        self.assertEqual(p["hosts"]["b"]["address"], "127.0.0.1")
        self.assertEqual(self.load(GOOD.replace("10.0.0.1", "10.0.0.255"))["hosts"]["a"]["address"], "10.0.0.255")

    def test_domain_ports_and_overrides(self):
        self.assertEqual(hf.cyclone_ports(0), (7400, 7511))
        self.assertEqual(hf.cyclone_ports(207), (59150, 59261))
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write("run: {duration_s: 20}\ndds: {domain: 5}\n")
        self.addCleanup(os.unlink, f.name)
        self.assertEqual(hf.run_parameters(f.name, ["dds.domain=9", "dds.domain=12"], None), (12, 20))
        self.assertEqual(hf.run_parameters(f.name, [], "8")[1], 8.0)
        with self.assertRaises(hf.HostsError) as e:
            hf.run_parameters(f.name, ["dds.domain=240"], None)
        self.assertIn("dds.domain", str(e.exception))

    def test_udp_ports_from_proc(self):
        text = ("  sl  local_address rem_address   st tx_queue rx_queue\n"
                "  12: 00000000:E70E 00000000:0000 07 00000000:00000000\n"
                "  40: 0100007F:1CE8 00000000:0000 07 00000000:00000000\n")
        self.assertEqual(hf.udp_ports_bound(text), {0xE70E, 7400})

    def test_clock_offset_through_a_reach_command(self):
        s = hf.Session([sys.executable, "-c", FAKE_HOST], timeout_s=10)
        c = hf.measure_clock(s, 8)
        s.close()
        self.assertLessEqual(abs(c["offset_ms"] - 50.0), c["uncertainty_ms"] + 0.01, c)
        self.assertGreater(c["rtt_ms"], 0.0)
        self.assertIn("may exceed max_clock_offset_ms 1", hf.clock_problem(c, 1.0))
        self.assertEqual(hf.clock_problem(c, 50.0 + 2 * c["uncertainty_ms"] + 0.01), "")

    def test_a_silent_host_times_out(self):
        s = hf.Session([sys.executable, "-c", "import time; time.sleep(30)"], timeout_s=0.5)
        with self.assertRaises(hf.HostsError) as e:
            s.readline()
        self.assertIn("no answer within 0.5 s", str(e.exception))
        s.abort()


# Two "hosts" on this machine: the reach command `env` runs the probe here (as the audit did).
LOCAL = f"""
hosts:
  a: {{address: 127.0.0.1, reach: [env], repo: {REPO}}}
  b: {{address: 127.0.0.2, reach: [env], repo: {REPO}}}
roles: {{master: a, slave: b, shaper: a}}
"""


class NumbersAndDomainTest(unittest.TestCase):
    """Bad numbers are refused naming the key or option (no traceback, nothing non-finite in
    HOSTS.json), and dds.domain is read as the nodes read it (YAML 1.2: 010 is ten; --set maps)."""

    def tmp(self, text, suffix=".yaml"):
        with tempfile.NamedTemporaryFile("w", suffix=suffix, delete=False) as f:
            f.write(text)
        self.addCleanup(os.unlink, f.name)
        return f.name

    def helper(self, mode, hosts_text, *args, config=CONFIG):
        r = subprocess.run([sys.executable, HELPER, mode, self.tmp(hosts_text), "--repo", REPO, "--config", config,
                            *args], capture_output=True, text=True, timeout=120)
        self.assertNotIn("Traceback", r.stderr)
        return r

    def plan_vars(self, *args, **kw):
        r = self.helper("plan", LOCAL, *args, **kw)
        self.assertEqual(r.returncode, 0, r.stderr)
        return dict(line.split("=", 1) for line in r.stdout.splitlines() if "=" in line and "(" not in line)

    def load_error(self, text):
        with self.assertRaises(hf.HostsError) as e:
            hf.load_hosts(self.tmp(text), REPO)
        return str(e.exception)

    def test_non_finite_clock_bound_in_the_hosts_file(self):
        for v in (".inf", "-.inf", ".nan", ".NaN", "0", "-1", "'1'", "true"):
            self.assertIn("max_clock_offset_ms: must be a finite positive number of ms",
                          self.load_error(LOCAL + f"max_clock_offset_ms: {v}\n"), v)
        r = self.helper("plan", LOCAL + "max_clock_offset_ms: .inf\n")
        self.assertEqual(r.returncode, 1)
        self.assertIn("max_clock_offset_ms: must be a finite positive number of ms (got inf)", r.stderr)

    def test_hosts_file_numbers_as_yaml_1_2(self):
        def bound(v):
            return hf.load_hosts(self.tmp(LOCAL + f"max_clock_offset_ms: {v}\n"), REPO)["max_clock_offset_ms"]
        self.assertEqual(bound("010"), 10.0)  # PyYAML's YAML 1.1: octal 8
        self.assertEqual(bound("1e1"), 10.0)  # YAML 1.1: the string '1e1'
        self.assertEqual(bound("2.5"), 2.5)
        self.assertIn("duplicate key 'max_clock_offset_ms'",
                      self.load_error(LOCAL + "max_clock_offset_ms: 5\nmax_clock_offset_ms: 1\n"))

    def test_numeric_options_are_range_checked(self):
        cases = [("check", "--rounds", "0"), ("check", "--rounds", "-3"), ("check", "--rounds", "1.5"),
                 ("check", "--rounds", "1001"), ("check", "--timeout", "nan"), ("check", "--timeout", "-1"),
                 ("check", "--timeout", "0"), ("check", "--timeout", "inf"),
                 ("plan", "--max-clock-offset-ms", "inf"), ("plan", "--max-clock-offset-ms", "nan"),
                 ("plan", "--max-clock-offset-ms", "0"), ("plan", "--max-clock-offset-ms", "-2"),
                 ("plan", "--duration", "nan"), ("plan", "--duration", "0"), ("plan", "--duration", "abc"),
                 ("plan", "--duration", "2e6")]
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "hosts.json")
            for mode, opt, v in cases:
                r = self.helper(mode, LOCAL, opt, v, "--out", out)
                self.assertEqual(r.returncode, 1, (opt, v, r.stderr))
                self.assertRegex(r.stderr, f"^hosts_file.py: usage error: {opt} must be .*\\(got '{v}'\\)", (opt, v))
                self.assertFalse(os.path.exists(out), (opt, v))

    def test_hosts_json_is_strict_json(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "hosts.json")
            r = self.helper("check", LOCAL, "--rounds", "2", "--max-clock-offset-ms", "1e3", "--out", out)
            self.assertIn(r.returncode, (0, 1), r.stderr)  # 1: this checkout's uncommitted changes, say

            def refuse(c):
                raise ValueError(c)
            with open(out) as f:
                report = json.load(f, parse_constant=refuse)
        self.assertEqual(report["max_clock_offset_ms"], 1000.0)
        self.assertEqual(sorted(report["hosts"]), ["a", "b"])
        self.assertEqual(report["hosts"]["a"]["rounds"], 2)

    def test_domain_as_the_nodes_read_it(self):
        cfg = self.tmp("run: {duration_s: 20}\ndds: {domain: 5, topic_prefix: t}\n")

        def domain(*sets, config=cfg):
            return hf.run_parameters(config, list(sets), None)[0]
        self.assertEqual(domain("dds.domain=010"), 10)   # yaml-cpp and the reader: decimal
        self.assertEqual(domain(" dds.domain = +07"), 7)
        self.assertEqual(domain("dds={domain: 7}"), 7)    # a map for the section
        self.assertEqual(domain("dds={topic_prefix: x}"), 5)  # merged key by key: the domain stays
        self.assertEqual(domain("dds.domain=12", "dds={topic_prefix: x}"), 12)
        self.assertEqual(domain("dds.domain=!!int 9"), 9)
        self.assertEqual(domain(config=self.tmp("dds:\n  domain: 010\n")), 10)
        self.assertEqual(domain(config=self.tmp("dds:\n")), 0)
        self.assertEqual(domain("dds.domain=3", config=self.tmp("{}\n")), 3)
        for sets, msg in ((["dds.domain='7'"], "dds.domain: expected an integer, got the string '7'"),
                          (["dds.domain=!!str 7"], "dds.domain: expected an integer, got the string '7'"),
                          (["dds.domain=0x10"], "dds.domain: expected an integer, got '0x10'"),
                          (["dds.domain=1_0"], "dds.domain: expected an integer, got '1_0'"),
                          (["dds.domain=7.0"], "dds.domain: expected an integer, got '7.0'"),
                          (["dds.domain="], "dds.domain: expected an integer, got an empty value"),
                          (["dds.domain=[1]"], "dds.domain: expected an integer, got a list"),
                          (["dds.domain=233"], "run_hosts.sh needs a domain in 0..232"),
                          (["dds=5"], "dds: expected a section"),
                          (["dds.domain.x=1"], "dds.domain: is not a section, cannot set dds.domain.x"),
                          (["dds.domain"], "--set 'dds.domain': must look like key.path=value"),
                          (["dds.dom ain=1"], "the key must be dot-separated names"),
                          (["dds={domain: 1, domain: 2}"], "duplicate key 'domain'"),
                          (["dds.domain=[1"], "the value is not valid YAML")):
            with self.assertRaises(hf.HostsError, msg=sets) as e:
                domain(*sets)
            self.assertIn(msg, str(e.exception))
            self.assertTrue(str(e.exception).startswith(cfg + ": "), str(e.exception))
        with self.assertRaises(hf.HostsError) as e:
            domain(config=self.tmp("dds: {domain: 1, domain: 2}\n"))
        self.assertIn("dds.domain: duplicate key", str(e.exception))

    def test_duration_as_the_nodes_read_it(self):
        cfg = self.tmp("run: {duration_s: 1e3}\n")
        self.assertEqual(hf.run_parameters(cfg, [], None)[1], 1000.0)  # YAML 1.1: the string '1e3'
        self.assertEqual(hf.run_parameters(cfg, ["run={duration_s: 7}"], None)[1], 7.0)
        self.assertEqual(hf.run_parameters(cfg, [], 4.0)[1], 4.0)
        for v, msg in ((".inf", "run.duration_s: must be a finite number (got .inf)"),
                       ("nan", "run.duration_s: must be a finite number (got nan)"),
                       ("0", "run.duration_s: must be in (0, 1e+06] s"), ("'5'", "expected a number, got the string")):
            with self.assertRaises(hf.HostsError) as e:
                hf.run_parameters(cfg, [f"run.duration_s={v}"], None)
            self.assertIn(msg, str(e.exception))

    def test_plan_prints_the_nodes_domain(self):
        self.assertEqual(self.plan_vars("--set", "dds.domain=010")["DOMAIN"], "10")
        self.assertEqual(self.plan_vars("--set", "dds={domain: 7}")["DOMAIN"], "7")
        v = self.plan_vars("--set", "run.duration_s=1e2")
        self.assertEqual((v["DOMAIN"], v["TOTAL"]), ("0", "100"))
        r = self.helper("plan", LOCAL, "--set", "dds.domain=0x10")
        self.assertEqual(r.returncode, 1)
        self.assertIn("dds.domain: expected an integer, got '0x10'", r.stderr)

    def test_pairs_domain_from_the_pairs_configs(self):
        # The nodes of a pair read OUT/pairs/<name>/config.yaml (lib/pairs.py) with the run's --set.
        with tempfile.TemporaryDirectory() as d:
            def pairs_json(domains):
                rows = []
                for i, text in enumerate(domains):
                    path = os.path.join(d, f"p{i}.yaml")
                    with open(path, "w") as f:
                        f.write(text)
                    rows.append({"name": f"p{i}", "config": path, "topic_prefix": f"p{i}", "domain": 99})
                with open(os.path.join(d, "pairs.json"), "w") as f:
                    json.dump({"config": CONFIG, "pairs": rows}, f)
                return os.path.join(d, "pairs.json")
            self.assertEqual(self.plan_vars("--pairs-json", pairs_json(["dds: {domain: 010}\n"] * 2))["DOMAIN"], "10")
            self.assertEqual(self.plan_vars("--pairs-json", pairs_json(["dds: {domain: 3}\n"] * 2),
                                            "--set", "dds.domain=011")["DOMAIN"], "11")
            r = self.helper("plan", LOCAL, "--pairs-json", pairs_json(["dds: {domain: 3}\n", "dds: {domain: 4}\n"]))
            self.assertEqual(r.returncode, 1)
            self.assertIn("pair 'p1': dds.domain 4 differs from pair 'p0''s 3", r.stderr)
            r = self.helper("plan", LOCAL, "--pairs-json", os.path.join(d, "missing.json"))
            self.assertEqual(r.returncode, 1)
            self.assertIn("missing.json: cannot read", r.stderr)


class RunHostsOptionsTest(unittest.TestCase):
    """run_hosts.sh reads its integer options as decimal: a leading zero is no bash octal error."""

    def run_hosts(self, *args):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
            f.write(LOCAL)
            f.flush()
            r = subprocess.run(["bash", os.path.join(REPO, "launch_scripts", "run_hosts.sh"), f.name, *args,
                                "--build-dir", "/nonexistent-build"], capture_output=True, text=True, timeout=60)
        self.assertNotIn("value too great for base", r.stderr)
        self.assertEqual(r.returncode, 1, r.stderr)
        return r.stderr

    def test_leading_zeros(self):
        missing = "missing /nonexistent-build/tools/merge_summaries"  # the options passed
        self.assertIn(missing, self.run_hosts("--shaper-spin-us", "08"))
        self.assertIn(missing, self.run_hosts("--shaper-spin-us", "0999", "--lead", "08"))
        self.assertIn(missing, self.run_hosts("--lead", "09.5"))
        self.assertIn("--shaper-spin-us must be 0..1000", self.run_hosts("--shaper-spin-us", "01001"))
        self.assertIn("--shaper-spin-us must be 0..1000", self.run_hosts("--shaper-spin-us", "99999999999999999999"))
        self.assertIn("--lead must be at least 2 s, got '01.9'", self.run_hosts("--lead", "01.9"))
        self.assertIn("--lead must be a decimal number of s", self.run_hosts("--lead", "99999999999999999999"))


if __name__ == "__main__":
    unittest.main()
