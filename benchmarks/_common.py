"""What the benchmark scripts share: rendering a case, timing a tool, reading a log, the results file.

Benchmarks print their figures and append them, with the date and the host, to a CSV file in
benchmarks/results/. Wall times on this shared 2-core machine are noisy: every script repeats
its runs and quotes medians, and compares settings only within one invocation.
"""

from __future__ import annotations

import csv
import datetime
import platform
import re
import statistics
import subprocess
import time
from pathlib import Path
from typing import Iterable, Mapping

from foampile.case import write_case
from foampile.config import load_scene
from foampile.native import library_path
from foampile.openfoam import openfoam_env

RESULTS_DIR = Path(__file__).resolve().parent / "results"


def render(case: Path, preset: str, overrides: Iterable[str] = ()) -> Path:
    return write_case(load_scene(preset=preset, overrides=list(overrides)), case, library_path(report=lambda m: None))


def foam(case: Path, *args: str, log: str | None = None) -> float:
    """Run one OpenFOAM command in the case; returns its wall time. Fails loudly."""
    started = time.perf_counter()
    with open(case / (log or f"log.{args[0]}"), "w") as out:
        subprocess.run(list(args), cwd=case, env=openfoam_env(), stdout=out, stderr=subprocess.STDOUT, check=True)
    return time.perf_counter() - started


def set_entries(case: Path, dictionary: str, entries: Mapping[str, str]) -> None:
    for key, value in entries.items():
        foam(case, "foamDictionary", "-entry", key, "-set", value, dictionary, log="log.foamDictionary")


def fixed_steps(case: Path, steps: int, delta_t: float) -> None:
    """Make interFoam take exactly ``steps`` steps of ``delta_t``, writing only at the end."""
    set_entries(case, "system/controlDict", {
        "adjustTimeStep": "no", "deltaT": repr(delta_t), "endTime": repr(steps * delta_t),
        "writeControl": "timeStep", "writeInterval": str(steps),
    })


def solver_iterations(log: Path) -> dict[str, float]:
    """Mean linear-solver iterations per solve of each field, from an interFoam log."""
    counts: dict[str, list[int]] = {}
    for line in log.read_text(errors="replace").splitlines():
        if m := re.search(r"Solving for (\S+), Initial residual = \S+, Final residual = \S+, No Iterations (\d+)", line):
            counts.setdefault(m.group(1), []).append(int(m.group(2)))
    return {field: statistics.fmean(n) for field, n in counts.items()}


def append(name: str, rows: list[dict]) -> Path:
    """Append rows (with date and host) to benchmarks/results/NAME.csv."""
    RESULTS_DIR.mkdir(exist_ok=True)
    path = RESULTS_DIR / f"{name}.csv"
    stamp = {"date": datetime.date.today().isoformat(), "host": platform.node()}
    rows = [{**stamp, **row} for row in rows]
    new = not path.exists()
    with open(path, "a", newline="") as stream:
        writer = csv.DictWriter(stream, list(rows[0]))
        if new:
            writer.writeheader()
        writer.writerows(rows)
    return path
