"""What the benchmark scripts share: rendering a case, timing a tool, the results file.

Benchmarks print their figures and append them, with the date and the host, to a CSV file in
benchmarks/results/. Wall times on this shared 2-core machine are noisy: every script repeats
its runs and quotes medians, and compares settings only within one invocation.
"""

from __future__ import annotations

import csv
import datetime
import os
import platform
from pathlib import Path
from typing import Iterable, Mapping

from foampile.case import write_case
from foampile.openfoam.build import library_path
from foampile.openfoam.files import set_entries
from foampile.openfoam.tools import run_tool
from foampile.results import post_process
from foampile.run import RunFailed, RunRecord, run_case
from foampile.scene import Scene, load_scene

RESULTS_DIR = Path(__file__).resolve().parent / "results"


def render(case: Path, preset: str, overrides: Iterable[str] = ()) -> Path:
    write_case(load_scene(preset=preset, overrides=list(overrides)), case, library_path(report=lambda m: None))
    return case


def run_scene(scene: Scene, case: Path) -> RunRecord:
    """Write the scene's case and run it as `foampile run` does, quietly; the record of a failed run
    too (its status says how it ended)."""
    write_case(scene, case, library_path(report=lambda m: None))
    with open(os.devnull, "w") as quiet:
        try:
            return run_case(case, report=lambda m: None, progress_stream=quiet)
        except RunFailed as failed:
            return failed.record


def deposit_row(record: RunRecord, case: Path) -> dict:
    """The deposit of a run that left one (at rest, or creeping at the cap), post-processed: runout,
    final height and the last peak grain speed; nothing for a run that failed before."""
    if not record.status.has_deposit:
        return {}
    summary = post_process(case, report=lambda m: None)
    return {"runout_m": round(summary.runout_m, 5), "final_height_m": round(summary.final_height_m, 5),
            "final_peak_speed_m_per_s": summary.final_peak_speed_m_per_s}


def foam(case: Path, *args: str, log: str | None = None) -> float:
    """Run one OpenFOAM command in the case; returns its wall time. Fails loudly."""
    return run_tool(case, list(args), log_name=log)


def edit(case: Path, dictionary: str, entries: Mapping[str, object]) -> None:
    set_entries(case / dictionary, entries)


def fixed_steps(case: Path, steps: int, delta_t: float) -> None:
    """Make interFoam take exactly ``steps`` steps of ``delta_t``, writing only at the end."""
    edit(case, "system/controlDict", {
        "adjustTimeStep": "no", "deltaT": delta_t, "endTime": steps * delta_t,
        "writeControl": "timeStep", "writeInterval": steps,
    })


def append(name: str, rows: list[dict]) -> Path:
    """Append rows (with date and host) to benchmarks/results/NAME.csv; a row with a column the file
    does not have yet rewrites the file with the new header (older rows leave that column empty)."""
    RESULTS_DIR.mkdir(exist_ok=True)
    path = RESULTS_DIR / f"{name}.csv"
    stamp = {"date": datetime.date.today().isoformat(), "host": platform.node()}
    rows = [{**stamp, **row} for row in rows]
    old: list[dict] = []
    if path.exists():
        with open(path, newline="") as stream:
            old = list(csv.DictReader(stream))
    columns = list(dict.fromkeys([*(old[0] if old else {}), *(k for row in rows for k in row)]))
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, columns, restval="")
        writer.writeheader()
        writer.writerows([*old, *rows])
    return path
