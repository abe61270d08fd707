"""tools/teleop_cli.py, the command line of every Python tool: a single-valued option given twice is
a usage error (not the last kept), an abbreviated option is unknown, --set stays repeatable, and
teleop_study refuses --quick with --duration (one would silently win)."""

import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(REPO, "tools"))
import teleop_cli  # noqa: E402


def run(*argv):
    return subprocess.run(list(argv), capture_output=True, text=True, cwd=REPO, timeout=60)


class ParserTest(unittest.TestCase):
    def parser(self):
        ap = teleop_cli.ArgumentParser(prog="t")
        ap.add_argument("run_dir")
        ap.add_argument("-o", "--out")
        ap.add_argument("--format", choices=["png", "svg"], default="png")
        ap.add_argument("--set", action="append", default=[], dest="sets")
        ap.add_argument("--quiet", action="store_true")
        return ap

    def usage_error(self, argv):
        with self.assertRaises(SystemExit) as e:
            self.parser().parse_args(argv)
        self.assertEqual(e.exception.code, teleop_cli.EXIT_USAGE)

    def test_once_is_fine_and_set_is_repeatable(self):
        a = self.parser().parse_args(["d", "--format", "svg", "--set", "a=1", "--set", "a=2", "--quiet", "--quiet"])
        self.assertEqual((a.run_dir, a.format, a.sets, a.out), ("d", "svg", ["a=1", "a=2"], None))

    def test_a_repeated_single_valued_option_is_refused(self):
        self.usage_error(["d", "--format", "png", "--format", "svg"])
        self.usage_error(["d", "--out", "x", "-o", "y"])  # two spellings of one option
        self.usage_error(["d", "--out=x", "--out=x"])  # even with the same value

    def test_an_abbreviation_is_not_the_option(self):
        self.usage_error(["d", "--form", "svg"])

    def test_a_parser_parses_each_command_line_afresh(self):
        ap = self.parser()
        self.assertEqual(ap.parse_args(["d", "--format", "svg"]).format, "svg")
        self.assertEqual(ap.parse_args(["d", "--format", "png"]).format, "png")


class ToolsTest(unittest.TestCase):
    """The tools built on teleop_cli refuse before doing anything (exit 1, naming the option)."""

    def refused(self, r, text):
        self.assertEqual(r.returncode, teleop_cli.EXIT_USAGE, r.stdout + r.stderr)
        self.assertIn(text, r.stderr)

    def test_plot_run(self):
        self.refused(run(os.path.join(REPO, "tools", "plot_run"), "/nonexistent", "--format", "png", "--format", "svg"),
                     "plot_run: usage error: --format given twice")
        self.refused(run(os.path.join(REPO, "tools", "plot_run"), "/nonexistent", "--fig", "thesis"),
                     "plot_run: usage error: unrecognized arguments: --fig thesis")

    def test_delays_to_trace(self):
        self.refused(run(os.path.join(REPO, "tools", "delays_to_trace"), "x.csv", "--direction", "fwd",
                         "--direction", "bwd", "--out", "y.csv"), "delays_to_trace: usage error: --direction given twice")

    def test_hosts_file_and_pairs(self):
        lib = os.path.join(REPO, "launch_scripts", "lib")
        self.refused(run(sys.executable, os.path.join(lib, "hosts_file.py"), "plan", "config/hosts/example.yaml",
                         "--repo", REPO, "--config", "config/case1_sine.yaml", "--duration", "5", "--duration", "6"),
                     "hosts_file.py: usage error: --duration given twice")
        self.refused(run(sys.executable, os.path.join(lib, "pairs.py"), "prefix", "config/case1_sine.yaml",
                         "--pair", "a", "--pair", "b"), "pairs.py: usage error: --pair given twice")
        r = run(sys.executable, os.path.join(lib, "pairs.py"), "prefix", "config/case1_sine.yaml",
                "--set", "dds.topic_prefix=a", "--set", "dds.topic_prefix=b")
        self.assertEqual((r.returncode, r.stdout.strip()), (0, "b"), r.stderr)

    def test_teleop_study_quick_and_duration(self):
        out = os.path.join(tempfile.gettempdir(), f"teleop_cli_test_{os.getpid()}")
        r = run(os.path.join(REPO, "tools", "teleop_study"), "ch4", "--out", out, "--quick", "--duration", "5")
        self.refused(r, "teleop_study: usage error: --quick and --duration 5 cannot be combined")
        self.assertFalse(os.path.exists(out), "nothing written")
        self.refused(run(os.path.join(REPO, "tools", "teleop_study"), "ch4", "--out", out, "--jobs", "1", "--jobs", "2"),
                     "teleop_study: usage error: --jobs given twice")


if __name__ == "__main__":
    unittest.main()
