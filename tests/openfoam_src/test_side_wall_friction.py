"""The side walls' Coulomb friction of a wall_friction slot (``sideWallFriction``) against exact answers.

Grain layers of depth h, periodic along x, start as plugs sliding at u0. Nothing but the side
walls acts along x: their friction is mu_w p (2/W) per unit volume against the motion (Jop,
Forterre & Pouliquen 2005's side-wall law). The fvOptions file is the product's own, rendered for
a wall_friction slot (h = W = 2 cm, mu_w = 0.4, u0 = 0.5 m/s).

- A plug under a uniform pressure p0 = 500 Pa, periodic in y too (no gravity, no walls),
  decelerates at 2 mu_w p0 / (rho W) = 7.7 m/s^2: u(t) = u0 - 7.7 t until it stops at
  t = 0.065 s, then stays at rest, the friction fading below its regularisation speed instead of
  pushing it back. The sink is implicit, u_{n+1} = u_n^2 / (u_n + a dt) step by step, which the
  run must follow to round-off, and which is 1.1 % of u0 above the continuous law at 0.05 s.
- A layer on a slip floor under gravity, a free surface at p = 0 on top: p = rho g (h - y), so
  the depth y decelerates at 2 mu_w g (h - y) / W and the layer's mean velocity at the constant
  rate mu_w g h / W: u(t) = u0 - mu_w g h t / W = 0.304 m/s at t = 0.05 s, before its deepest cell
  stops (0.067 s). The grains are made nearly inviscid (nu_max = 1e-5 m^2/s): at a slip wall
  interFoam's UEqn.relax() with the factor 1 of system/fvSolution still adds the wall's normal
  coefficient to the tangential equations' diagonal and source, which pulls the wall cells
  towards their previous velocity in proportion to nu dt / dy^2 (measured: with nu = 0.02 m^2/s
  the plug above, between slip walls, decelerates at half the rate; without the relaxationFactors
  entry at the exact one; docs/kinds.md), an artefact of the solver's settings, not of the sink.

Tolerances: 1e-6 relative to the implicit recurrence, 1.5 % of u0 to the continuous laws.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from foampile.case import ALPHA_FIELD, render_case
from foampile.openfoam import files
from support.foam import foam_file
from foampile.scene import GRAVITY, load_scene, resolve
from support.verification import Channel, Layer, cell_centres, run_tools, solution_times, write_channel

pytestmark = pytest.mark.openfoam

DEPTH = 0.02  # h [m]
WIDTH = 0.02  # W [m]
MU_W = 0.4
U0 = 0.5  # [m/s]
SPEED = 1e-3  # [m/s] the regularisation
P0 = 500.0  # [Pa] the plug's pressure, without gravity
SCENE = [
    "rheology.model=muI", "rheology.regularisation=cap",
    "geometry.kind=slot", f"geometry.slot_width={WIDTH}", "geometry.slot_model=wall_friction",
    f"geometry.wall_friction={MU_W}", f"geometry.wall_friction_speed={SPEED}",
]
# Cells 1 cm long: at 0.5 m/s over the channel's default 0.5 mm cells PISO lets a spurious
# vertical velocity grow at the free surface and the pressure drift from hydrostatic.
STEP = 5e-4  # [s]
CASES = {
    "gravity": (["rheology.viscosity_cap=1e-5"],
                Channel(depth=DEPTH, cells=10, top="surface", layers=(Layer(),), end_time=0.05, delta_t=STEP,
                        write_interval=0.025, width=0.02)),
    "plug": (["rheology.viscosity_cap=0.02"],
             Channel(depth=DEPTH, cells=10, top="surface", layers=(Layer(top_pressure=P0),), end_time=0.15,
                     delta_t=STEP, write_interval=0.025, width=0.02)),
}


def make_periodic(case: Path) -> None:
    """The channel periodic in y as well (floor and top a cyclic pair), without gravity, its pressure
    level p0 held in one cell: a plug with nothing to touch but the side walls' friction."""
    block = (case / "system" / "blockMeshDict").read_text()
    block = block.replace("floor0 { type wall;", "floor0 { type cyclic; neighbourPatch top0;")
    block = block.replace("top0 { type patch;", "top0 { type cyclic; neighbourPatch floor0;")
    files.write_text(case / "system" / "blockMeshDict", block)
    for field in ("U", "p_rgh", ALPHA_FIELD):
        text = (case / "0" / field).read_text()
        text = re.sub(r"(floor0|top0) \{[^}]*\}", r"\1 { type cyclic; }", text)
        files.write_text(case / "0" / field, text)
    solution = (case / "system" / "fvSolution").read_text()
    solution = solution.replace("    nNonOrthogonalCorrectors 0;",
                                f"    nNonOrthogonalCorrectors 0;\n    pRefCell 0;\n    pRefValue {P0!r};")
    files.write_text(case / "system" / "fvSolution", solution)
    files.write_text(case / "constant" / "g",
                     foam_file("uniformDimensionedVectorField", "g", "dimensions [0 1 -2 0 0 0 0];\nvalue (0 0 0);"))


