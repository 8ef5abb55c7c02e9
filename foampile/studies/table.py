"""``sweep.csv``: one row per case, its varied values then its results (docs/reports.md)."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, Sequence

from ..atomic import write_atomically
from ..run import Status
from .grid import ASPECT_RATIO, Axis
from .worker import CaseResult

RESULTS_FILE = "sweep.csv"
RESULT_COLUMNS = (
    "status",
    "runout_m",
    "final_height_m",
    "far_wall_reached",
    "tail_fraction",
    "time_to_rest_s",
    "t_final_s",
    "wall_time_s",
    "time_steps",
    "cpu_time_s",
    "grain_volume_error",
    "cells",
    "reason",
    "solver",
    "max_courant",
    "foampile_version",
)


def result_row(result: CaseResult) -> dict[str, Any]:
    s = result.summary
    return {
        "status": result.status,
        "runout_m": s.runout_m if s else None,
        "final_height_m": s.final_height_m if s else None,
        # True: the deposit lies against the far wall, its runout_m the box's length (a lower bound).
        "far_wall_reached": s.far_wall_reached if s else None,
        # The share of the grains beyond the runout, in a film below its threshold (docs/model.md).
        "tail_fraction": s.tail_fraction if s else None,
        "time_to_rest_s": s.time_to_rest_s if s else None,
        "t_final_s": s.t_final_s if s else None,
        "wall_time_s": s.wall_time_s if s else None,
        "time_steps": s.time_steps if s else None,
        "cpu_time_s": s.cpu_time_s if s else None,
        "grain_volume_error": s.grain_volume_error if s else None,
        "cells": s.cells if s else None,
        "reason": result.reason,
        **case_settings(result),
    }


def case_settings(result: CaseResult) -> dict[str, Any]:
    """The solver, its Courant number ("auto" resolved for it) and the foampile version the case
    was set up with, from its case.json: a row's numbers depend on them as on the varied keys, and
    the defaults change between versions (None for a case never set up)."""
    r = result.resolved
    return {
        "solver": r.scene.numerics.solver if r else None,
        "max_courant": r.max_courant if r else None,
        "foampile_version": r.foampile_version if r else None,
    }


def write_results_csv(path: Path, axes: Sequence[Axis], results: Sequence[CaseResult]) -> None:
    varied = [a.key for a in axes]
    derived = ["pile.length", "pile.height"] if ASPECT_RATIO in varied else []

    def write(partial: Path) -> None:
        with open(partial, "w", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(["case", *varied, *derived, *RESULT_COLUMNS])
            for r in results:
                pile = r.summary.scene["pile"] if r.summary else {}
                row = result_row(r)
                writer.writerow(
                    [
                        r.name,
                        *(r.values[k] for k in varied),
                        *(pile.get(k.split(".")[1], "") for k in derived),
                        *("" if row[c] is None else row[c] for c in RESULT_COLUMNS),
                    ]
                )

    write_atomically(path, write)


def format_result(result: CaseResult) -> str:
    s = result.summary
    if s is None:
        return f"{result.name}: {result.status}" + (f" ({result.reason})" if result.reason else "")
    rest = f"time to rest {s.time_to_rest_s:.3g} s" if s.time_to_rest_s is not None else "not at rest"
    if result.status == Status.AT_END_TIME:
        rest = f"stopped at t = {s.t_final_s:.3g} s as asked, " + (rest if s.at_rest else "not at rest")
    wall = f", {s.wall_time_s:.1f} s wall" if s.wall_time_s is not None else ""
    if s.layer_said is not None:  # no runout, no rest
        return f"{result.name}: {result.status}, {s.layer_said}{wall}"
    return (
        f"{result.name}: {result.status}, runout {100 * s.runout_m:.1f} cm{s.far_wall_note},"
        f" final height {100 * s.final_height_m:.1f} cm, {rest}{wall}"
    )
