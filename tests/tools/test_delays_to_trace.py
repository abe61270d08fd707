"""delays_to_trace + the trace process: a run's logged delays replay exactly in teleop_sim, and with
the run's loss keys and seed the replay loses the same samples."""
import csv
import json
import os
import random
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(ROOT, "tools", "delays_to_trace")
SIM = os.environ.get("TELEOP_SIM", "")


def write_delays(path, n, dt, rng, loss_every=0):
    with open(path, "w") as f:
        f.write("direction,seq,send_stamp,arrival,due,release,requested_delay,t_exp\n")
        for k in range(n):
            for d in ("fwd", "bwd"):
                t = k * dt
                req = rng.uniform(0.0, 0.5)
                lost = loss_every and k % loss_every == 0
                rel = "" if lost else f"{t + req + 1e-5:.9f}"
                # send_stamp jitters around the nominal time; the trace must use t_exp
                f.write(f"{d},{k},{t + 4e-5:.9f},{t + 1e-4:.9f},{t + req:.9f},{rel},{req:.9f},{t:.9f}\n")


class DelaysToTrace(unittest.TestCase):
    def test_trace_has_nominal_times_and_requested_delays(self):
        with tempfile.TemporaryDirectory() as d:
            rng = random.Random(3)
            write_delays(os.path.join(d, "delays.csv"), 200, 0.001, rng, loss_every=7)
            out = os.path.join(d, "bwd.csv")
            subprocess.run([TOOL, os.path.join(d, "delays.csv"), "--direction", "bwd", "--out", out], check=True,
                           capture_output=True)
            with open(out) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), 200)  # lost samples included
            ts = [float(r["t"]) for r in rows]
            self.assertEqual(ts, sorted(ts))
            self.assertAlmostEqual(ts[5], 0.005, places=9)

    def test_missing_column_is_an_error(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "old.csv")
            with open(p, "w") as f:
                f.write("direction,seq,send_stamp,arrival,due,release,requested_delay\nfwd,0,0,0,0,0,0.1\n")
            r = subprocess.run([TOOL, p, "--direction", "fwd", "--out", os.path.join(d, "x.csv")],
                               capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("t_exp", r.stderr)

    def test_bad_command_line_is_a_usage_error(self):
        r = subprocess.run([TOOL, "--direction", "sideways"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 1)  # exit_codes.hpp: usage error, not argparse's 2
        self.assertIn("delays_to_trace: usage error: argument --direction: invalid choice", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_what_the_config_refuses_as_a_number_is_refused(self):
        # float() takes each of these; the config and the CSV readers do not (decimal_number.hpp).
        for bad in ("1_000", " 0.1", "0.1\f", "inf", "0x1p3", "1e400"):
            with self.subTest(bad=bad), tempfile.TemporaryDirectory() as d:
                p = os.path.join(d, "delays.csv")
                with open(p, "w") as f:
                    f.write(f"direction,requested_delay,t_exp\nfwd,0.1,0.0\nfwd,{bad},0.001\n")
                out = os.path.join(d, "x.csv")
                r = subprocess.run([TOOL, p, "--direction", "fwd", "--out", out], capture_output=True, text=True)
                self.assertEqual(r.returncode, 2)
                self.assertIn(f"{p}:3: t_exp and requested_delay must be finite decimal numbers", r.stderr)
                self.assertIn(repr(bad), r.stderr)
                self.assertFalse(os.path.exists(out))

    def test_non_finite_delay_is_refused_naming_the_line(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "delays.csv")
            with open(p, "w") as f:
                f.write("direction,requested_delay,t_exp\nfwd,0.1,0.0\nfwd,nan,0.001\n")
            out = os.path.join(d, "x.csv")
            r = subprocess.run([TOOL, p, "--direction", "fwd", "--out", out], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2)  # a malformed input file
            self.assertIn(f"{p}:3: ", r.stderr)
            self.assertIn("finite", r.stderr)
            self.assertFalse(os.path.exists(out))

    @unittest.skipUnless(SIM, "TELEOP_SIM not set (run through CTest)")
    def test_simulator_replays_the_logged_delays_exactly(self):
        with tempfile.TemporaryDirectory() as d:
            rng = random.Random(11)
            n, dt = 3000, 0.001
            write_delays(os.path.join(d, "delays.csv"), n, dt, rng)
            trace = os.path.join(d, "fwd.csv")
            subprocess.run([TOOL, os.path.join(d, "delays.csv"), "--direction", "fwd", "--out", trace], check=True,
                           capture_output=True)
            with open(trace) as f:
                req = [float(r["delay"]) for r in csv.DictReader(f)]
            out = os.path.join(d, "sim")
            subprocess.run([SIM, "--config", os.path.join(ROOT, "config", "case1_sine.yaml"), "--quiet",
                            "--out", out, "--set", f"run.duration_s={n * dt}", "--set", "run.window_s=1",
                            "--set", "channel.forward.process=trace", "--set", "channel.forward.max_s=0.5",
                            "--set", f"channel.forward.trace_path={trace}"], check=True, capture_output=True)
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
            self.assertAlmostEqual(s["delay_fwd"]["requested_mean_s"], sum(req) / len(req), places=9)
            self.assertAlmostEqual(s["delay_fwd"]["requested_max_s"], max(req), places=9)

    @unittest.skipUnless(SIM, "TELEOP_SIM not set (run through CTest)")
    def test_replay_with_bursty_loss_and_outage_loses_the_same_samples(self):
        # Loss is drawn apart from the delays: replaying a run's delays with the run's loss keys and
        # seed loses the samples the run lost (the shaper's delays.csv lost set is the simulator's).
        with tempfile.TemporaryDirectory() as d:
            n, dt = 3000, 0.001
            write_delays(os.path.join(d, "delays.csv"), n, dt, random.Random(5))
            trace = os.path.join(d, "fwd.csv")
            subprocess.run([TOOL, os.path.join(d, "delays.csv"), "--direction", "fwd", "--out", trace], check=True,
                           capture_output=True)
            loss = ["channel.forward.loss_model=gilbert_elliott", "channel.forward.ge.p_good_to_bad=0.005",
                    "channel.forward.ge.p_bad_to_good=0.02", "channel.forward.outage=[[1,1.5]]", "run.seed=9"]
            runs = {}
            for name, process in (("original", ["channel.forward.process=uniform", "channel.forward.max_s=0.5"]),
                                  ("replay", ["channel.forward.process=trace", "channel.forward.max_s=0.5",
                                              f"channel.forward.trace_path={trace}"])):
                out = os.path.join(d, name)
                sets = [f"run.duration_s={n * dt}", "run.window_s=1"] + process + loss
                subprocess.run([SIM, "--config", os.path.join(ROOT, "config", "case1_sine.yaml"), "--quiet",
                                "--out", out] + [a for s in sets for a in ("--set", s)], check=True,
                               capture_output=True)
                with open(os.path.join(out, "summary.json")) as f:
                    runs[name] = json.load(f)["delay_fwd"]
            for key in ("loss_model", "lost", "lost_in_outage", "bad_state_fraction"):
                self.assertEqual(runs["replay"][key], runs["original"][key], key)
            self.assertEqual(runs["replay"]["lost_in_outage"], 500)  # t_exp in [1, 1.5) at 1 kHz
            self.assertGreater(runs["replay"]["lost"], 500)  # and the bursts


if __name__ == "__main__":
    unittest.main()
