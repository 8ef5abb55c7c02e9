"""Benchmark 5: steps and wall time to rest against cell size, the old time step against the new.

    python benchmarks/time_step.py [--scenes case-i,case-ii,peer] [--cell-sizes 0.01,0.005,0.0025]

For each scene and cell size, two runs of stock interFoam to rest in one invocation, serially (the
comparison of issue 11; granularInterFoam against interFoam is benchmark 6, coupling.py):

- before: the step capped at 80 dx^2 / nu_max with 3 pressure correctors and Courant numbers of 0.5
  (foampile's defaults until issue 11; only the relaxation factor of 1 that they also had cannot be
  set from a scene, so the "before" here runs without it, as everything now does);
- after: interFoam's defaults (Courant-limited steps, pressure correctors 0.025 m / dx, Courant
  numbers 0.25).

Printed and appended to results/time_step.csv: steps, wall time, time to rest, runout and final height
of each, the wall-time ratio before/after, and, per scheme, how the steps grow from one cell size to
the next (the old scheme: like dx^-2; the new: like dx^-1). "peer" is OpenFOAM-muI's tutorial scene
made 2D (benchmarks/scenes/peer-2d.toml).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from _common import append, deposit_row, run_scene

from foampile.scene import load_scene, mesh_for

SCENES = {"case-i": {"preset": "case-i"}, "case-ii": {"preset": "case-ii"},
          "peer": {"path": Path(__file__).resolve().parent / "scenes" / "peer-2d.toml"}}
# Per scene, the cell sizes run when --cell-sizes is not given: Case II's 2 cm column needs 4 cells
# across (5 mm at most), and its mesh convergence is slow, so it goes finer.
CELL_SIZES = {"case-i": (0.01, 0.005, 0.0025), "case-ii": (0.005, 0.0025), "peer": (0.01, 0.005, 0.0025)}


def before(scene_args: dict, cell: float) -> list[str]:
    """The old scheme's settings for this scene and cell size."""
    scene = load_scene(scene_args.get("path"), preset=scene_args.get("preset"), overrides=[f"numerics.cell_size={cell}"])
    mesh = mesh_for(scene)
    cap = 80 * mesh.smallest_spacing**2 / scene.rheology.viscosity_cap
    return [f"numerics.max_time_step={cap!r}", "numerics.pressure_correctors=3",
            "numerics.max_courant=0.5", "numerics.max_alpha_courant=0.5"]


def run(root: Path, name: str, scene_args: dict, overrides: list[str]) -> dict:
    scene = load_scene(scene_args.get("path"), preset=scene_args.get("preset"), overrides=overrides)
    case = root / name
    record = run_scene(scene, case)
    row = {"status": str(record.status), "steps": record.steps, "wall_s": round(record.wall_time_s, 2),
           "cells": record.cells, "time_to_rest_s": record.time_to_rest_s}
    row.update(deposit_row(record, case))
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", default="case-i,case-ii,peer")
    parser.add_argument("--cell-sizes", help="cell sizes [m] for every scene (default: per scene, CELL_SIZES)")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.scenes.split(","):
            scene_args = SCENES[name]
            cells = [float(c) for c in args.cell_sizes.split(",")] if args.cell_sizes else CELL_SIZES[name]
            for cell in cells:
                base = [f"numerics.cell_size={cell}", "numerics.solver=interFoam"]
                for scheme, extra in (("before", before(scene_args, cell)), ("after", [])):
                    row = {"scene": name, "cell_m": cell, "scheme": scheme,
                           **run(Path(tmp), f"{name}-{cell}-{scheme}", scene_args, base + extra)}
                    rows.append(row)
                    print(row, flush=True)
    for name in args.scenes.split(","):
        mine = [r for r in rows if r["scene"] == name]
        for cell in sorted({r["cell_m"] for r in mine}, reverse=True):
            old, new = (next(r for r in mine if r["cell_m"] == cell and r["scheme"] == s) for s in ("before", "after"))
            print(f"{name} {1000 * cell:g} mm: steps {old['steps']} -> {new['steps']}, wall {old['wall_s']} -> "
                  f"{new['wall_s']} s ({old['wall_s'] / new['wall_s']:.2f}x faster)")
        for scheme in ("before", "after"):
            steps = [r["steps"] for r in sorted((r for r in mine if r["scheme"] == scheme), key=lambda r: -r["cell_m"])]
            growth = ", ".join(f"{b / a:.2f}" for a, b in zip(steps, steps[1:]))
            print(f"{name} {scheme}: steps grow by {growth} per halving of the cell size")
    print("appended to", append("time_step", rows))


if __name__ == "__main__":
    main()
