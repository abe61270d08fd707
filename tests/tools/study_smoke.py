"""Smoke test of tools/teleop_study and tools/make_reproduction_report (CTest teleop_study_quick,
label tools): every study with --quick, tables and metrics that parse, valid PNG figures, --jobs 1
and --jobs 2 giving identical metrics, and a report that holds every claim id. Needs TELEOP_SIM."""

import csv
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
STUDY = os.path.join(REPO, "tools", "teleop_study")
REPORT = os.path.join(REPO, "tools", "make_reproduction_report")
CLAIMS = os.path.join(REPO, "tools", "teleop_study_lib", "claims.yaml")
STUDIES = ("ch4", "ch5.1", "ch5.2", "ch5.3", "ch6", "contact", "rate", "command_path")
STATUSES = {"ok", "diverged", "safe stop", "not available"}


def run(*args):
    return subprocess.run(list(args), capture_output=True, text=True, timeout=600, cwd=REPO)


def png_size(path):
    with open(path, "rb") as handle:
        head = handle.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise AssertionError(f"{path} is not a PNG file")
    return struct.unpack(">II", head[16:24])


class StudySmoke(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.environ.get("TELEOP_SIM"):
            raise unittest.SkipTest("TELEOP_SIM is not set")
        cls.tmp = tempfile.mkdtemp(prefix="teleop_study_smoke_")
        cls.out2 = os.path.join(cls.tmp, "jobs2")
        cls.out1 = os.path.join(cls.tmp, "jobs1")
        cls.res2 = run(STUDY, "all", "--quick", "--jobs", "2", "--out", cls.out2)
        cls.res1 = run(STUDY, "all", "--quick", "--jobs", "1", "--no-figures", "--out", cls.out1)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_every_study_runs_to_the_end(self):
        self.assertEqual(self.res2.returncode, 0, self.res2.stderr[-3000:])
        self.assertEqual(self.res1.returncode, 0, self.res1.stderr[-3000:])
        self.assertIn("runs done", self.res2.stderr)  # the progress bar, one line per update off a terminal
        self.assertIn("left", self.res2.stderr)

    def test_metrics_and_tables_parse(self):
        for study in STUDIES:
            with open(os.path.join(self.out2, study, "metrics.csv"), newline="") as handle:
                rows = list(csv.DictReader(handle))
            self.assertTrue(rows, study)
            for row in rows:
                self.assertIn(row["status"], STATUSES, f"{study}/{row['setting']}: {row['failure']}")
                if row["status"] == "ok":
                    lo, hi = float(row["e_ps_sq_min"]), float(row["e_ps_sq_max"])
                    self.assertLessEqual(0.0, lo, f"{study}/{row['setting']}")
                    self.assertLessEqual(lo, hi, f"{study}/{row['setting']}")
            with open(os.path.join(self.out2, study, "table.md")) as handle:
                table = handle.read()
            self.assertTrue(table.startswith(f"# Study {study}"))
            self.assertIn("| setting | controller | delay | status |", table)
            for row in rows:
                label = row["value"] or row["setting"]
                self.assertIn(f"| {label} |", table, f"{study}: row {label} missing")
                if row["status"] == "not available":
                    self.assertIn("not available in this build", table)

    def test_figures_are_valid_pngs(self):
        count = 0
        for study in STUDIES:
            with open(os.path.join(self.out2, study, "study.json")) as handle:
                figures = json.load(handle)["figures"]
            self.assertTrue(figures, f"{study} wrote no figure")
            for rel in figures:
                path = os.path.join(self.out2, study, rel)
                width, height = png_size(path)
                self.assertGreaterEqual(width, 500, path)
                self.assertGreaterEqual(height, 250, path)
                self.assertGreater(os.path.getsize(path), 15000, path)  # axes, text and lines, not a blank canvas
                count += 1
        self.assertGreaterEqual(count, 9)

    def test_jobs_do_not_change_the_metrics(self):
        for study in STUDIES:
            with open(os.path.join(self.out1, study, "metrics.csv"), "rb") as a, \
                    open(os.path.join(self.out2, study, "metrics.csv"), "rb") as b:
                self.assertEqual(a.read(), b.read(), f"{study}: --jobs 1 and --jobs 2 differ")

    def test_ch6_replays_one_trace_for_every_controller(self):
        logs = {}
        with open(os.path.join(self.out2, "ch6", "metrics.csv"), newline="") as handle:
            for row in csv.DictReader(handle):
                if row["status"] == "not available":
                    continue
                with open(os.path.join(self.out2, "ch6", row["setting"], "sim.log")) as log:
                    cmd = log.readline()
                paths = sorted(p for p in cmd.split() if p.startswith("channel.") and "trace_path" in p)
                logs.setdefault((row["case"], row["delay"]), set()).add(tuple(paths))
        self.assertTrue(logs)
        for key, variants in logs.items():
            self.assertEqual(len(variants), 1, f"{key}: controllers ran on different traces")

    def test_rate_study_runs_each_setting_at_its_rate(self):
        with open(os.path.join(self.out2, "rate", "metrics.csv"), newline="") as handle:
            rows = list(csv.DictReader(handle))
        self.assertEqual(sorted({r["case"] for r in rows}), ["case1", "delay200"])
        for row in rows:
            self.assertEqual(row["status"], "ok", row["setting"])
            wanted = float(row["setting"].split("_")[-1][:-2])  # case1_10000hz -> 10000
            self.assertEqual(float(row["rate_hz"]), wanted, row["setting"])  # the summary's rate, not the label's
            for key in ("theta_m_drift", "theta_s_drift", "theta_m_error", "theta_s_error", "e_ps_rms_norm"):
                self.assertTrue(math.isfinite(float(row[key])) and float(row[key]) >= 0.0, f"{row['setting']} {key}")
        with open(os.path.join(self.out2, "rate", "table.md")) as handle:
            self.assertIn("What the rate buys", handle.read())

    def test_command_path_bounds_the_commands_it_is_asked_to(self):
        with open(os.path.join(self.out2, "command_path", "metrics.csv"), newline="") as handle:
            rows = {r["setting"]: r for r in csv.DictReader(handle)}
        self.assertEqual(len(rows), 18)
        for name, row in rows.items():
            for side in ("m", "s"):
                peak, bound = float(row[f"tau_rate_peak_{side}"]), float(row[f"tau_rate_max_{side}"])
                self.assertEqual(bound, 1000.0, name)  # the configs' tau_rate_max
                if name.endswith("limit_rate") or name.endswith("libfranka"):
                    self.assertLessEqual(peak, bound * (1 + 1e-9), f"{name} {side}: limit_rate let a larger step through")
        # The thesis's sgn terms as printed step far above libfranka's bound from the first seconds
        # (measured 1.0e4 N m/s over 60 s): the finding the study shows, and proof the metric reads the run.
        for side in ("m", "s"):
            self.assertGreater(float(rows["case1_as_printed"][f"tau_rate_peak_{side}"]), 2000.0)
            self.assertGreater(float(rows["case1_as_printed"][f"rate_over_pct_{side}"]), 50.0)

    def test_report_holds_every_claim(self):
        doc = os.path.join(self.tmp, "doc", "REPRODUCTION.md")
        res = run(REPORT, "--studies", self.out2, "--out", doc)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(doc) as handle:
            text = handle.read()
        with open(CLAIMS) as handle:
            claims = yaml.safe_load(handle)
        self.assertIn("Generated", text.split("\n\n")[1])
        for claim in claims:
            self.assertIn(f"| {claim['id']} |", text)
        for line in text.splitlines():
            if line.startswith("!["):
                rel = line[line.index("(") + 1:line.rindex(")")]
                png_size(os.path.join(os.path.dirname(doc), rel))

    def test_bad_command_lines(self):
        res = run(STUDY, "ch4", "--out", self.tmp, "--jobs", "0")
        self.assertEqual(res.returncode, 1)
        self.assertIn("--jobs", res.stderr)
        res = run(STUDY, "ch9", "--out", self.tmp)
        self.assertEqual(res.returncode, 1)
        res = run(STUDY, "ch4", "--out", self.tmp, "--sim", "/nonexistent/teleop_sim")
        self.assertEqual(res.returncode, 2)
        self.assertIn("/nonexistent/teleop_sim", res.stderr)
        res = run(REPORT, "--studies", os.path.join(self.tmp, "empty"), "--out", os.path.join(self.tmp, "r.md"))
        self.assertEqual(res.returncode, 2)


if __name__ == "__main__":
    unittest.main()
