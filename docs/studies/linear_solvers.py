"""The linear solvers' settings inside granularInterFoam's step (issue 24; docs/speed-accuracy.md, "Inside a step").

    PYTHONPATH=. .venv/bin/python docs/studies/linear_solvers.py table PRESET CELL_SIZE \
        [REPEATS] [NAMES]
    PYTHONPATH=. .venv/bin/python docs/studies/linear_solvers.py scenes [INDEXES]
    PYTHONPATH=. .venv/bin/python docs/studies/linear_solvers.py tolerances [INDEXES]
    PYTHONPATH=. .venv/bin/python docs/studies/linear_solvers.py overshoot BOUND [INDEXES]

``table``: one scene to rest with each variant of the p_rgh and U solvers (VARIANTS: GAMG's smoother
and coarsest level, PCG, the last solve's tolerance; GAMG for the momentum equation, or as the
preconditioner of its PBiCGStab), edited into the rendered case's fvSolution (NAMES: a
semicolon-separated choice of VARIANTS' names); prints each run's status, solver CPU, us per
cell-step, iterations and deposit. ``scenes``: the last pressure solve's relative tolerance (0,
the default, against 0.01 and 0.02) on the scenes of SCENES, with the deposit's and the CPU's
change; ``tolerances``: its absolute tolerance (1e-7, the default, against 1e-6), with the grain
fraction's largest rise above 1; ``overshoot``: numerics.max_step_overshoot = BOUND against the
default, the same figures and the CPU per step. Nothing is written but what is printed.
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
ALPHA = ("solvers", '"alpha.grains.*"')


def gamg_preconditioner(**settings: object) -> dict:
    """PBiCGStab's preconditioner for U and UFinal: GAMG (one V-cycle, GaussSeidel, as
    numerics.velocity_preconditioner = GAMG renders it) with ``settings`` over it, edited into a
    DILU case: the last pressure solve stays at DILU's 1e-7, where the option takes it to 1e-8
    (the variant "... last pressure solve to 1e-8" is the option as it renders)."""
    given = {"preconditioner": "GAMG", "smoother": "GaussSeidel", "nVcycles": 1, **settings}
    return {(*name, "preconditioner"): given for name in (U, U_FINAL)}


def p_krylov(solver: str, **settings: object) -> dict:
    """p_rgh and p_rghFinal solved by ``solver`` preconditioned by one GAMG V-cycle per application
    (``settings`` over it), their tolerances kept."""
    given = {"preconditioner": "GAMG", "nVcycles": 1, **settings}
    return {**{(*name, "solver"): solver for name in (P, FINAL)},
            **{(*name, "preconditioner"): given for name in (P, FINAL)}}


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
    # The pressure solves as a Krylov method over GAMG's V-cycles (the V-cycle alone converges
    # slowly across the interface's thousandfold contrast of 1/rho).
    "p: PCG, GAMG preconditioner": p_krylov("PCG", smoother="symGaussSeidel"),
    "p: PCG, GAMG preconditioner, DIC smoother": p_krylov("PCG", smoother="DIC"),
    "p: PBiCGStab, GAMG preconditioner": p_krylov("PBiCGStab", smoother="GaussSeidel"),
    # The last pressure solve held to the rise above 1 its flux leaves the next phase-fraction step
    # (granularInterFoam's maxStepOvershoot): 1 only reports it.
    "report the step's overshoot": {("PIMPLE", "maxStepOvershoot"): 1},
    "last solve to 1e-6, report the step's overshoot": {(*FINAL, "tolerance"): 1e-6, ("PIMPLE", "maxStepOvershoot"): 1},
    **{f"last solve from 1e-6, overshoot to {bound:g}": {(*FINAL, "tolerance"): 1e-6,
                                                          ("PIMPLE", "maxStepOvershoot"): bound}
       for bound in (1e-6, 3e-6, 1e-5)},
    # MULES's limiter: its iterations (5 here, OpenFOAM's own default 3).
    "alpha: nLimiterIter 3": {(*ALPHA, "nLimiterIter"): 3},
    "alpha: nLimiterIter 2": {(*ALPHA, "nLimiterIter"): 2},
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
    ("Case II 2.5 mm", None, "case-ii", ["numerics.cell_size=0.0025"]),
    ("Case I 1.25 mm", None, "case-i", ["numerics.cell_size=0.00125"]),
]
FINAL_TOLERANCES = (0.0, 0.01, 0.02)
# The last pressure solve's absolute tolerance: the default's and ten times looser.
ABSOLUTE_TOLERANCES = (1e-7, 1e-6)


def measure(case: Path, scene, fv_solution: dict) -> dict:
    record = run_edited(scene, case, fv_solution)
    log = case / "log.granularInterFoam"
    cost = files.solver_cost(log)
    iterations = files.solver_iterations(log)
    steps = files.step_work(log)[1:-1]
    momentum = sum(s.iterations("Ux", "Uy") for s in steps) / max(1, len(steps))
    return {"status": str(record.status), "steps": record.steps, "rest_s": record.time_to_rest_s,
            "alpha_overshoot": files.grain_fraction_peak(log) - 1,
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


def compare(indexes: list[int], variants: list[tuple[str, list[str], dict]]) -> None:
    """Each scene of SCENES (``indexes``) run with each variant (a label, scene overrides and
    fvSolution edits), the first the reference: every later run's deposit change, CPU ratio and CPU
    ratio per step against it."""
    with tempfile.TemporaryDirectory() as tmp:
        for k in indexes:
            name, path, preset, sets = SCENES[k]
            base = None
            for n, (label, overrides, entries) in enumerate(variants):
                scene = load_scene(path, preset=preset, overrides=[*sets, *overrides])
                row = measure(Path(tmp) / f"{k}-{n}", scene, entries)
                if base is None:
                    base = row
                elif "runout_m" in row and "runout_m" in base:
                    row["runout_change_%"] = round(100 * (row["runout_m"] / base["runout_m"] - 1), 2)
                    row["height_change_%"] = round(100 * (row["final_height_m"] / base["final_height_m"] - 1), 2)
                    row["cpu_ratio"] = round(row["cpu_s"] / base["cpu_s"], 3)
                    row["cpu_ratio_per_step"] = round(row["cpu_ratio"] * base["steps"] / row["steps"], 3)
                print(f"{name}: {label}: {row}", flush=True)


def scenes(indexes: list[int]) -> None:
    compare(indexes, [(f"last relTol {tolerance}", [], {(*FINAL, "relTol"): tolerance} if tolerance else {})
                      for tolerance in FINAL_TOLERANCES])


def tolerances(indexes: list[int]) -> None:
    """The last pressure solve's absolute tolerance (ABSOLUTE_TOLERANCES) on the scenes of SCENES:
    the deposit's change, the CPU's, and how far the grain fraction rose above 1."""
    compare(indexes, [(f"last tolerance {tolerance:g}", [], {(*FINAL, "tolerance"): tolerance})
                      for tolerance in ABSOLUTE_TOLERANCES])


def overshoot_control(indexes: list[int], bound: float) -> None:
    """numerics.max_step_overshoot = ``bound`` (the last pressure solve from 1e-6, tightened in the
    steps that need it) against the default on the scenes of SCENES, with the grain fraction's rise
    above 1, the deposit's change and the CPU's."""
    compare(indexes, [("default", [], {}), (f"numerics.max_step_overshoot={bound}",
                                            [f"numerics.max_step_overshoot={bound}"], {})])


if __name__ == "__main__":
    if sys.argv[1] == "overshoot":
        overshoot_control([int(i) for i in sys.argv[3].split(",")] if len(sys.argv) > 3 else list(range(len(SCENES))),
                          float(sys.argv[2]))
    elif sys.argv[1] == "tolerances":
        tolerances([int(i) for i in sys.argv[2].split(",")] if len(sys.argv) > 2 else list(range(len(SCENES))))
    elif sys.argv[1] == "table":
        table(sys.argv[2], float(sys.argv[3]), int(sys.argv[4]) if len(sys.argv) > 4 else 1,
              sys.argv[5].split(";") if len(sys.argv) > 5 else list(VARIANTS))
    else:
        scenes([int(i) for i in sys.argv[2].split(",")] if len(sys.argv) > 2 else list(range(len(SCENES))))
