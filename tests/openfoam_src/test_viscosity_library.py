"""The compiled viscosity law, checked cell by cell against the formula evaluated here in Python.

interFoam updates the grains' viscosity at the start of each time step from the velocity and
pressure that the previous step left, so with a field written at every step, ``nu1`` at step n+1
must equal

    nu = min((alpha + max(p, pMin) sin(phi) / (2 sqrt(beta + I2))) / rho, nuMax),
    I2 = 0.5 (u_x^2 + v_y^2) + 0.25 (u_y + v_x)^2    (the paper's Eq. 2)

computed from ``p`` and ``grad(U)`` written at step n. The same comparison with I2 taken as
gamma-dot^2 (no 1/4), without the factor 2, or with p_rgh in place of p fails by far more than the
tolerance, so the test can tell those mistakes apart.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from foampile.case import write_case
from foampile.openfoam import files
from foampile.openfoam.files import set_entries
from foampile.openfoam.tools import run_tool
from foampile.scene import load_scene
from foampile.scene.derived import interface_alpha_min, interface_stress


# The paper's regularisation as the library evaluates it, cell by cell from the last step's pressure
# (the shipped bi_viscous law, its two-step pressure and the bulk interface are the second test's).
OVERRIDES = ["rheology.pressure_floor=5", "rheology.viscosity_cap=0.5", "rheology.regularisation=paper",
             "rheology.interface_stress=mixture", "rheology.pressure_average=false"]
CAP = 0.5


@pytest.fixture(scope="module")
def stepped_case(tmp_path_factory: pytest.TempPathFactory, library: Path) -> Path:
    # A cap below the deep pile's viscosity (about 1 m^2/s) so that both branches are exercised.
    scene = load_scene(preset="case-i", overrides=[*OVERRIDES, "numerics.cell_size=0.01"])
    case = tmp_path_factory.mktemp("viscosity") / "c"
    write_case(scene, case, library)
    set_entries(case / "system" / "controlDict", {"writeControl": "timeStep", "writeInterval": 1,
                                                  "adjustTimeStep": "no", "deltaT": 0.002, "endTime": 0.012})
    for tool in (["blockMesh"], ["setFields"], [files.case_application(case)], ["postProcess", "-func", "grad(U)"]):
        run_tool(case, tool)
    return case


def fields(case: Path, time: str) -> dict[str, np.ndarray]:
    from fluidfoam import readscalar, readtensor

    return {
        "p": np.asarray(readscalar(str(case), time, "p", verbose=False)),
        "p_rgh": np.asarray(readscalar(str(case), time, "p_rgh", verbose=False)),
        "nu1": np.asarray(readscalar(str(case), time, "nu1", verbose=False)),
        "gradU": np.asarray(readtensor(str(case), time, "grad(U)", verbose=False)),
    }


def law(p: np.ndarray, grad_u: np.ndarray, *, i2_factor: float = 0.25, two: float = 2.0) -> np.ndarray:
    scene = load_scene(preset="case-i", overrides=OVERRIDES)
    r, g = scene.rheology, grad_u.reshape(3, 3, -1)
    symm = 0.5 * (g + g.transpose(1, 0, 2))
    gamma_dot_sq = 2.0 * (symm**2).sum(axis=(0, 1))  # OpenFOAM's strainRate()^2
    i2 = i2_factor * gamma_dot_sq
    sin_phi = math.sin(math.radians(scene.grains.friction_angle))
    eta = r.alpha + np.maximum(p, r.pressure_floor) * sin_phi / (two * np.sqrt(r.beta + i2))
    return np.minimum(eta / scene.grains.density, r.viscosity_cap)


def test_i2_is_the_papers_invariant() -> None:
    # Simple shear u = k y: the paper's I2 = 0.25 k^2, OpenFOAM's strainRate() = k.
    k = 3.0
    grad_u = np.zeros((9, 1))
    grad_u[3, 0] = k  # d u_x / d y is component yx of OpenFOAM's grad(U)
    symm = 0.5 * (grad_u.reshape(3, 3, 1) + grad_u.reshape(3, 3, 1).transpose(1, 0, 2))
    assert 2.0 * (symm**2).sum() == pytest.approx(k**2)


@pytest.mark.openfoam
def test_viscosity_in_every_cell_matches_the_formula(stepped_case: Path) -> None:
    times = ["0.004", "0.006", "0.008", "0.01"]
    checked = 0
    for before, after in zip(times, times[1:]):
        old, new = fields(stepped_case, before), fields(stepped_case, after)
        expected = law(old["p"], old["gradU"])
        # Cells where neither the cap nor the floor decides: the law itself is tested there.
        free = (expected < 0.99 * CAP) & (old["p"] > 10.0)
        assert free.sum() > 50
        np.testing.assert_allclose(new["nu1"][free], expected[free], rtol=1e-5)
        checked += free.sum()

        def worst(candidate: np.ndarray) -> float:
            return float(np.max(np.abs(candidate[free] / new["nu1"][free] - 1)))

        assert worst(law(old["p"], old["gradU"], i2_factor=1.0)) > 0.05, "I2 without the 1/4 must fail"
        assert worst(law(old["p"], old["gradU"], two=1.0)) > 0.05, "dropping the factor 2 must fail"
        assert worst(law(old["p_rgh"], old["gradU"])) > 0.05, "p_rgh in place of p must fail"
    assert checked > 200


@pytest.mark.openfoam
def test_capped_cells_sit_at_the_cap(stepped_case: Path) -> None:
    old, new = fields(stepped_case, "0.008"), fields(stepped_case, "0.01")
    capped = law(old["p"], old["gradU"]) >= CAP
    assert capped.sum() > 10
    np.testing.assert_allclose(new["nu1"][capped], CAP)


# The shipped law: bi_viscous, eta = alpha + sin(phi) max(p, pMin) / gammaDot up to the cap, read at
# the mean of the last two steps' pressures; with the interface stress "bulk", divided by
# max(alpha1, 0.01).
SHIPPED = ["rheology.pressure_floor=5", "rheology.viscosity_cap=0.5", "numerics.cell_size=0.01"]


@pytest.fixture(scope="module", params=["mixture", "bulk"])
def shipped_case(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory, library: Path) -> Path:
    if request.param == "mixture":  # the default
        scene = load_scene(preset="case-i", overrides=SHIPPED)
        assert (scene.rheology.regularisation, interface_stress(scene)) == ("bi_viscous", "mixture")
    else:
        scene = load_scene(preset="case-i", overrides=[*SHIPPED, "rheology.interface_stress=bulk"])
    case = tmp_path_factory.mktemp("viscosity") / request.param
    write_case(scene, case, library)
    set_entries(case / "system" / "controlDict", {"writeControl": "timeStep", "writeInterval": 1,
                                                  "adjustTimeStep": "no", "deltaT": 0.002, "endTime": 0.04})
    for tool in (["blockMesh"], ["setFields"], [files.case_application(case)], ["postProcess", "-func", "grad(U)"]):
        run_tool(case, tool)
    return case


def shipped_law(p: np.ndarray, grad_u: np.ndarray, alpha1: np.ndarray, *, bulk: bool = False) -> np.ndarray:
    scene = load_scene(preset="case-i", overrides=SHIPPED)
    r, g = scene.rheology, grad_u.reshape(3, 3, -1)
    symm = 0.5 * (g + g.transpose(1, 0, 2))
    gamma_dot = np.sqrt(2.0 * (symm**2).sum(axis=(0, 1)))
    sin_phi = math.sin(math.radians(scene.grains.friction_angle))
    eta = r.alpha + np.maximum(p, r.pressure_floor) * sin_phi / np.maximum(gamma_dot, 1e-300)
    nu = np.minimum(eta / scene.grains.density, 0.5)
    return nu / np.maximum(alpha1, interface_alpha_min(scene)) if bulk else nu


@pytest.mark.openfoam
def test_the_shipped_law_in_every_cell(shipped_case: Path) -> None:
    from fluidfoam import readscalar

    # Late enough that the interface has smeared over a cell: the bulk division is tested there too.
    times = ["0.034", "0.036", "0.038", "0.04"]
    for older, before, after in zip(times, times[1:], times[2:]):
        old, last, new = fields(shipped_case, older), fields(shipped_case, before), fields(shipped_case, after)
        # The step advances the grain fraction first, then the viscosity: the division is by the new one.
        alpha1 = np.asarray(readscalar(str(shipped_case), after, "alpha.grains", verbose=False))
        mean_p = 0.5 * (old["p"] + last["p"])
        bulk = shipped_case.name == "bulk"
        expected = shipped_law(mean_p, last["gradU"], alpha1, bulk=bulk)
        # Cells where neither the cap nor the pressure floor decides, the interface included.
        free = (expected < 0.99 * 0.5 / (np.maximum(alpha1, 0.01) if bulk else 1.0)) & (mean_p > 10.0)
        assert free.sum() > 20 and (free & (alpha1 < 0.9) & (alpha1 > 0.01)).sum() > 0
        # The fields are written to 8 digits, and the mean of two pressures loses one of them.
        np.testing.assert_allclose(new["nu1"][free], expected[free], rtol=1e-4)

        def worst(candidate: np.ndarray) -> float:
            return float(np.max(np.abs(candidate[free] / new["nu1"][free] - 1)))

        assert worst(shipped_law(last["p"], last["gradU"], alpha1, bulk=bulk)) > 1e-3, "the last pressure alone"
        assert worst(shipped_law(mean_p, last["gradU"], alpha1, bulk=not bulk)) > 0.05, "the other interface"

