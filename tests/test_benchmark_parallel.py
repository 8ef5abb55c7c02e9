"""benchmarks/parallel_speedup.py's figures, on made-up wall times: the ratio of the medians, each
repeat's own pair, the same per step, and whether the cores were free (the runs themselves are the
benchmark's)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import parallel_speedup  # noqa: E402


def test_each_repeat_is_judged_against_the_serial_run_beside_it() -> None:
    # A slow spell in the second repeat slows both of its runs: its pair still says 2x, while the
    # ratio of the medians mixes the repeats.
    walls = {1: [10.0, 20.0, 11.0], 2: [5.0, 10.0, 7.0]}
    steps = {1: [100, 100, 100], 2: [100, 100, 100]}
    figures = parallel_speedup.speedups(walls, steps, side_by_side=[10.0, 20.0, 11.0])
    assert figures[2]["speedup"] == pytest.approx(11.0 / 7.0)
    assert figures[2]["median_paired_speedup"] == pytest.approx(2.0)


def test_a_run_that_rests_later_is_also_judged_per_step() -> None:
    walls = {1: [30.0, 30.0], 2: [20.0, 20.0]}
    steps = {1: [963, 963], 2: [1029, 1029]}
    figures = parallel_speedup.speedups(walls, steps, side_by_side=[30.0, 30.0])
    assert figures[2]["median_paired_speedup"] == pytest.approx(1.5)
    assert figures[2]["median_paired_speedup_per_step"] == pytest.approx(1.5 * 1029 / 963)


def test_copies_run_at_once_say_whether_the_cores_were_free() -> None:
    walls = {1: [10.0, 10.0, 10.0], 2: [6.0, 6.0, 6.0]}
    steps = {1: [50] * 3, 2: [50] * 3}
    free = parallel_speedup.speedups(walls, steps, side_by_side=[10.0, 10.2, 9.9])
    busy = parallel_speedup.speedups(walls, steps, side_by_side=[16.0, 15.0, 17.0])
    assert free[2]["core_availability"] == pytest.approx(1.0)
    assert busy[2]["core_availability"] == pytest.approx(10.0 / 16.0)  # the speed, alone over side by side
