"""Benchmark 3: speed-up on 2 MPI ranks for a case of 20k cells or more.

    python benchmarks/parallel_speedup.py [--cell-size 0.002] [--steps 300] [--repeats 3] [--split x|y]

Case II at 2 mm cells (22,752 cells) takes the same fixed number of time steps from rest, serial and
on 2 ranks (decomposePar along x, mpirun as root); the medians and their ratio are printed and
appended to results/parallel_speedup.csv. The step, 4e-4 s, is about the mean Courant-limited
step of that run to rest (2237 steps to t = 0.84 s), with the scene's own pressure correctors
(13 at 2 mm), so the work per step is what a real run does.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
from pathlib import Path

from _common import append, edit, fixed_steps, foam, render

from foampile.openfoam.files import cell_count


# decomposeParDict entries per way of cutting the box in two (Debian's OpenFOAM is built without
# scotch: its decomposition exits in dummyScotchDecomp).
SPLITS = {"x": {"method": "simple", "simpleCoeffs.n": "(2 1 1)"},
          "y": {"method": "simple", "simpleCoeffs.n": "(1 2 1)"}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cell-size", type=float, default=0.002)
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--delta-t", type=float, default=4e-4)
    parser.add_argument("--split", choices=sorted(SPLITS), default="x",
                        help="how the box is cut in two: along x (foampile's) or along y")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        base = render(Path(tmp) / "base", "case-ii", [f"numerics.cell_size={args.cell_size}"])
        foam(base, "blockMesh")
        foam(base, "setFields")
        fixed_steps(base, args.steps, args.delta_t)
        cells = cell_count(base)
        medians = {}
        rows = []
        for ranks in (1, 2):
            walls = []
            for repeat in range(args.repeats):
                case = Path(tmp) / f"np{ranks}-{repeat}"
                shutil.copytree(base, case)
                if ranks == 1:
                    walls.append(foam(case, "interFoam"))
                else:
                    edit(case, "system/decomposeParDict", {"numberOfSubdomains": 2, **SPLITS[args.split]})
                    foam(case, "decomposePar")
                    walls.append(foam(case, "mpirun", "-np", "2", "interFoam", "-parallel", log="log.interFoam"))
            medians[ranks] = statistics.median(walls)
            rows.append({"cells": cells, "steps": args.steps, "ranks": ranks, "split": args.split,
                         "median_wall_s": round(medians[ranks], 3),
                         "walls_s": " ".join(f"{w:.2f}" for w in walls)})
            print(rows[-1], flush=True)
    speedup = medians[1] / medians[2]
    for row in rows:
        row["speedup"] = round(speedup, 3)
    print(f"{cells} cells, {args.steps} steps: speed-up on 2 ranks {speedup:.2f}x")
    print("appended to", append("parallel_speedup", rows))


if __name__ == "__main__":
    main()
