"""Tests of tools/plot_run: both run layouts end to end (subprocess), failure modes, and the helpers."""

import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
from contextlib import redirect_stderr

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(REPO, "tools", "plot_run")
sys.path.insert(0, os.path.join(REPO, "tools"))
sys.path.insert(0, HERE)

import png_check  # noqa: E402
import synthetic_run  # noqa: E402
from plot_run_lib import csv_table, fig_delays, fig_errors, panels, run_data  # noqa: E402

FIGURES = ("positions", "tracking_errors", "torques", "estimates", "delays")
MIN_PNG_BYTES = 20000  # a figure with axes, text and data lines; an empty canvas compresses far below


def run_plot(*args):
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True, timeout=300)


class PlotRunCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="plot_run_test_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_figures(self, result, out_dir, expected=FIGURES):
        self.assertEqual(result.returncode, 0, msg=result.stderr)
        written = re.findall(r"^plot_run: wrote (.+)$", result.stdout, flags=re.MULTILINE)
        self.assertEqual(sorted(written), sorted(os.path.join(out_dir, f"{name}.png") for name in expected))
        for path in written:
            png_check.check_png(path, min_size=(800, 300), min_bytes=MIN_PNG_BYTES)


class TestLayouts(PlotRunCase):
    def test_simulator_run_writes_every_figure_into_default_out_dir(self):
        run_dir = os.path.join(self.tmp, "sim")
        synthetic_run.make_sim_run(run_dir)
        result = run_plot(run_dir)
        self.assert_figures(result, os.path.join(run_dir, "plots"))
        self.assertNotIn("warning", result.stderr)

    def test_missing_columns_are_skipped_with_one_warning(self):
        run_dir = os.path.join(self.tmp, "sim_partial")
        dropped = ("q_s_1", "q_s_2", "e_ps_2", "tau_ext_hat_1", "theta_ext_rx_2",
                   "theta_s_hat_1", "theta_s_hat_2", "theta_s_hat_3", "theta_s_hat_4", "theta_s_hat_5",
                   "delay_bwd_sample", "delay_bwd_eff")
        synthetic_run.make_sim_run(run_dir, drop=dropped, summary=False)
        out_dir = os.path.join(self.tmp, "out")
        result = run_plot(run_dir, "--out", out_dir, "--format", "png")
        self.assert_figures(result, out_dir)
        warnings = [line for line in result.stderr.splitlines() if "absent telemetry column" in line]
        self.assertEqual(len(warnings), 1, msg=result.stderr)
        listed = warnings[0].split("skipped: ", 1)[1].split(", ")
        self.assertEqual(sorted(listed), sorted(dropped))

    def test_figure_without_any_column_is_not_written(self):
        run_dir = os.path.join(self.tmp, "no_delays")
        dropped = ("delay_fwd_sample", "delay_fwd_eff", "delay_bwd_sample", "delay_bwd_eff")
        synthetic_run.make_sim_run(run_dir, drop=dropped)
        out_dir = os.path.join(self.tmp, "out")
        result = run_plot(run_dir, "--out", out_dir)
        self.assert_figures(result, out_dir, expected=[f for f in FIGURES if f != "delays"])
        self.assertIn("delays.png not written", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(out_dir, "delays.png")))

    def test_distributed_run_with_shaper_log(self):
        run_dir = os.path.join(self.tmp, "dist")
        synthetic_run.make_distributed_run(run_dir)
        out_dir = os.path.join(self.tmp, "dist_plots")
        result = run_plot(run_dir, "--out", out_dir)
        self.assert_figures(result, out_dir)
        self.assertNotIn("absent telemetry column", result.stderr)

    def test_distributed_run_with_one_side_only(self):
        run_dir = os.path.join(self.tmp, "dist_master_only")
        synthetic_run.make_distributed_run(run_dir, shaper=False)
        shutil.rmtree(os.path.join(run_dir, "slave"))
        out_dir = os.path.join(self.tmp, "out")
        result = run_plot(run_dir, "--out", out_dir)
        self.assert_figures(result, out_dir)
        self.assertIn("slave", result.stderr)
        self.assertIn("master side only", result.stderr)

    def test_other_formats(self):
        run_dir = os.path.join(self.tmp, "sim")
        synthetic_run.make_sim_run(run_dir, duration=5.0)
        out_dir = os.path.join(self.tmp, "svg")
        result = run_plot(run_dir, "--out", out_dir, "--format", "svg")
        self.assertEqual(result.returncode, 0, msg=result.stderr)
        for name in FIGURES:
            with open(os.path.join(out_dir, f"{name}.svg"), "r", encoding="utf-8") as handle:
                self.assertIn("<svg", handle.read(2000))


