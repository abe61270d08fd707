"""Unit tests of the command-path study (tools/teleop_study_lib/command_path.py, studies.command_path):
its settings, and its metrics on hand-written summaries (no simulator needed). The simulator's side
(the rate bound holds in the runs that ask for it) is checked by study_smoke.py."""

import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools"))

from teleop_study_lib import studies  # noqa: E402
from teleop_study_lib.command_path import METRICS, VARIANTS, command_path_metrics  # noqa: E402


def summary(steps=2000, master=None, slave=None):
    base = {"tau_rate_seen_max": [1200.0, 800.0], "tau_rate_max": [1000.0, 1000.0], "rate_over_ticks": [10, 500]}
    return {"steps": steps, "safety": {"master": {**base, **(master or {})}, "slave": {**base, **(slave or {})}}}


class CommandPathSettings(unittest.TestCase):
    def test_every_case_with_every_variant_and_unique_names(self):
        settings = studies.command_path(studies.Durations(quick=True))
        self.assertEqual(len(settings), 3 * len(VARIANTS))
        self.assertEqual(len({s.name for s in settings}), len(settings))
        self.assertEqual({s.case for s in settings}, {"case1", "case2", "delay200"})
        self.assertIn("command_path", studies.STUDIES)  # part of `teleop_study all`

    def test_each_bound_is_set_on_both_sides_or_on_neither(self):
        for s in studies.command_path(studies.Durations(quick=True)):
            keys = {item.split("=")[0] for item in s.sets}
            for key in ("limit_rate", "tau_cutoff_hz"):
                self.assertEqual(f"safety.master.{key}" in keys, f"safety.slave.{key}" in keys, s.name)
            self.assertEqual("master.boundary_layer" in keys, "slave.boundary_layer" in keys, s.name)
        by_name = {s.name: s for s in studies.command_path(studies.Durations(quick=True))}
        self.assertEqual(by_name["case1_as_printed"].sets, [])
        self.assertIn("safety.slave.limit_rate=true", by_name["case2_libfranka"].sets)
        self.assertIn("safety.slave.tau_cutoff_hz=100", by_name["case2_libfranka"].sets)

    def test_full_durations_are_the_cases_own(self):
        full = {s.case: (s.duration_s, s.window_s) for s in studies.command_path(studies.Durations())}
        self.assertEqual(full, {"case1": (60.0, 20.0), "case2": (60.0, 20.0), "delay200": (600.0, 100.0)})


class CommandPathMetrics(unittest.TestCase):
    def test_the_worse_joint_and_the_share_of_the_ticks(self):
        out = {}
        command_path_metrics(out, summary(slave={"tau_rate_seen_max": [3.0, 4000.0], "rate_over_ticks": [2000, 0]}))
        self.assertEqual(out["tau_rate_peak_m"], 1200.0)
        self.assertEqual(out["tau_rate_peak_s"], 4000.0)
        self.assertEqual(out["tau_rate_max_m"], 1000.0)
        self.assertAlmostEqual(out["rate_over_pct_m"], 25.0)   # 500 of 2000 ticks
        self.assertAlmostEqual(out["rate_over_pct_s"], 100.0)  # 2000 of 2000

    def test_a_summary_without_the_keys_gives_nan_not_an_error(self):
        for bad in (None, {}, {"steps": 10}, {"steps": 10, "safety": {"master": None}},
                    summary(steps=0), summary(master={"tau_rate_seen_max": ["x"], "rate_over_ticks": []})):
            out = {}
            command_path_metrics(out, bad)
            self.assertEqual(set(METRICS) - set(out), set())
            self.assertTrue(math.isnan(out["rate_over_pct_m"]), bad)
        out = {}
        command_path_metrics(out, summary(master={"tau_rate_seen_max": [True, 5.0]}))
        self.assertTrue(math.isnan(out["tau_rate_peak_m"]))  # a bool is not a number here
        self.assertEqual(out["tau_rate_peak_s"], 1200.0)


if __name__ == "__main__":
    unittest.main()
