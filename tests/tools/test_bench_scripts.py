"""bench/sim_wall.sh and bench/step_instructions.sh: bad arguments are refused with the option named,
and a short real run prints its figures (the simulator against itself is identical; a count is positive
and the same build counted twice gives the same instructions: callgrind's count is deterministic)."""
import os
import re
import shutil
import subprocess
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIM = os.environ.get("TELEOP_SIM", "")
BUILD = os.path.dirname(os.path.dirname(SIM)) if SIM else ""


def run(args, timeout=300):
    return subprocess.run(args, cwd=REPO, capture_output=True, text=True, timeout=timeout)


class BadArguments(unittest.TestCase):
    def check_refused(self, script, args, needle):
        r = run(["bash", os.path.join(REPO, "bench", script)] + args)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn(needle, r.stderr)

    def test_sim_wall(self):
        self.check_refused("sim_wall.sh", ["--runs", "0"], "--runs: must be a positive integer")
        self.check_refused("sim_wall.sh", ["--frobnicate"], "unknown argument '--frobnicate'")
        self.check_refused("sim_wall.sh", ["--config"], "option --config needs a value")
        self.check_refused("sim_wall.sh", ["--sim", "/nonexistent/teleop_sim"], "not an executable: /nonexistent/teleop_sim")

    def test_step_instructions(self):
        self.check_refused("step_instructions.sh", ["--steps", "0"], "--steps: must be positive")
        self.check_refused("step_instructions.sh", ["--warmup", "-3"], "--warmup: must be a non-negative integer")
        self.check_refused("step_instructions.sh", ["--top", "x"], "--top: must be a non-negative integer")
        self.check_refused("step_instructions.sh", ["--bogus"], "unknown argument '--bogus'")
        if shutil.which("valgrind"):
            self.check_refused("step_instructions.sh", ["--build-dir", "/nonexistent"], "not built: /nonexistent/bench/step_count")


@unittest.skipUnless(SIM, "TELEOP_SIM is not set (run through ctest)")
class RealRuns(unittest.TestCase):
    def test_sim_wall_against_itself(self):
        r = run(["bash", "bench/sim_wall.sh", "--sim", SIM, "--baseline", SIM, "--runs", "1", "--duration", "0.2",
                 "--set", "run.window_s=0.1"])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("outputs: identical to the baseline", r.stdout)
        self.assertEqual(len(re.findall(r"fixed cost \(a 10 ms run\): wall [0-9.]+ ms", r.stdout)), 2, r.stdout)

    @unittest.skipUnless(shutil.which("valgrind"), "valgrind is not installed")
    def test_step_instructions_counts(self):
        if not os.access(os.path.join(BUILD, "bench", "step_count"), os.X_OK):
            self.skipTest("step_count is not built in " + BUILD)
        r = run(["bash", "bench/step_instructions.sh", "--build-dir", BUILD, "--baseline-build-dir", BUILD,
                 "--warmup", "20", "--steps", "100", "--top", "3"])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        counts = [int(c) for c in re.findall(r": (\d+) instructions per step", r.stdout)]
        self.assertEqual(len(counts), 2, r.stdout)
        self.assertGreater(counts[0], 1000)  # a 2-link step is thousands of instructions
        self.assertEqual(counts[0], counts[1], r.stdout)
        self.assertGreaterEqual(len(re.findall(r"^ +\d+  \S", r.stdout, re.M)), 3, r.stdout)


if __name__ == "__main__":
    unittest.main()