class TestFailures(PlotRunCase):
    def assert_fails(self, result, fragment):
        self.assertNotEqual(result.returncode, 0)
        self.assertIn(fragment, result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        self.assertNotIn("wrote", result.stdout)

    def test_empty_directory(self):
        self.assert_fails(run_plot(self.tmp, "--out", os.path.join(self.tmp, "out")), "no telemetry")

    def test_missing_directory(self):
        self.assert_fails(run_plot(os.path.join(self.tmp, "absent")), "not a directory")

    def test_header_only_telemetry(self):
        with open(os.path.join(self.tmp, "telemetry.csv"), "w", encoding="utf-8") as handle:
            handle.write("t,q_d_1,q_m_1\n")
        self.assert_fails(run_plot(self.tmp), "no data rows")

    def test_telemetry_without_t(self):
        with open(os.path.join(self.tmp, "telemetry.csv"), "w", encoding="utf-8") as handle:
            handle.write("time,q_d_1\n0,1\n1,2\n")
        self.assert_fails(run_plot(self.tmp), "no 't' column")

    def test_telemetry_with_nothing_to_plot(self):
        with open(os.path.join(self.tmp, "telemetry.csv"), "w", encoding="utf-8") as handle:
            handle.write("t,unrelated\n0,1\n1,2\n")
        self.assert_fails(run_plot(self.tmp), "no plottable column")

    def test_bad_format_is_a_usage_error(self):
        synthetic_run.make_sim_run(self.tmp, duration=2.0)
        result = run_plot(self.tmp, "--format", "bmp")
        self.assertEqual(result.returncode, 1)  # exit_codes.hpp: usage error
        self.assertIn("plot_run: usage error: argument --format: invalid choice", result.stderr)
        self.assertIn("--help", result.stderr)

    def test_unreadable_run_is_an_io_error(self):
        result = run_plot(os.path.join(self.tmp, "absent"))
        self.assertEqual(result.returncode, 2)  # exit_codes.hpp: I/O error
        self.assertIn("plot_run: error:", result.stderr)


class TestHelpers(unittest.TestCase):
    def test_csv_reader_skips_a_truncated_last_row(self):
        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as handle:
            handle.write("t,a,b\n0,1,2\n1,nan,4\n2,5\n")
            path = handle.name
        try:
            columns, note = csv_table.read_csv_table(path)
        finally:
            os.unlink(path)
        self.assertIsNotNone(note)
        self.assertEqual(list(columns), ["t", "a", "b"])
        np.testing.assert_array_equal(columns["t"], [0.0, 1.0])
        self.assertTrue(np.isnan(columns["a"][1]))

    def test_moving_mean_preserves_constants_and_the_mean_of_a_symmetric_square_wave(self):
        t = np.arange(0.0, 10.0, 0.01)
        constant = np.full(t.size, 3.5)
        np.testing.assert_allclose(panels.moving_mean(t, constant, 0.5), constant)
        chatter = np.where(np.arange(t.size) % 2 == 0, 5.0, -5.0)  # sgn chattering around 0
        smoothed = panels.moving_mean(t, chatter, 0.5)
        self.assertLess(np.max(np.abs(smoothed[50:-50])), 5.0 / 25.0)  # far below the +-5 amplitude

    def test_moving_mean_ignores_nan(self):
        t = np.arange(0.0, 1.0, 0.01)
        y = np.full(t.size, 2.0)
        y[:10] = np.nan
        self.assertTrue(np.all(panels.moving_mean(t, y, 0.3)[10:] == 2.0))

    def test_final_window_lies_inside_the_run(self):
        for start, end in ((0.0, 600.0), (0.0, 10.0), (5.0, 6.0), (0.0, 0.0)):
            low, high = fig_errors.final_window(start, end)
            self.assertEqual(high, end)
            self.assertGreaterEqual(low, start)
            self.assertLessEqual(high - low, end - start)

    def test_release_error_is_release_minus_due_in_microseconds(self):
        due = np.linspace(0.0, 1.0, 11)
        shaper = {"direction": np.array(["fwd", "bwd"] * 5 + ["fwd"]), "due": due,
                  "release": due + np.arange(11) * 1e-6}
        shaper["release"][3] = np.nan  # never released: excluded
        errors = fig_delays._release_errors(shaper)
        self.assertEqual(list(errors), ["fwd", "bwd"])
        released = np.concatenate([err for _, err in errors.values()])
        self.assertEqual(released.size, 10)
        np.testing.assert_allclose(np.sort(released), [0, 1, 2, 4, 5, 6, 7, 8, 9, 10], atol=1e-6)

    def test_binned_envelope_orders_median_below_max(self):
        rng = np.random.default_rng(3)
        x = rng.uniform(0.0, 100.0, 50000)
        y = rng.gamma(2.0, 40.0, x.size)
        centres, median, worst = fig_delays._binned(x, y, 50)
        self.assertEqual(centres.size, 50)
        self.assertTrue(np.all(np.diff(centres) > 0))
        self.assertTrue(np.all(median <= worst))
        self.assertAlmostEqual(float(worst.max()), float(y.max()))

    def test_theta_ext_true_accepts_list_or_object(self):
        for value in ([4.5, 100, -0.2], {"B": 4.5, "K": 100, "C": -0.2}):
            with tempfile.TemporaryDirectory() as run_dir:
                synthetic_run.make_sim_run(run_dir, duration=1.0, summary=False)
                with open(os.path.join(run_dir, "summary.json"), "w", encoding="utf-8") as handle:
                    json.dump({"theta_ext_true": value}, handle)
                self.assertEqual(run_data.RunData(run_dir).theta_ext_true, [4.5, 100.0, -0.2])

    def test_malformed_theta_ext_true_is_ignored_with_a_warning(self):
        with tempfile.TemporaryDirectory() as run_dir:
            synthetic_run.make_sim_run(run_dir, duration=1.0, summary=False)
            with open(os.path.join(run_dir, "summary.json"), "w", encoding="utf-8") as handle:
                handle.write('{"theta_ext_true": [1, 2]}')
            stderr = io.StringIO()
            with redirect_stderr(stderr):
                self.assertIsNone(run_data.RunData(run_dir).theta_ext_true)
            self.assertIn("theta_ext_true", stderr.getvalue())

    def test_series_prefers_the_side_with_data(self):
        with tempfile.TemporaryDirectory() as run_dir:
            for side, values in (("master", "nan,nan,nan"), ("slave", "1,2,3")):
                os.makedirs(os.path.join(run_dir, side))
                with open(os.path.join(run_dir, side, "telemetry.csv"), "w", encoding="utf-8") as handle:
                    handle.write("t,q_s_1\n" + "\n".join(f"{k},{v}" for k, v in enumerate(values.split(","))))
            t, y = run_data.RunData(run_dir).series("q_s_1")
            np.testing.assert_array_equal(y, [1.0, 2.0, 3.0])

    def test_joint_panels_follow_the_telemetry_for_any_n(self):
        # A 3-joint run (e.g. arm.model linear with arm.J of length 3): one panel row per joint,
        # named by the joint columns, and the two-link run keeps its two rows.
        from plot_run_lib import cli
        for n in (3, 2):
            with tempfile.TemporaryDirectory() as run_dir:
                names = ["t"] + [f"{c}_{j}" for c in ("q_m", "q_s", "q_d", "q_m_rx", "e_pm", "e_ps")
                                 for j in range(1, n + 1)]
                with open(os.path.join(run_dir, "telemetry.csv"), "w", encoding="utf-8") as handle:
                    handle.write(",".join(names) + "\n")
                    for k in range(5):
                        handle.write(",".join(str(0.1 * k + i) for i in range(len(names))) + "\n")
                run = run_data.RunData(run_dir)
                self.assertEqual(run.joint_indices(), tuple(range(1, n + 1)))
                figs = {stem: rows for stem, _title, rows in cli.figures(run)}
                self.assertEqual(len(figs["positions"]), n)
                self.assertEqual(len(figs["tracking_errors"]), n)
                self.assertEqual(len(figs["torques"]), n)
                self.assertIn(f"Joint {n} positions", figs["positions"][-1][0].title)


if __name__ == "__main__":
    unittest.main()
