"""Benchmark 3: speed-up on 2 MPI ranks (or more) for a case of 20k cells or more.

    python benchmarks/parallel_speedup.py [--solver granularInterFoam|interFoam] [--cell-size 0.002]
                                          [--steps 300 | --to-rest] [--repeats 3] [--split x|y]
                                          [--ranks 1,2] [--fv-solution solvers.p_rgh.ENTRY=VALUE ...]

Case II at 2 mm cells (22,752 cells) takes the same fixed number of time steps from rest, serial and
on 2 ranks (decomposePar along x, mpirun as root); the medians and their ratio are printed and
appended to results/parallel_speedup.csv. The step is about the mean Courant-limited step of that
run to rest with the solver's own settings, so the work per step is what a real run does:
granularInterFoam 8e-4 s (Courant 0.5 over the grains, 2 correctors), interFoam 4e-4 s (2237 steps
to t = 0.84 s at Courant 0.25, 13 correctors at 2 mm). With ``--to-rest`` the preset runs instead
as `foampile run --np N` runs it, to rest with its own step, and the whole run's wall time and its
wall time per step are compared (a run on two ranks may rest some steps later than the serial one).

Each run's solver CPU time (the master rank's on several ranks) is recorded beside its wall time.
The counts run interleaved within each repeat, and each repeat also runs the serial case twice at
once, one copy per core: this machine is shared, and a slow spell then falls on every count alike,
and the copies say whether the two cores were free ("core_availability": the serial run's wall time
alone over each copy's, 1 when they were). Besides the ratio of the medians, the median of each
repeat's own pair (serial against parallel, run next to each other) is quoted.

``--ranks`` takes more counts than the machine's cores as foampile's runner does, with mpirun's
--oversubscribe (each rank then waits for a core: a count above the cores measures the
decomposition's overhead, not a speed-up); every count's speed-up is against the serial run of the
same invocation (1 must be among them).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from _common import append, edit, fixed_steps, foam, render

from foampile.openfoam.files import cell_count, solver_cost
from foampile.run import run_case
from foampile.run.parallel import solver_command

# decomposeParDict entries per way of cutting the box in two (Debian's OpenFOAM is built without
# scotch: its decomposition exits in dummyScotchDecomp).
STEPS = {"granularInterFoam": 8e-4, "interFoam": 4e-4}
SPLITS = {"x": "({ranks} 1 1)", "y": "(1 {ranks} 1)"}


def paired(serial: list[float], times: list[float]) -> list[float]:
    """Each repeat's serial wall time over its own parallel one, run next to it."""
    return [one / many for one, many in zip(serial, times, strict=True)]


def speedups(walls: dict[int, list[float]], steps: dict[int, list[int]],
             side_by_side: list[float]) -> dict[int, dict[str, float]]:
    """Per rank count, from each repeat's wall times and steps (the serial count is 1): the ratio of
    the medians, the median of each repeat's own pair (serial over parallel, run next to each
    other), the same per step (a run on more ranks may rest some steps later), and the cores'
    availability, the median of the serial run alone over each of two copies run at once."""
    serial = walls[1]
    availability = statistics.median(alone / both for alone, both in zip(serial, side_by_side, strict=True))
    figures = {}
    for ranks, times in walls.items():
        pairs = paired(serial, times)
        per_step = [(one / n1) / (many / n)
                    for one, n1, many, n in zip(serial, steps[1], times, steps[ranks], strict=True)]
        figures[ranks] = {"speedup": statistics.median(serial) / statistics.median(times),
                          "median_paired_speedup": statistics.median(pairs),
                          "median_paired_speedup_per_step": statistics.median(per_step),
                          "core_availability": availability}
    return figures


def run_fixed(base: Path, case: Path, solver: str, ranks: int, split: str, steps: int) -> tuple[float, int]:
    """The fixed steps of ``base``'s copy on ``ranks`` ranks: (wall time, steps)."""
    shutil.copytree(base, case)
    if ranks > 1:  # as foampile.run.parallel.arrange cuts a case, with the y split besides
        edit(case, "system/decomposeParDict", {"numberOfSubdomains": ranks, "method": "simple",
                                               "simpleCoeffs.n": SPLITS[split].format(ranks=ranks)})
        foam(case, "decomposePar")
    return foam(case, *solver_command(solver, ranks), log=f"log.{solver}"), steps


