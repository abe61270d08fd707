"""tools/compare_runs.py: per-column largest absolute / relative differences of two synthetic run folders,
the events compared (exit code 0 same, 2 differ), and the usage errors naming what is wrong (exit 1)."""

import copy
import json
import os
import shutil
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "compare_runs.py")
COLUMNS = ["t", "q_m_1", "tau_s_1", "delay_fwd_eff"]
ROWS = [[0.0, 0.0, 2.0, float("nan")], [0.01, 0.5, -4.0, 0.1], [0.02, 1.0, 8.0, 0.2]]
SUMMARY = {"diverged": False, "faulted": False, "fault": None,
           "safety": {"master": {"safe_mode_ticks": 0, "transitions": [], "tau_max": [100.0]},
                      "slave": {"safe_mode_ticks": 0, "transitions": [], "tau_max": [100.0]}}}


class CompareRunsTest(unittest.TestCase):
    def run_folder(self, rows=ROWS, summary=SUMMARY, columns=COLUMNS):
        d = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, d)
        with open(os.path.join(d, "telemetry.csv"), "w") as f:
            f.write(",".join(columns) + "\n")
            for r in rows:
                f.write(",".join(repr(v) for v in r) + "\n")
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump(summary, f)
        return d

    def compare(self, *args):
        p = subprocess.run(["/usr/bin/python3", TOOL, *args], capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr

    def row(self, out, column):
        """(abs, rel) printed for a column, None when the column is not in the table."""
        for line in out.splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[0] == column:
                return float(parts[1]), float(parts[2])
        return None

    def test_identical_runs_have_no_difference_and_exit_0(self):
        a, b = self.run_folder(), self.run_folder()
        code, out, _ = self.compare(a, b)
        self.assertEqual(code, 0)
        self.assertIn("0 differ", out)
        self.assertIn("events: same (exit code 0", out)
        code, out, _ = self.compare(a, b, "--all")
        self.assertEqual(self.row(out, "tau_s_1"), (0.0, 0.0))

    def test_reports_the_largest_absolute_and_relative_difference_per_column(self):
        rows = copy.deepcopy(ROWS)
        rows[1][2] = -4.0 * (1 + 1e-12)  # abs 4e-12, rel 1e-12
        rows[2][2] = 8.0 + 2e-12           # abs 2e-12, rel 2.5e-13
        rows[0][1] = 1e-15                 # 0 against 1e-15: abs 1e-15, rel 1
        code, out, _ = self.compare(self.run_folder(), self.run_folder(rows=rows))
        self.assertEqual(code, 0)  # values differ, events match
        abs_d, rel_d = self.row(out, "tau_s_1")
        self.assertAlmostEqual(abs_d / 4e-12, 1.0, places=2)
        self.assertAlmostEqual(rel_d / 1e-12, 1.0, places=2)
        self.assertEqual(self.row(out, "q_m_1"), (1e-15, 1.0))
        self.assertIsNone(self.row(out, "t"))  # identical columns are left out without --all
        self.assertIn("2 differ", out)

    def test_nan_against_a_number_is_an_infinite_difference(self):
        rows = copy.deepcopy(ROWS)
        rows[0][3] = 0.0
        code, out, _ = self.compare(self.run_folder(), self.run_folder(rows=rows))
        self.assertEqual(code, 0)
        self.assertEqual(self.row(out, "delay_fwd_eff"), (float("inf"), float("inf")))

    def test_differing_events_exit_2_and_are_named(self):
        other = copy.deepcopy(SUMMARY)
        other["faulted"] = True
        other["fault"] = "slave: joint limit"
        other["safety"]["slave"]["safe_mode_ticks"] = 12
        code, out, _ = self.compare(self.run_folder(), self.run_folder(summary=other))
        self.assertEqual(code, 2)
        self.assertIn("exit_code: A 0  B 3", out)
        self.assertIn("safety.slave.safe_mode_ticks: A 0  B 12", out)
        self.assertNotIn("safety.master", out)

    def test_limits_from_the_config_are_not_events(self):
        other = copy.deepcopy(SUMMARY)
        other["safety"]["master"]["tau_max"] = [50.0]
        code, _, _ = self.compare(self.run_folder(), self.run_folder(summary=other))
        self.assertEqual(code, 0)

    def test_other_columns_or_rows_exit_2(self):
        code, out, _ = self.compare(self.run_folder(), self.run_folder(columns=["t", "q_m_1", "tau_s_1", "x"]))
        self.assertEqual(code, 2)
        self.assertIn("only in A ['delay_fwd_eff'], only in B ['x']", out)
        code, out, _ = self.compare(self.run_folder(), self.run_folder(rows=ROWS[:2]))
        self.assertEqual(code, 2)
        self.assertIn("rows differ: A 3, B 2", out)

    def test_usage_errors_name_what_is_wrong(self):
        a = self.run_folder()
        code, _, err = self.compare(a)
        self.assertEqual(code, 1)
        self.assertIn("usage error", err)
        missing = os.path.join(a, "nope")
        code, _, err = self.compare(a, missing)
        self.assertEqual(code, 1)
        self.assertIn(f"{missing}: not a run folder", err)
        empty = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, empty)
        code, _, err = self.compare(a, empty)
        self.assertEqual(code, 1)
        self.assertIn(os.path.join(empty, "telemetry.csv"), err)
        os.remove(os.path.join(a, "summary.json"))
        code, _, err = self.compare(a, self.run_folder())
        self.assertEqual(code, 1)
        self.assertIn(os.path.join(a, "summary.json"), err)


if __name__ == "__main__":
    unittest.main()
