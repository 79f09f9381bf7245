# SPDX-License-Identifier: Apache-2.0
"""tests/bench/test_figures.py — benchlib.figures: median (min–max), deterministic counts,
the ABBA order and repeat()'s failure message, on values whose answers are counted by hand."""
import contextlib
import io
import unittest

from benchlib import figures
from benchlib.command import MeasurementError


class Spread(unittest.TestCase):
    def test_even_count_median_is_mean_of_middle_two(self):
        # sorted 1, 2, 3, 10: median (2 + 3) / 2 = 2.5
        self.assertEqual(figures.spread([3.0, 1.0, 10.0, 2.0]), "2.5 (1.0–10.0)")

    def test_odd_count_and_digits(self):
        self.assertEqual(figures.spread([5.0, 1.0, 3.0], 2), "3.00 (1.00–5.00)")
        self.assertEqual(figures.spread([0.4, 1.6, 1.0], 0), "1 (0–2)")

    def test_one_value_has_no_range(self):
        self.assertEqual(figures.spread([1.234], 2), "1.23")

    def test_median_of(self):
        self.assertEqual(figures.median_of([1, 2, 3, 100]), "2.5")
        self.assertEqual(figures.median_of([7.25], 2), "7.25")


class SameValue(unittest.TestCase):
    def test_every_run_the_same(self):
        self.assertEqual(figures.same_value([7, 7, 7]), "7")

    def test_runs_differ_lists_each_value_once_in_first_seen_order(self):
        self.assertEqual(figures.same_value([8, 7, 8, 9]), "8 / 7 / 9 (runs differ)")


class Abba(unittest.TestCase):
    def test_order(self):
        self.assertEqual(figures.abba("engine", "pool"), ("engine", "pool", "pool", "engine"))

    def test_linear_drift_weighs_on_both_alike(self):
        # a load rising by one unit per slot: slots 0..3; each mode's mean slot is 1.5
        order = figures.abba("a", "b")
        for mode in ("a", "b"):
            slots = [k for k, m in enumerate(order) if m == mode]
            self.assertEqual(len(slots), 2)
            self.assertEqual(sum(slots) / 2, 1.5)


class Repeat(unittest.TestCase):
    def quiet(self, *args):
        with contextlib.redirect_stderr(io.StringIO()) as err:
            return figures.repeat(*args), err.getvalue()

    def test_results_in_order_with_progress(self):
        it = iter([10, 20, 30])
        res, err = self.quiet("x", 3, lambda: next(it), lambda r: f"got {r}")
        self.assertEqual(res, [10, 20, 30])
        self.assertIn("bench: x run 3/3: got 30\n", err)

    def test_failing_run_named_with_the_runs_before_it(self):
        calls = []

        def measure():
            calls.append(1)
            if len(calls) == 2:
                raise MeasurementError("boom")
            return len(calls)

        with self.assertRaises(MeasurementError) as cm:
            self.quiet("x", 3, measure, lambda r: f"r{r}")
        self.assertEqual(str(cm.exception), "run 2/3: boom (runs before it: ['r1'])")


if __name__ == "__main__":
    unittest.main()