def run_to_rest(base: Path, case: Path, ranks: int) -> tuple[float, int]:
    """``base``'s copy (rendered, not run) to rest as `foampile run --np ranks` runs it: (the whole
    run's wall time, what its user waits for: meshing, filling and cutting the box included; steps)."""
    shutil.copytree(base, case)
    with open(os.devnull, "w") as quiet:
        record = run_case(case, ranks=ranks, report=lambda m: None, progress_stream=quiet)
    return record.wall_time_s, record.steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cell-size", type=float, default=0.002)
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--to-rest", action="store_true",
                        help="run the preset to rest with its own step instead of --steps fixed ones")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--solver", choices=sorted(STEPS), default="granularInterFoam")
    parser.add_argument("--delta-t", type=float, help="the fixed step [s] (default: the solver's, STEPS)")
    parser.add_argument("--split", choices=sorted(SPLITS), default="x",
                        help="how the box is cut in two: along x (foampile's) or along y")
    parser.add_argument("--ranks", default="1,2", help="the rank counts, comma-separated, 1 among them")
    parser.add_argument("--fv-solution", action="append", default=[], metavar="ENTRY=VALUE",
                        help="an fvSolution entry set in every run (dotted: solvers.p_rgh.nCellsInCoarsestLevel=50)")
    args = parser.parse_args()
    try:
        counts = sorted({int(r) for r in args.ranks.split(",")})
    except ValueError:
        parser.error(f"--ranks {args.ranks!r}: whole numbers, comma-separated")
    if 1 not in counts or counts[0] < 1:
        parser.error("--ranks: counts of at least 1, 1 among them (the speed-ups are against the serial run)")
    if args.to_rest and args.split != "x":
        parser.error("--to-rest runs as foampile cuts a case (along x): --split y is for fixed steps")
    with tempfile.TemporaryDirectory() as tmp:
        base = render(Path(tmp) / "base", "case-ii", [f"numerics.cell_size={args.cell_size}",
                                                         f"numerics.solver={args.solver}"])
        settings = dict(entry.split("=", 1) for entry in args.fv_solution)
        if settings:
            edit(base, "system/fvSolution", settings)
        delta_t: float | str = "own"
        if not args.to_rest:
            foam(base, "blockMesh")
            foam(base, "setFields")
            delta_t = args.delta_t or STEPS[args.solver]
            fixed_steps(base, args.steps, delta_t)

        def one(case: Path, ranks: int) -> tuple[float, int]:
            if args.to_rest:
                return run_to_rest(base, case, ranks)
            return run_fixed(base, case, args.solver, ranks, args.split, args.steps)

        walls: dict[int, list[float]] = {ranks: [] for ranks in counts}
        steps: dict[int, list[int]] = {ranks: [] for ranks in counts}
        cpus: dict[int, list[float]] = {ranks: [] for ranks in counts}
        side_by_side: list[float] = []
        for repeat in range(args.repeats):
            for ranks in counts:
                case = Path(tmp) / f"np{ranks}-{repeat}"
                wall, taken = one(case, ranks)
                walls[ranks].append(wall)
                steps[ranks].append(taken)
                # The solver's own CPU time (the master rank's on several): beside the wall time,
                # it says how much of a slow run was the machine's.
                cpus[ranks].append(solver_cost(case / f"log.{args.solver}").cpu_time_s)
                print(f"repeat {repeat}, {ranks} rank(s): {wall:.2f} s wall, {cpus[ranks][-1]:.2f} s solver CPU,"
                      f" {taken} steps", flush=True)
            with ThreadPoolExecutor(2) as pool:
                copies = [Path(tmp) / f"side-{repeat}-{k}" for k in range(2)]
                pair = [wall for wall, _ in pool.map(lambda copy: one(copy, 1), copies)]
            side_by_side.append(statistics.mean(pair))
            print(f"repeat {repeat}, two serial runs at once: {' and '.join(f'{w:.2f}' for w in pair)} s wall",
                  flush=True)
        cells = cell_count(Path(tmp) / "np1-0")
    figures = speedups(walls, steps, side_by_side)
    rows = []
    for ranks in counts:
        pairs = paired(walls[1], walls[ranks])
        rows.append({"solver": args.solver, "delta_t_s": delta_t, "cells": cells,
                     "steps": " ".join(str(n) for n in steps[ranks]), "to_rest": args.to_rest,
                     "ranks": ranks, "split": args.split, "fv_solution": " ".join(args.fv_solution),
                     "median_wall_s": round(statistics.median(walls[ranks]), 3),
                     "walls_s": " ".join(f"{w:.2f}" for w in walls[ranks]),
                     "median_solver_cpu_s": round(statistics.median(cpus[ranks]), 3),
                     "solver_cpus_s": " ".join(f"{c:.2f}" for c in cpus[ranks]),
                     "paired_speedups": " ".join(f"{p:.2f}" for p in pairs),
                     "side_by_side_s": " ".join(f"{w:.2f}" for w in side_by_side),
                     **{key: round(value, 3) for key, value in figures[ranks].items()}})
        print(rows[-1], flush=True)
    for row in rows[1:]:
        print(f"{cells} cells: speed-up on {row['ranks']} ranks {row['speedup']:.2f}x (of the medians), "
              f"{row['median_paired_speedup']:.2f}x (the median of each repeat's pair), "
              f"{row['median_paired_speedup_per_step']:.2f}x per step")
    print(f"two serial runs at once: each at {figures[1]['core_availability']:.2f} of the serial run's speed alone "
          "(1: the cores were free)")
    print("appended to", append("parallel_speedup", rows))


if __name__ == "__main__":
    main()
