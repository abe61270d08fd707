"""Unit tests of the rate study's metrics (tools/teleop_study_lib/rate.py) on synthetic telemetry
with hand-computable parameter estimates (no simulator needed)."""

import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools"))
sys.path.insert(0, HERE)

from plot_run_lib.run_data import RunData  # noqa: E402
from synthetic_run import THETA_ARM, make_sim_run  # noqa: E402
from teleop_study_lib import studies  # noqa: E402
from teleop_study_lib.rate import METRICS, RATES_HZ, rate_metrics  # noqa: E402


class RateMetrics(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="rate_study_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_linear_estimates_give_their_slope_times_the_window(self):
        # synthetic_run: theta_m_hat_i = theta_i + 1e-3 i t, theta_s_hat_i = theta_i - 5e-4 i t.
        make_sim_run(os.path.join(self.tmp, "run"), duration=20.0, rate_hz=100.0)
        out = {}
        rate_metrics(out, RunData(os.path.join(self.tmp, "run")), 5.0)
        slope = math.sqrt(sum(i * i for i in range(1, 6)))  # ||[1, 2, 3, 4, 5]||
        t_end = 20.0 - 0.01
        self.assertAlmostEqual(out["theta_m_drift"], 1e-3 * slope * 5.0, delta=1e-6)
        self.assertAlmostEqual(out["theta_s_drift"], 5e-4 * slope * 5.0, delta=1e-6)
        self.assertAlmostEqual(out["theta_m_error"], 1e-3 * slope * t_end, delta=1e-6)
        self.assertAlmostEqual(out["theta_s_error"], 5e-4 * slope * t_end, delta=1e-6)
        self.assertAlmostEqual(out["theta_m_drift_rel"], out["theta_m_drift"] / np.linalg.norm(THETA_ARM), places=12)
        self.assertTrue(math.isfinite(out["e_ps_rms_norm"]) and out["e_ps_rms_norm"] > 0)

    def test_missing_columns_give_nan_not_an_error(self):
        drop = [f"theta_m_hat_{i}" for i in range(1, 6)] + ["e_ps_1"]
        make_sim_run(os.path.join(self.tmp, "run"), drop=drop)
        out = {}
        rate_metrics(out, RunData(os.path.join(self.tmp, "run")), 5.0)
        self.assertEqual(set(METRICS) - set(out), set())
        self.assertTrue(math.isnan(out["theta_m_drift"]))
        self.assertTrue(math.isnan(out["e_ps_rms_norm"]))
        self.assertTrue(math.isfinite(out["theta_s_drift"]))


class RateSettings(unittest.TestCase):
    def test_every_rate_for_both_cases_with_the_same_telemetry_rate(self):
        settings = studies.rate(studies.Durations(quick=True))
        self.assertEqual(len(settings), 2 * len(RATES_HZ))
        for case in ("case1", "delay200"):
            rates = sorted(int(s.sets[0].split("=")[1]) for s in settings if s.case == case)
            self.assertEqual(rates, sorted(RATES_HZ))
        for s in settings:
            self.assertIn("run.telemetry_rate_hz=100", s.sets)
        self.assertIn("rate", studies.STUDIES)  # part of `teleop_study all`


if __name__ == "__main__":
    unittest.main()
