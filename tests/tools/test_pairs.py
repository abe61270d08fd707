"""A pairs list (launch_scripts/lib/pairs.py, tools/pairs_table, the hosts file's pairs placement):
expansion and merging, the refusals naming the pair and the key, paths made absolute, YAML read as
the C++ loader reads it, and the one table with a row per pair from synthetic merged summaries."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(REPO, "launch_scripts", "lib"))
import hosts_file as hf  # noqa: E402
import pairs as pl  # noqa: E402

BASE = """
run: {name: base, seed: 1, duration_s: 10}
human: {kind: csv, csv_path: data/tau.csv}
channel:
  forward: {process: smooth, max_s: 0.5, outage: [[1, 2]]}
  backward: {process: uniform, max_s: 2.0}
"""


class PairsTest(unittest.TestCase):
    def write(self, text, name="exp.yaml"):
        d = tempfile.mkdtemp()
        self.addCleanup(lambda: subprocess.call(["rm", "-rf", d]))
        path = os.path.join(d, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_no_pairs_list_expands_to_nothing(self):
        self.assertEqual(pl.expand(self.write(BASE)), [])

    def test_maps_merge_and_other_values_replace(self):
        path = self.write(BASE + """
pairs:
  - name: a
    run: {seed: 7}
    channel: {forward: {max_s: 0.2, outage: []}}
""")
        [(name, doc)] = pl.expand(path)
        self.assertEqual(name, "a")
        self.assertEqual(doc["run"], {"name": "base", "seed": 7, "duration_s": 10})
        self.assertEqual(doc["channel"]["forward"], {"process": "smooth", "max_s": 0.2, "outage": []})
        self.assertEqual(doc["channel"]["backward"], {"process": "uniform", "max_s": 2.0})
        self.assertNotIn("pairs", doc)
        self.assertNotIn("name", doc)

    def test_each_pair_gets_the_base_not_the_previous_pair(self):
        path = self.write(BASE + "pairs:\n  - {name: a, run: {seed: 2}}\n  - {name: b}\n")
        (_, a), (_, b) = pl.expand(path)
        self.assertEqual((a["run"]["seed"], b["run"]["seed"]), (2, 1))

    def test_refusals_name_the_pair(self):
        cases = {
            "pairs: []\n": "pairs: must be a non-empty list",
            "pairs: {a: 1}\n": "pairs: must be a non-empty list",
            "pairs:\n  - 5\n": "pairs[0]: must be a map",
            "pairs:\n  - {run: {seed: 2}}\n": "pairs[0].name: required",
            "pairs:\n  - {name: 'a b'}\n": "pairs[0].name: required, a folder name",
            "pairs:\n  - {name: a}\n  - {name: a}\n": "pairs[1].name: 'a' is also pairs[0]'s",
        }
        for tail, want in cases.items():
            with self.subTest(tail=tail):
                with self.assertRaises(pl.PairsError) as e:
                    pl.expand(self.write(BASE + tail))
                self.assertIn(want, str(e.exception))

    def test_duplicate_topic_prefix_names_both_pairs_and_the_key(self):
        path = self.write(BASE + """
pairs:
  - {name: a, dds: {topic_prefix: p1}}
  - {name: b, dds: {topic_prefix: p2}}
  - {name: c, dds: {topic_prefix: p1}}
