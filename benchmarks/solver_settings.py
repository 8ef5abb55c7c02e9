"""Benchmark 4: the solver settings that matter, each timed to rest with its answer.

    python benchmarks/solver_settings.py [--preset case-i] [--repeats 3]

From the preset's defaults, one setting is changed at a time (velocity solver, pressure solver,
pressure correctors, Courant number, write interval; interFoam and its own settings); each variant
runs to rest --repeats times. Printed: median wall and CPU time, runout and final height against the
defaults; appended to results/solver_settings.csv. The defaults in templates/system/fvSolution are
the first row.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
from pathlib import Path

from _common import append, render

from foampile.results import post_process
from foampile.run import RunFailed, Status, run_case

# Each variant is scene overrides: the solver settings are scene keys (`foampile keys numerics`).
VARIANTS: dict[str, list[str]] = {
    "defaults (granularInterFoam, Co 0.5, 2 correctors, U PBiCGStab+DILU, p_rgh GAMG, write 0.05 s)": [],
    "U smoothSolver symGaussSeidel": ["numerics.velocity_solver=smoothSolver"],
    "p_rgh PCG": ["numerics.pressure_solver=PCG"],
    "6 pressure correctors": ["numerics.pressure_correctors=6"],
    "4 pressure correctors": ["numerics.pressure_correctors=4"],
    "Courant 0.25": ["numerics.max_courant=0.25", "numerics.max_alpha_courant=0.25"],
    "write every 0.01 s": ["numerics.write_interval=0.01"],
    "interFoam (its defaults: Co 0.25 over every cell, auto PISO correctors, PCG)": ["numerics.solver=interFoam"],
    "interFoam, 3 pressure correctors": ["numerics.solver=interFoam", "numerics.pressure_correctors=3"],
    "interFoam, momentum predictor off": ["numerics.solver=interFoam", "numerics.momentum_predictor=false"],
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="case-i")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp, open(os.devnull, "w") as quiet:
        for n, (label, overrides) in enumerate(VARIANTS.items()):
            walls, cpus, summary, status = [], [], None, Status.AT_REST
            for repeat in range(args.repeats):
                case = render(Path(tmp) / f"v{n}-{repeat}", args.preset, overrides)
                try:
                    record = run_case(case, report=lambda m: None, progress_stream=quiet)
                    walls.append(record.wall_time_s)
                    cpus.append(record.cpu_time_s or 0.0)
                    summary = post_process(case, report=lambda m: None)
                except RunFailed as failed:
                    status = failed.record.status
                    walls.append(failed.record.wall_time_s)
            row = {"preset": args.preset, "variant": label, "status": status,
                   "median_wall_s": round(statistics.median(walls), 2),
                   "median_cpu_s": round(statistics.median(cpus), 2) if cpus else "",
                   "runout_m": round(summary.runout_m, 4) if summary else "",
                   "final_height_m": round(summary.final_height_m, 4) if summary else "",
                   "t_rest_s": summary.t_final_s if summary else ""}
            rows.append(row)
            print(row, flush=True)
    base = rows[0]
    for row in rows[1:]:
        if row["runout_m"] != "":
            print(f"{row['variant']}: wall x{row['median_wall_s'] / base['median_wall_s']:.2f},"
                  f" CPU x{row['median_cpu_s'] / base['median_cpu_s']:.2f},"
                  f" runout {100 * (row['runout_m'] / base['runout_m'] - 1):+.1f} %,"
                  f" final height {100 * (row['final_height_m'] / base['final_height_m'] - 1):+.1f} %")
    print("appended to", append("solver_settings", rows))


if __name__ == "__main__":
    main()
