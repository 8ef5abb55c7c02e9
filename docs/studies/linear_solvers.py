"""The linear solvers' settings inside granularInterFoam's step (issue 24; docs/speed-accuracy.md, "Inside a step").

    PYTHONPATH=. .venv/bin/python docs/studies/linear_solvers.py table PRESET CELL_SIZE \
        [REPEATS] [NAMES]
    PYTHONPATH=. .venv/bin/python docs/studies/linear_solvers.py scenes [INDEXES]

``table``: one scene to rest with each variant of the p_rgh and U solvers (VARIANTS: GAMG's smoother
and coarsest level, PCG, the last solve's tolerance; GAMG for the momentum equation, or as the
preconditioner of its PBiCGStab), edited into the rendered case's fvSolution (NAMES: a
semicolon-separated choice of VARIANTS' names); prints each run's status, solver CPU, us per
cell-step, iterations and deposit. ``scenes``: the last pressure solve's relative tolerance (0,
the default, against 0.01 and 0.02) on the scenes of SCENES, with the deposit's and the CPU's
change. Nothing is written but what is printed.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import deposit_row, edit  # noqa: E402

from foampile.case import write_case  # noqa: E402
from foampile.openfoam import files  # noqa: E402
from foampile.openfoam.build import library_path  # noqa: E402
from foampile.run import RunFailed, run_case  # noqa: E402
from foampile.scene import load_scene  # noqa: E402

P, FINAL = ("solvers", "p_rgh"), ("solvers", "p_rghFinal")
U, U_FINAL = ("solvers", '"U.*"'), ("solvers", "UFinal")


def gamg_preconditioner(**settings: object) -> dict:
    """PBiCGStab's preconditioner for U and UFinal: GAMG (one V-cycle, GaussSeidel, as
    numerics.velocity_preconditioner = GAMG renders it) with ``settings`` over it, edited into a
    DILU case: the last pressure solve stays at DILU's 1e-7, where the option takes it to 1e-8
    (the variant "... last pressure solve to 1e-8" is the option as it renders)."""
    given = {"preconditioner": "GAMG", "smoother": "GaussSeidel", "nVcycles": 1, **settings}
    return {(*name, "preconditioner"): given for name in (U, U_FINAL)}


VARIANTS: dict[str, dict] = {
    "defaults (p_rgh GAMG with GaussSeidel, U PBiCGStab with DILU)": {},
    "GAMG, DIC smoother": {(*P, "smoother"): "DIC"},
    "GAMG, DICGaussSeidel": {(*P, "smoother"): "DICGaussSeidel"},
    "GAMG, nCellsInCoarsestLevel 100": {(*P, "nCellsInCoarsestLevel"): 100},
    "PCG with DIC": {(*P, "solver"): "PCG", (*P, "preconditioner"): "DIC"},
    "last solve to 1e-6": {(*FINAL, "tolerance"): 1e-6},
    "last solve to relTol 0.01": {(*FINAL, "relTol"): 0.01},
    "U: GAMG, GaussSeidel": {(*U, "solver"): "GAMG", (*U, "smoother"): "GaussSeidel",
                             (*U_FINAL, "solver"): "GAMG", (*U_FINAL, "smoother"): "GaussSeidel"},
    # OpenFOAM keeps one GAMG agglomeration per mesh, made by the first GAMG solve of a run (the
    # momentum equation's, when U takes GAMG) and reused by every later one, p_rgh's included.
    "U: GAMG, algebraicPair": {(*U, "solver"): "GAMG", (*U, "smoother"): "GaussSeidel",
                               (*U, "agglomerator"): "algebraicPair",
                               (*U_FINAL, "solver"): "GAMG", (*U_FINAL, "smoother"): "GaussSeidel",
                               (*U_FINAL, "agglomerator"): "algebraicPair"},
    "p: algebraicPair": {(*P, "agglomerator"): "algebraicPair"},
    "U: PBiCGStab, GAMG preconditioner": gamg_preconditioner(),
    "U: PBiCGStab, GAMG preconditioner, DILU smoother": gamg_preconditioner(smoother="DILU"),
    "U: PBiCGStab, GAMG preconditioner, symGaussSeidel": gamg_preconditioner(smoother="symGaussSeidel"),
    "U: PBiCGStab, GAMG preconditioner, two V-cycles": gamg_preconditioner(nVcycles=2),
    "U: PBiCGStab, GAMG preconditioner, one sweep": gamg_preconditioner(nPostSweeps=1, nFinestSweeps=1),
    "U: PBiCGStab, GAMG preconditioner, mergeLevels 2": gamg_preconditioner(mergeLevels=2),
    "U: PBiCGStab, GAMG preconditioner, DILU smoother, one sweep": gamg_preconditioner(
        smoother="DILU", nPostSweeps=1, nFinestSweeps=1),
    "U: PBiCGStab, GAMG algebraicPair preconditioner": gamg_preconditioner(agglomerator="algebraicPair"),
    # The grain fraction's bound at 1.25 mm (docs/model.md): GAMG's answers with the last pressure
    # solve ten times tighter.
    "U: PBiCGStab, GAMG preconditioner, last pressure solve to 1e-8": {
        (*FINAL, "tolerance"): 1e-8, **gamg_preconditioner()},
}
PEER = ROOT / "benchmarks" / "scenes" / "peer-2d.toml"
SCENES = [
    ("Case I 5 mm", None, "case-i", ["numerics.cell_size=0.005"]),
    ("Case I 2.5 mm", None, "case-i", ["numerics.cell_size=0.0025"]),
    ("Case II 5 mm", None, "case-ii", ["numerics.cell_size=0.005"]),
    ("Case II 3.3 mm", None, "case-ii", []),
    ("lube2004", None, "lube2004-sand", []),
    ("peer 5 mm", PEER, None, ["numerics.cell_size=0.005", "numerics.end_time=1.5"]),
    ("axisymmetric Case I 5 mm", None, "case-i", ["numerics.cell_size=0.005", "geometry.kind=axisymmetric"]),
]
FINAL_TOLERANCES = (0.0, 0.01, 0.02)


def measure(case: Path, scene, fv_solution: dict) -> dict:
    record = run_edited(scene, case, fv_solution)
    log = case / "log.granularInterFoam"
    cost = files.solver_cost(log)
    iterations = files.solver_iterations(log)
    steps = files.step_work(log)[1:-1]
    momentum = sum(s.iterations("Ux", "Uy") for s in steps) / max(1, len(steps))
    return {"status": str(record.status), "steps": record.steps, "rest_s": record.time_to_rest_s,
            "end_s": round(record.simulated_time_s, 3), "cpu_s": round(cost.cpu_time_s, 2),
            "us_per_cell_step": round(1e6 * cost.cpu_time_s / max(1, cost.steps) / record.cells, 2),
            "p_rgh_iterations": round(iterations.get("p_rgh", 0.0), 1),
            "momentum_iterations_per_step": round(momentum, 1), **deposit_row(record, case)}


def run_edited(scene, case: Path, fv_solution: dict):
    """The scene's case written, its fvSolution edited, run as `foampile run` does; the record of a
    failed run too."""
    write_case(scene, case, library_path(report=lambda m: None))
    if fv_solution:
        edit(case, "system/fvSolution", fv_solution)
    with open(os.devnull, "w") as quiet:
        try:
            return run_case(case, report=lambda m: None, progress_stream=quiet)
        except RunFailed as failed:
            return failed.record


def table(preset: str, cell_size: float, repeats: int, names: list[str]) -> None:
    scene = load_scene(preset=preset, overrides=[f"numerics.cell_size={cell_size}"])
    with tempfile.TemporaryDirectory() as tmp:
        for repeat in range(repeats):
            for n, label in enumerate(names):
                print(label, repeat, measure(Path(tmp) / f"{n}-{repeat}", scene, VARIANTS[label]), flush=True)


def scenes(indexes: list[int]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        for k in indexes:
            name, path, preset, sets = SCENES[k]
            base = None
            for tolerance in FINAL_TOLERANCES:
                entries = {(*FINAL, "relTol"): tolerance} if tolerance else {}
                row = measure(Path(tmp) / f"{k}-{tolerance}", load_scene(path, preset=preset, overrides=sets), entries)
                if base is None:
                    base = row
                elif "runout_m" in row and "runout_m" in base:
                    row["runout_change_%"] = round(100 * (row["runout_m"] / base["runout_m"] - 1), 2)
                    row["height_change_%"] = round(100 * (row["final_height_m"] / base["final_height_m"] - 1), 2)
                    row["cpu_ratio"] = round(row["cpu_s"] / base["cpu_s"], 3)
                print(f"{name}: last relTol {tolerance}: {row}", flush=True)


if __name__ == "__main__":
    if sys.argv[1] == "table":
        table(sys.argv[2], float(sys.argv[3]), int(sys.argv[4]) if len(sys.argv) > 4 else 1,
              sys.argv[5].split(";") if len(sys.argv) > 5 else list(VARIANTS))
    else:
        scenes([int(i) for i in sys.argv[2].split(",")] if len(sys.argv) > 2 else list(range(len(SCENES))))
