"""bench/lib/pairs_table.py's two verdicts: the issue's absolute target (every node <= 0.1 % late ticks,
every release error p50 <= 50 us) and the same judged against the host's own jitter (late ticks <=
max(0.1 %, 1.5x the bare loop's)). Rows are built by hand at the bounds, one step inside and outside."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench", "lib"))
import pairs_table  # noqa: E402


def row(late_worst, bare_late, p50_worst=10.0, pairs=2, ok=2, merged=2):
    return {"pairs": pairs, "merged": merged, "ok": ok, "late_worst": late_worst, "bare_late": bare_late,
            "p50_worst": p50_worst}


class Verdicts(unittest.TestCase):
    def test_absolute_target_at_its_bounds(self):
        self.assertTrue(pairs_table.held(row(0.1, 0.0, 50.0)))
        self.assertFalse(pairs_table.held(row(0.1001, 0.0)))
        self.assertFalse(pairs_table.held(row(0.05, 0.0, 50.01)))

    def test_host_bound_is_the_larger_of_the_target_and_1_5x_the_bare_loop(self):
        self.assertTrue(pairs_table.held_vs_host(row(1.5, 1.0)))       # 1.5x a bare loop late 1 %
        self.assertFalse(pairs_table.held_vs_host(row(1.51, 1.0)))
        self.assertFalse(pairs_table.held(row(1.5, 1.0)))              # the absolute target is not moved
        self.assertTrue(pairs_table.held_vs_host(row(0.1, 0.01)))      # a quiet host: the target itself
        self.assertFalse(pairs_table.held_vs_host(row(0.11, 0.01)))
        self.assertFalse(pairs_table.held_vs_host(row(0.5, 1.0, 50.5)))  # release error still bounds it

    def test_a_failed_or_unmerged_pair_fails_both(self):
        for r in (row(0.0, 1.0, ok=1), row(0.0, 1.0, merged=1)):
            self.assertFalse(pairs_table.held(r))
            self.assertFalse(pairs_table.held_vs_host(r))


if __name__ == "__main__":
    unittest.main()