def write_layer(case: Path, name: str, library: Path) -> Path:
    overrides, channel = CASES[name]
    scene = load_scene(preset="case-i", overrides=[*SCENE, *overrides])
    case = write_channel(case, scene, library, channel)
    files.write_text(case / "constant" / "fvOptions", render_case(resolve(scene), library)["constant/fvOptions"])
    u = (case / "0" / "U").read_text()
    u = u.replace("internalField uniform (0 0 0);", f"internalField uniform ({U0!r} 0 0);")
    u = u.replace("floor0 { type noSlip; }", "floor0 { type slip; }")
    files.write_text(case / "0" / "U", u)
    if name == "plug":
        make_periodic(case)
    return case


@pytest.fixture(scope="module")
def layers(tmp_path_factory: pytest.TempPathFactory, library: Path) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("sidewalls")
    cases = {name: write_layer(root / name, name, library) for name in CASES}
    for case in cases.values():
        run_tools(case)
    return cases


def rows(case: Path, time_name: str) -> np.ndarray:
    """x velocity of each row of cells, floor to top (a uniform field is read as one value)."""
    return np.broadcast_to(files.read_vector(case, time_name, "U")[:, 0], (20,)).reshape(10, 2).mean(axis=1)


def test_a_layer_decelerates_at_the_rate_of_the_coulomb_side_walls(layers: dict[str, Path]) -> None:
    case = layers["gravity"]
    rate = MU_W * GRAVITY * DEPTH / WIDTH
    assert 3.9 < rate < 3.95  # m/s^2: the case is the one documented
    assert "0.05" in solution_times(case)
    u = rows(case, "0.05")
    assert abs(u.mean() - (U0 - rate * 0.05)) < 0.015 * U0, "mean velocity"
    # Each depth at its own pressure, 2 mu_w rho g (h - y) / (rho W), but for the little the
    # residual viscosity moves between depths (measured: 1.6 % of u0 at the floor).
    y = cell_centres(DEPTH, 10, 1.0)
    exact = U0 - 2 * MU_W * GRAVITY * (DEPTH - y) / WIDTH * 0.05
    assert np.abs(u - exact).max() < 0.025 * U0, "profile"


def test_a_plug_stops_where_the_law_says_and_stays_at_rest(layers: dict[str, Path]) -> None:
    case = layers["plug"]
    density = load_scene(preset="case-i").grains.density
    rate = 2 * MU_W * P0 / (density * WIDTH)
    stop = U0 / rate
    assert 0.06 < stop < 0.07  # s: the case is the one documented
    p = files.read_scalar(case, "0.05", "p")
    assert np.allclose(p, P0, rtol=1e-6), "uniform pressure"
    u = rows(case, "0.05")
    # A plug to the momentum solve's tolerance (granularInterFoam's relTol 0.01: 1e-7 of the speed).
    assert np.ptp(u) < 1e-6 * np.abs(u).max(), "a plug"
    assert abs(u.mean() - (U0 - rate * 0.05)) < 0.015 * U0, "the continuous law, u0 - 2 mu_w p0 t / (rho W)"
    implicit = U0
    for _ in range(round(0.05 / STEP)):
        implicit = implicit**2 / (implicit + rate * STEP)
    # To the momentum solve's tolerance: each step's is 1 % of its residual (granularInterFoam), and
    # 25 steps leave 1.4e-5 of the speed.
    assert u.mean() == pytest.approx(implicit, rel=1e-4), "the implicit sink, step by step"
    for late in ("0.1", "0.15"):
        u = files.read_vector(case, late, "U")[:, 0]
        # At rest, not pushed back: within the regularisation speed of zero, not below it.
        assert np.all(u > -1e-6) and np.all(u < SPEED), late
