"""Benchmark 3: speed-up on 2 MPI ranks (or more) for a case of 20k cells or more.

    python benchmarks/parallel_speedup.py [--solver granularInterFoam|interFoam] [--cell-size 0.002]
                                          [--steps 300] [--repeats 3] [--split x|y] [--ranks 1,2]
                                          [--fv-solution solvers.p_rgh.ENTRY=VALUE ...]

Case II at 2 mm cells (22,752 cells) takes the same fixed number of time steps from rest, serial and
on 2 ranks (decomposePar along x, mpirun as root); the medians and their ratio are printed and
appended to results/parallel_speedup.csv. The step is about the mean Courant-limited step of that
run to rest with the solver's own settings, so the work per step is what a real run does:
granularInterFoam 8e-4 s (Courant 0.5 over the grains, 2 correctors), interFoam 4e-4 s (2237 steps
to t = 0.84 s at Courant 0.25, 13 correctors at 2 mm). ``--ranks`` takes more counts than the
machine's cores as foampile's runner does, with mpirun's --oversubscribe (each rank then waits for
a core: a count above the cores measures the decomposition's overhead, not a speed-up); every
count's speed-up is against the serial run of the same invocation (1 must be among them).
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
from pathlib import Path

from _common import append, edit, fixed_steps, foam, render

from foampile.openfoam.files import cell_count
from foampile.run.parallel import solver_command


# decomposeParDict entries per way of cutting the box in two (Debian's OpenFOAM is built without
# scotch: its decomposition exits in dummyScotchDecomp).
STEPS = {"granularInterFoam": 8e-4, "interFoam": 4e-4}
SPLITS = {"x": "({ranks} 1 1)", "y": "(1 {ranks} 1)"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cell-size", type=float, default=0.002)
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--solver", choices=sorted(STEPS), default="granularInterFoam")
    parser.add_argument("--delta-t", type=float, help="the fixed step [s] (default: the solver's, STEPS)")
    parser.add_argument("--split", choices=sorted(SPLITS), default="x",
                        help="how the box is cut in two: along x (foampile's) or along y")
    parser.add_argument("--ranks", default="1,2", help="the rank counts, comma-separated, 1 among them")
    parser.add_argument("--fv-solution", action="append", default=[], metavar="ENTRY=VALUE",
                        help="an fvSolution entry set in every run (dotted: solvers.p_rgh.nCellsInCoarsestLevel=50)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        base = render(Path(tmp) / "base", "case-ii", [f"numerics.cell_size={args.cell_size}",
                                                         f"numerics.solver={args.solver}"])
        foam(base, "blockMesh")
        foam(base, "setFields")
        delta_t = args.delta_t or STEPS[args.solver]
        fixed_steps(base, args.steps, delta_t)
        settings = dict(entry.split("=", 1) for entry in args.fv_solution)
        if settings:
            edit(base, "system/fvSolution", settings)
        cells = cell_count(base)
        medians = {}
        rows = []
        try:
            counts = sorted({int(r) for r in args.ranks.split(",")})
        except ValueError:
            parser.error(f"--ranks {args.ranks!r}: whole numbers, comma-separated")
        if 1 not in counts or counts[0] < 1:
            parser.error("--ranks: counts of at least 1, 1 among them (the speed-ups are against the serial run)")
        for ranks in counts:
            walls = []
            for repeat in range(args.repeats):
                case = Path(tmp) / f"np{ranks}-{repeat}"
                shutil.copytree(base, case)
                if ranks > 1:  # as foampile.run.parallel.arrange cuts a case, with the y split besides
                    edit(case, "system/decomposeParDict", {"numberOfSubdomains": ranks, "method": "simple",
                                                           "simpleCoeffs.n": SPLITS[args.split].format(ranks=ranks)})
                    foam(case, "decomposePar")
                walls.append(foam(case, *solver_command(args.solver, ranks), log=f"log.{args.solver}"))
            medians[ranks] = statistics.median(walls)
            rows.append({"solver": args.solver, "delta_t_s": delta_t, "cells": cells, "steps": args.steps,
                         "ranks": ranks, "split": args.split, "fv_solution": " ".join(args.fv_solution),
                         "median_wall_s": round(medians[ranks], 3),
                         "walls_s": " ".join(f"{w:.2f}" for w in walls)})
            print(rows[-1], flush=True)
    for row in rows:
        row["speedup"] = round(medians[1] / medians[row["ranks"]], 3)
    for ranks in counts[1:]:
        print(f"{cells} cells, {args.steps} steps: speed-up on {ranks} ranks {medians[1] / medians[ranks]:.2f}x")
    print("appended to", append("parallel_speedup", rows))


if __name__ == "__main__":
    main()