""")
        pairs = pl.expand(path)
        with self.assertRaises(pl.PairsError) as e:
            pl.check_prefixes(path, pairs, [])
        self.assertIn("pairs[2] (c): dds.topic_prefix 'p1' is also pair 'a''s (pairs[0])", str(e.exception))
        pl.check_prefixes(path, pairs[:2], [])  # two prefixes of their own: fine
        with self.assertRaises(pl.PairsError) as e:  # a --set gives every pair the same one
            pl.check_prefixes(path, pairs[:2], ["dds.topic_prefix=x"])
        self.assertIn("a --set gives every pair the same", str(e.exception))

    def test_pairs_without_a_prefix_share_the_default_and_are_refused(self):
        path = self.write(BASE + "pairs:\n  - {name: a}\n  - {name: b}\n")
        with self.assertRaises(pl.PairsError) as e:
            pl.check_prefixes(path, pl.expand(path), [])
        self.assertIn("dds.topic_prefix 'teleop'", str(e.exception))

    def test_relative_paths_resolve_against_the_config_folder(self):
        doc = {"human": {"csv_path": "data/tau.csv"}, "channel": {"forward": {"trace_path": "/abs/t.csv"},
                                                                  "backward": {"trace_path": ""}}}
        pl.absolute_paths(doc, "/home/lab/teleop/config")
        self.assertEqual(doc["human"]["csv_path"], "/home/lab/teleop/config/data/tau.csv")
        self.assertEqual(doc["channel"]["forward"]["trace_path"], "/abs/t.csv")
        self.assertEqual(doc["channel"]["backward"]["trace_path"], "")

    def test_yaml_as_the_cpp_loader_reads_it(self):
        doc = pl.load_yaml(self.write("a: 1e6\nb: 1.5e-3\nc: 7\nd: '2'\n"))
        self.assertEqual(doc, {"a": 1e6, "b": 1.5e-3, "c": 7, "d": "2"})
        self.assertIsInstance(doc["a"], float)
        self.assertIn("a: 1000000.0", pl.dump(doc))  # a number again, not the string '1e6'
        with self.assertRaises(pl.PairsError) as e:
            pl.load_yaml(self.write("run: {}\nx: 1\nrun: {}\n"))
        self.assertIn("duplicate key 'run'", str(e.exception))

    def test_a_pairs_config_keeps_the_numbers_the_cpp_loader_reads(self):
        # YAML 1.2 as yaml-cpp: 010 is ten (YAML 1.1 read octal 8 and wrote domain: 8 into every
        # pair's config), 1_000 and 1:30 are strings (1000 and 90 in YAML 1.1), yes a string.
        doc = pl.load_yaml(self.write("dds: {domain: 010}\na: 1_000\nb: 1:30\nc: yes\nd: 0x10\n"))
        self.assertEqual(doc, {"dds": {"domain": 10}, "a": "1_000", "b": "1:30", "c": "yes", "d": 16})
        self.assertIn("domain: 10", pl.dump(doc))
        self.assertEqual(pl.value_after_sets(doc, ["dds.domain=012"], "dds.domain", 0), 12)
        with self.assertRaises(pl.PairsError) as e:
            pl.value_after_sets(doc, ["dds.domain={a: 1, a: 2}"], "dds.domain", 0)
        self.assertIn("--set dds.domain={a: 1, a: 2}: not valid YAML: line 1: duplicate key 'a'", str(e.exception))

    def test_value_after_sets_takes_the_last(self):
        doc = {"dds": {"topic_prefix": "p"}}
        self.assertEqual(pl.value_after_sets(doc, [], "dds.topic_prefix", "teleop"), "p")
        self.assertEqual(pl.value_after_sets(doc, ["dds.topic_prefix=q", "dds.topic_prefix=r"],
                                             "dds.topic_prefix", "teleop"), "r")
        self.assertEqual(pl.value_after_sets({}, [], "dds.domain", 0), 0)

    def test_value_after_sets_merges_a_map_value_as_the_loader_does(self):
        # --set 'dds={topic_prefix: x}' is --set dds.topic_prefix=x for the nodes (the section's other
        # keys stay): the launchers must see the same prefix, or pairs cross-talk on one prefix.
        doc = {"dds": {"topic_prefix": "p", "domain": 3}, "run": {"seed": 1}}
        self.assertEqual(pl.value_after_sets(doc, ["dds={topic_prefix: x}"], "dds.topic_prefix", "teleop"), "x")
        self.assertEqual(pl.value_after_sets(doc, ["dds={topic_prefix: x}"], "dds.domain", 0), 3)
        self.assertEqual(pl.value_after_sets(doc, ["dds={domain: 9}"], "dds.topic_prefix", "teleop"), "p")
        self.assertEqual(pl.value_after_sets(doc, ["dds={topic_prefix: x}", "dds.topic_prefix=y"],
                                             "dds.topic_prefix", "teleop"), "y")
        self.assertEqual(pl.value_after_sets({}, ["dds={topic_prefix: x}"], "dds.topic_prefix", "teleop"), "x")
        self.assertEqual(pl.value_after_sets(doc, ["run={seed: 5}"], "run.seed", None), 5)
        self.assertEqual(doc["dds"]["topic_prefix"], "p")  # the pair's own config is not changed
        with self.assertRaises(pl.PairsError) as e:
            pl.value_after_sets({"dds": 3}, ["dds.topic_prefix=x"], "dds.topic_prefix", "teleop")
        self.assertIn("dds is not a section", str(e.exception))

    def test_a_map_set_giving_every_pair_one_prefix_is_refused(self):
        path = self.write("pairs:\n  - {name: a, dds: {topic_prefix: pa}}\n  - {name: b, dds: {topic_prefix: pb}}\n")
        pairs = pl.expand(path)
        pl.check_prefixes(path, pairs, ["dds={domain: 7}"])  # the prefixes stay the pairs' own
        for sets in (["dds={topic_prefix: same}"], ["dds.topic_prefix=same"]):
            with self.assertRaises(pl.PairsError) as e:
                pl.check_prefixes(path, pairs, sets)
            self.assertIn("pairs[1] (b): dds.topic_prefix 'same' is also pair 'a''s (pairs[0]) "
                          "(a --set gives every pair the same)", str(e.exception))

    def test_plan_prints_each_pairs_prefix_and_prefix_takes_the_sets(self):
        config = self.write("pairs:\n  - {name: a, dds: {topic_prefix: pa}}\n  - {name: b}\n")
        out = os.path.dirname(config)
        check_bin = self.write("#!/bin/sh\nexit 0\n", "check.sh")
        os.chmod(check_bin, 0o755)
        r = subprocess.run([sys.executable, os.path.join(HERE, "..", "..", "launch_scripts", "lib", "pairs.py"), "plan",
                            config, "--out", out, "--check-bin", check_bin], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("PAIR_PREFIXES=(pa teleop)", r.stdout)
        r = subprocess.run([sys.executable, os.path.join(HERE, "..", "..", "launch_scripts", "lib", "pairs.py"),
                            "prefix", self.write("dds: {topic_prefix: x}\n"), "--set", "dds.topic_prefix=y"],
                           capture_output=True, text=True)
        self.assertEqual(r.stdout.strip(), "y")
        # the map form, as run.sh --secure asks for the permissions' prefix
        r = subprocess.run([sys.executable, os.path.join(HERE, "..", "..", "launch_scripts", "lib", "pairs.py"),
                            "prefix", self.write("dds: {topic_prefix: x, domain: 3}\n"), "--set", "dds={topic_prefix: foo}"],
                           capture_output=True, text=True)
        self.assertEqual((r.returncode, r.stdout.strip()), (0, "foo"), r.stderr)


HOSTS = """
hosts:
  a: {address: 10.0.0.1}
  b: {address: 10.0.0.2}
  c: {address: 10.0.0.3}
