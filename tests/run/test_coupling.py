"""granularInterFoam's coupling: a constant amount of work per step whatever the cell size, and
interFoam's answer (issue 16).

interFoam's PISO loop needs correctors in proportion to 1/dx for grains some 10^5 times more viscous
than the air (numerics.pressure_correctors "auto": 5 at 5 mm, 10 at 2.5 mm, 20 at 1.25 mm), each with
its own pressure solve; granularInterFoam's two correctors converge the same loop on any mesh
(docs/model.md, "The pressure-velocity coupling"). Measured on Case I here: the count of pressure
solves in every step of the log is 2 at 10 mm and at 5 mm, and the deposit is interFoam's (Courant
0.25 over every cell, its converged loop) to within 1 % at 5 mm (runout +0.8 %, final height
-0.3 % on this machine, 2026-12-17: granularInterFoam's Courant 0.5 over the grains against
interFoam's 0.25; at interFoam's own step the two agree to 0.2 %, docs/studies/coupling/), and at
2.5 mm to +0.5 % / -0.2 % (benchmarks/coupling.py). Halving granularInterFoam's
Courant number changes its deposit by under 1 % (tests/run/test_time_step.py).
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from foampile.case import write_case
from foampile.openfoam import files
from foampile.openfoam.tools import tool_env
from foampile.scene import load_scene
from support.runs import run_preset

pytestmark = pytest.mark.openfoam


def run(root: Path, library: Path, name: str, *overrides: str):
    case, _, summary = run_preset(root, library, name, *overrides)
    return case, summary


# One law both solvers run: the paper's regularisation at its cap of 2 m^2/s. (The shipped law's cap of
# 1000 m^2/s is granularInterFoam's alone: stock interFoam's PISO loop diverges there; issue 23.)
PAPER = "rheology.regularisation=paper"


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory, library: Path) -> dict:
    root = tmp_path_factory.mktemp("coupling")
    return {
        "granular 10 mm": run(root, library, "g10", PAPER, "numerics.cell_size=0.01"),
        "granular 5 mm": run(root, library, "g5", PAPER, "numerics.cell_size=0.005"),
        "interFoam 5 mm": run(root, library, "i5", PAPER, "numerics.cell_size=0.005", "numerics.solver=interFoam"),
    }


def pressure_solves(case: Path) -> list[int]:
    log = case / f"log.{files.case_application(case)}"
    return [step.count("p_rgh") for step in files.step_work(log)]


def test_pressure_solves_per_step_do_not_grow_with_the_mesh(runs: dict) -> None:
    coarse, fine = (pressure_solves(runs[k][0]) for k in ("granular 10 mm", "granular 5 mm"))
    # Every step (the last one, cut short where the run stopped at rest, aside) solves twice.
    assert set(coarse[:-1]) == set(fine[:-1]) == {2}
    # interFoam at 5 mm: its auto count, 5 per step (10 at 2.5 mm).
    assert set(pressure_solves(runs["interFoam 5 mm"][0])[:-1]) == {5}


def test_granular_and_interfoam_agree_within_one_percent(runs: dict) -> None:
    granular, reference = runs["granular 5 mm"][1], runs["interFoam 5 mm"][1]
    assert granular.at_rest and reference.at_rest
    assert granular.runout_m == pytest.approx(reference.runout_m, rel=0.01)
    assert granular.final_height_m == pytest.approx(reference.final_height_m, rel=0.01)
    assert abs(granular.grain_volume_error) < 1e-4


def test_the_profile_says_where_a_step_goes(runs: dict) -> None:
    case = runs["granular 5 mm"][0]
    steps = files.step_work(case / "log.granularInterFoam")
    sections = {"alpha", "viscosity", "momentum", "momentumSolve", "pressure", "pressureSolve", "other"}
    assert all(set(step.profile) == sections for step in steps[:-1])
    total = sum(sum(step.profile.values()) for step in steps)
    # The sections add up to the solver's own CPU time (what is outside them: start-up, reading).
    cpu = files.solver_cost(case / "log.granularInterFoam").cpu_time_s
    assert 0.5 * cpu < total <= 1.05 * cpu


def momentum_iterations_per_step(case: Path) -> float:
    """The Ux and Uy iterations of a step, summed, over the steps of a log (the first, which starts
    from rest, and the last, cut short where the run stopped, aside)."""
    steps = files.step_work(case / "log.granularInterFoam")[1:-1]
    return sum(step.iterations("Ux", "Uy") for step in steps) / len(steps)


@pytest.mark.parametrize(("preconditioner", "growth"), [("GAMG", (1.0, 1.5)), ("DILU", (1.7, 2.1))])
def test_the_momentum_solve_iterations_per_halving(
    tmp_path: Path, library: Path, preconditioner: str, growth: tuple[float, float]
) -> None:
    """Issue 24, goal 2: the momentum solve's iterations against the viscous number D = nu dt/dx^2,
    which doubles per halving at a fixed Courant number. The shipped law (cap 1000 m^2/s), Case I:
    PBiCGStab with DILU (the default) took 14.0 and 26.7 iterations a step at 10 and 5 mm (1.9x;
    46.6 and 98.5 at 2.5 and 1.25 mm), with GAMG as its preconditioner 8.3 and 11.1 (1.34x; 13.7
    and 18.5 at 2.5 and 1.25 mm). The bounds pin the default's growth and the option's slower one
    (docs/speed-accuracy.md, "Inside a step")."""
    coarse, fine = (
        momentum_iterations_per_step(run_preset(
            tmp_path, library, f"{preconditioner}-{name}", f"numerics.cell_size={size}",
            f"numerics.velocity_preconditioner={preconditioner}",
        )[0])
        for name, size in (("10mm", 0.01), ("5mm", 0.005))
    )
    low, high = growth
    assert low * coarse <= fine <= high * coarse, (coarse, fine)


def test_each_corrector_solves_the_momentum_equation_to_its_own_tolerance(tmp_path: Path, library: Path) -> None:
    """Issue 24: the correctors before the last solve the momentum equation to
    numerics.velocity_tolerance, the last to final_velocity_tolerance (U and UFinal in fvSolution);
    before, every corrector's solve was held to UFinal's."""
    case, _, _ = run_preset(tmp_path, library, "tolerances", "numerics.cell_size=0.01",
                            "numerics.velocity_tolerance=0.1", "numerics.final_velocity_tolerance=0.001")
    first, last = [], []
    for step in files.step_work(case / "log.granularInterFoam")[1:-1]:
        ratios = [f / i for i, f in zip(step.residuals["Ux"], step.final_residuals["Ux"]) if f > 1e-7]
        if len(ratios) == 2:  # neither solve ended at the absolute tolerance
            first.append(ratios[0])
            last.append(ratios[1])
    assert len(first) > 10, "too few steps whose solves both ended at their relative tolerance"
    assert max(first) <= 0.1 and max(last) <= 0.001
    # The first is not solved further than it is asked to (PBiCGStab overshoots a tolerance by a
    # factor of a few at most).
    assert sorted(first)[len(first) // 2] > 0.01, first


def test_allrun_runs_the_solver_the_case_names(tmp_path: Path, library: Path) -> None:
    """Allrun with plain OpenFOAM: it finds granularInterFoam and libfoampile.so by name, in the
    build below the cache it is pointed at (here through FOAMPILE_NATIVE, as on a cluster node
    with another home), and runs a few steps."""
    case = tmp_path / "allrun"
    write_case(load_scene(preset="case-i", overrides=["numerics.cell_size=0.01", "numerics.end_time=0.02"]),
               case, library)
    env = {key: value for key, value in tool_env(case).items() if key not in ("PATH", "LD_LIBRARY_PATH")}
    env.update(PATH="/usr/bin:/bin", HOME=str(tmp_path / "another-home"), FOAMPILE_NATIVE=str(library.parent))
    env.pop("FOAMPILE_CACHE", None)
    done = subprocess.run(["sh", str(case / "Allrun")], env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr + (case / "log.granularInterFoam").read_text()[-2000:]
    steps = files.step_work(case / "log.granularInterFoam")
    assert len(steps) > 3 and all(step.count("p_rgh") == 2 for step in steps[:-1])
    assert "coupling: granular" in (case / "log.granularInterFoam").read_text()
