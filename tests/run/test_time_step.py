"""The time step is set by the Courant number, not by the grains' viscosity, and the answer is converged in it.

With enough PISO correctors (``numerics.pressure_correctors``, auto: 0.025 m / dx, at least 5) no
viscous step limit is needed (docs/model.md): the steps to rest grow like 1/dx, so from 10 to 5 mm
cells they may at most about double (2.5x allowed: the collapse's own time to rest moves a little
with the mesh); before, capped at 80 dx^2 / nu_max, they grew like 1/dx^2 (4.2x). Halving the
Courant number (so the step) changes the deposit by less than 1 %.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from foampile.scene import load_scene, resolve
from support.runs import PEER_SCENE, run_preset, run_scene_file

pytestmark = pytest.mark.openfoam


def run(root: Path, library: Path, name: str, *overrides: str):
    _, record, summary = run_preset(root, library, name, *overrides)
    return record, summary


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory, library: Path) -> dict:
    root = tmp_path_factory.mktemp("time-step")
    return {
        "10 mm": run(root, library, "c10", "numerics.cell_size=0.01"),
        "5 mm": run(root, library, "c5", "numerics.cell_size=0.005"),
        "10 mm, half step": run(root, library, "c10h", "numerics.cell_size=0.01", "numerics.max_courant=0.125",
                                "numerics.max_alpha_courant=0.125"),
    }


def test_the_steps_grow_like_one_over_the_cell_size(runs: dict) -> None:
    coarse, fine = runs["10 mm"][0], runs["5 mm"][0]
    assert coarse.ok and fine.ok
    assert fine.steps / coarse.steps <= 2.5, (coarse.steps, fine.steps)


def test_halving_the_step_changes_the_deposit_by_less_than_one_percent(runs: dict) -> None:
    (_, default), (_, half) = runs["10 mm"], runs["10 mm, half step"]
    assert default.at_rest and half.at_rest
    assert half.runout_m == pytest.approx(default.runout_m, rel=0.01)
    assert half.final_height_m == pytest.approx(default.final_height_m, rel=0.01)
    assert abs(default.grain_volume_error) < 1e-4


def test_mu_i_is_converged_in_its_default_step(tmp_path: Path, library: Path) -> None:
    """mu(I) at granularInterFoam's Courant number of 0.5 moved Case I's runout by -1.2 % when the
    step was halved (5 mm; 37.64 -> 37.19 cm); at 0.25 halving moved it by under 1 % (37.19 -> 37.11
    cm), and so at its default of 0.177 (docs/model.md, "The time step and the law")."""
    law = ("rheology.model=muI", "numerics.cell_size=0.005")
    half_courant = resolve(load_scene(preset="case-i", overrides=list(law))).max_courant / 2
    _, default = run(tmp_path, library, "mui", *law)
    _, half = run(tmp_path, library, "mui-half", *law, f"numerics.max_courant={half_courant}")
    assert default.at_rest and half.at_rest
    assert half.runout_m == pytest.approx(default.runout_m, rel=0.01)
    assert half.final_height_m == pytest.approx(default.final_height_m, rel=0.01)


def test_the_peer_scene_is_converged_in_its_default_step(tmp_path: Path, library: Path) -> None:
    """OpenFOAM-muI's column made 2D, at its own 5 mm (issue 24, goal 4): mu(I)'s former default of 0.25
    moved the height by +1.21 % when halved (7.841 -> 7.936 cm), a first-order error from the law's
    lag; at 0.177 halving moves the runout by +0.90 % and the height by +0.88 % (docs/model.md, "The
    time step and the law"). The margin is a tenth of a point: the runout moves 0.85-0.92 % per
    halving at every step measured (its contour inside the front's last cell), so a change to the
    solver or the law that moves it past 1 % shows here first."""
    half_courant = resolve(load_scene(PEER_SCENE)).max_courant / 2
    _, _, default = run_scene_file(tmp_path, library, "peer", PEER_SCENE)
    _, _, half = run_scene_file(tmp_path, library, "peer-half", PEER_SCENE, f"numerics.max_courant={half_courant}")
    assert default.at_rest and half.at_rest
    assert half.runout_m == pytest.approx(default.runout_m, rel=0.01)
    assert half.final_height_m == pytest.approx(default.final_height_m, rel=0.01)