roles: {master: a, slave: b, shaper: a}
"""


class HostsPairsTest(unittest.TestCase):
    def load(self, text, pairs):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write(text)
        self.addCleanup(os.unlink, f.name)
        return hf.load_hosts(f.name, "/home/me/teleop", pair_names=pairs)

    def test_pairs_use_roles_unless_placed(self):
        plan = self.load(HOSTS + "pairs:\n  q: {slave: c}\n", ["p", "q"])
        self.assertEqual(plan["pairs"], [{"shaper": "a", "slave": "b", "master": "a"},
                                         {"shaper": "a", "slave": "c", "master": "a"}])
        self.assertEqual(set(plan["hosts"]), {"a", "b", "c"})  # c is used by q
        self.assertEqual(hf.peers_of(plan, "master", plan["pairs"][1]), ["10.0.0.3"])
        text = hf.shell_plan(plan, 7, 10.0)
        self.assertIn("HOST_slave_1=c", text)
        self.assertIn("HOST_slave_0=b", text)
        self.assertIn("PEERS_master_1=(10.0.0.3)", text)

    def test_placement_refusals_name_the_key(self):
        cases = [(HOSTS + "pairs:\n  z: {slave: c}\n", ["p"], "pairs.z: not a pair of the config"),
                 (HOSTS + "pairs:\n  p: {slave: x}\n", ["p"], "pairs.p.slave: 'x' is not a host"),
                 (HOSTS + "pairs:\n  p: {arm: c}\n", ["p"], "pairs.p: unknown key 'arm'"),
                 (HOSTS + "pairs:\n  p: {slave: a}\n", ["p"], "pairs.p: all three on host 'a'"),
                 (HOSTS + "pairs:\n  p: {slave: c}\n", None, "pairs: the config has no pairs list")]
        for text, pairs, want in cases:
            with self.subTest(want=want):
                with self.assertRaises(hf.HostsError) as e:
                    self.load(text, pairs)
                self.assertIn(want, str(e.exception))


def merged_summary(seed, ok=True, fault=None):
    """A merged summary (merge_summaries' keys that tools/pairs_table reads)."""
    timing = {"ticks": 10000, "late_wakeups": 25, "cpu_percent": 9.5}
    return {"name": "x", "duration_s": 10.0, "rate_hz": 1000.0, "window_s": 5.0, "seed": seed,
            "e_pm_rms": [1e-4, 3e-4], "e_ps_rms": [2e-4, 5e-4], "e_ps_max_abs": [1e-3, 2e-3],
            "theta_ext_final": [4.4, 80.5, -0.2],
            "delay_fwd": {"requested_mean_s": 0.25, "effective_mean_s": 0.26, "lost": 0},
            "delay_bwd": {"requested_mean_s": 0.2, "effective_mean_s": 0.21, "lost": 3},
            "master": {"timing": timing}, "slave": {"timing": timing},
            "shaper": {"fwd": {"release_error_us": {"median": 41.0, "p99": 900.0}},
                       "bwd": {"release_error_us": {"median": 45.0, "p99": 800.0}},
                       "process": {"cpu_user_s": 1.0, "cpu_system_s": 0.5, "wall_s": 15.0}},
            "start_skew_us": 120.0, "counts_check": {"ok": ok},
            "exit_codes": {"master": 0, "slave": 0, "shaper": 0}, "all_exited_ok": True,
            "faulted": fault is not None, "fault": fault}


class PairsTableTest(unittest.TestCase):
    def run_table(self, summaries):
        d = tempfile.mkdtemp()
        self.addCleanup(lambda: subprocess.call(["rm", "-rf", d]))
        pairs = []
        for name, s in summaries.items():
            os.makedirs(os.path.join(d, "pairs", name))
            if s is not None:
                with open(os.path.join(d, "pairs", name, "summary.json"), "w") as f:
                    json.dump(s, f)
            pairs.append({"name": name, "seed": s["seed"] if s else None, "topic_prefix": name})
        with open(os.path.join(d, "pairs.json"), "w") as f:
            json.dump({"config": "/x/exp.yaml", "pairs": pairs}, f)
        p = subprocess.run([sys.executable, os.path.join(REPO, "tools", "pairs_table"), d, "--launch-wall-s", "20"],
                           capture_output=True, text=True)
        with open(os.path.join(d, "summary.json")) as f:
            return p, json.load(f)

    def rows(self, stdout):
        lines = stdout.splitlines()
        head = [i for i, ln in enumerate(lines) if ln.startswith("pair ")]
        self.assertEqual(len(head), 1, stdout)
        return [ln for ln in lines[head[0] + 1:] if ln and not ln.startswith(("  ", "pairs ok"))]

    def test_one_row_per_pair_all_ok(self):
        p, s = self.run_table({"a": merged_summary(1), "b": merged_summary(2)})
        self.assertEqual(p.returncode, 0, p.stderr)
        rows = self.rows(p.stdout)
        self.assertEqual([r.split()[0] for r in rows], ["a", "b"])
        self.assertEqual(rows[1].split()[1], "2")  # the seed
        self.assertIn("5.00e-04", rows[0])  # e_ps rms, the worse joint
        self.assertIn("0.25/0.25", rows[0])  # late ticks m/s %: 25 of 10000
        self.assertIn("41/900", rows[0])
        self.assertTrue(s["all_ok"])
        self.assertEqual(s["launch_wall_s"], 20)
        self.assertEqual([r["name"] for r in s["pairs"]], ["a", "b"])
        self.assertAlmostEqual(s["pairs"][0]["shaper_cpu_percent"], 10.0)

    def test_a_bad_pair_fails_the_table_and_says_why(self):
        p, s = self.run_table({"a": merged_summary(1), "b": merged_summary(2, ok=False),
                               "c": merged_summary(3, fault="slave: q_s[1] = 3 beyond the joint limit"), "d": None})
        self.assertEqual(p.returncode, 3)
        rows = self.rows(p.stdout)
        self.assertEqual([r.split()[0] for r in rows], ["a", "b", "c", "d"])
        self.assertIn("BAD", rows[1])
        self.assertIn("no merged summary", rows[3])
        self.assertIn("c: fault: slave: q_s[1]", p.stdout)
        self.assertFalse(s["all_ok"])
        self.assertEqual([r["ok"] for r in s["pairs"]], [True, False, False, False])


if __name__ == "__main__":
    unittest.main()
