"""Benchmark 2: what our viscosity law costs, against Newtonian grains on the same problem and solver.

    python benchmarks/viscosity_cost.py [--steps 200] [--repeats 3]

Case I at its default mesh is run to t = 0.15 s (the pile in full collapse); from that state the
same number of fixed time steps is taken three ways: with the MohrCoulombVonMises law, with
Newtonian grains as viscous as the law's median over the grains at that moment, and with
Newtonian grains as thin as water. Same mesh, schemes, solvers (the scene's: granularInterFoam by
default, `--set numerics.solver=interFoam` for the stock one) and function objects. Printed:
median time per cell-step and the linear-solver iterations per solve of each field (where the time
goes), appended to results/viscosity_cost.csv.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
from pathlib import Path

from _common import append, edit, fixed_steps, foam, render

from foampile.case import ALPHA_FIELD
from foampile.openfoam.files import case_application, cell_count, read_scalar, solver_iterations
from foampile.scene import BULK_ALPHA

START = "0.15"


def grain_viscosity_median(case: Path) -> float:
    nu, alpha = read_scalar(case, START, "nu1"), read_scalar(case, START, ALPHA_FIELD)
    return float(statistics.median(nu[alpha > BULK_ALPHA]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--delta-t", type=float, default=5e-4)
    parser.add_argument("--set", action="append", default=[], help="a scene key for every case (KEY=VALUE)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        base = render(Path(tmp) / "base", "case-i",
                      [f"numerics.end_time={START}", f"numerics.write_interval={START}", *args.set])
        solver = case_application(base)
        for tool in ("blockMesh", "setFields", solver):
            foam(base, tool)
        median_nu = grain_viscosity_median(base)
        variants = {
            "MohrCoulombVonMises": None,
            f"Newtonian nu={median_nu:.3g} (median of the law)": median_nu,
            "Newtonian nu=1e-06 (water)": 1e-6,
        }
        cells = cell_count(base)
        rows = []
        for label, nu in variants.items():
            walls, iterations = [], {}
            for repeat in range(args.repeats):
                case = Path(tmp) / f"v{len(rows)}-{repeat}"
                shutil.copytree(base, case, ignore=shutil.ignore_patterns("postProcessing", "log.*"))
                fixed_steps(case, args.steps, args.delta_t)
                edit(case, "system/controlDict", {"startFrom": "startTime", "startTime": START,
                                                  "endTime": float(START) + args.steps * args.delta_t})
                if nu is not None:
                    edit(case, "constant/transportProperties", {"grains.transportModel": "Newtonian", "grains.nu": nu})
                walls.append(foam(case, solver))
                iterations = solver_iterations(case / f"log.{solver}")
            per_cell_step = statistics.median(walls) / (cells * args.steps)
            row = {"solver": solver, "variant": label, "cells": cells, "steps": args.steps, "median_wall_s": round(statistics.median(walls), 3),
                   "us_per_cell_step": round(per_cell_step * 1e6, 3),
                   "iterations": " ".join(f"{k}:{v:.1f}" for k, v in sorted(iterations.items()))}
            rows.append(row)
            print(row, flush=True)
    law, viscous, water = (r["us_per_cell_step"] for r in rows)
    print(f"law / equally viscous Newtonian = {law / viscous:.2f}; law / water-like Newtonian = {law / water:.2f}")
    print("appended to", append("viscosity_cost", rows))


if __name__ == "__main__":
    main()
