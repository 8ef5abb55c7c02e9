"""The two slot models on OpenFOAM-muI's tutorial scene (preset mui-slot), through the command line,
on a coarse mesh (1 cm in-plane, 2 cm slot): they must agree, and the cheap one must be cheap.

- resolved: the 3D slot, 4 cells across its 2 cm width (2 meshed, a symmetry plane at the middle),
  side walls as the floor (Navier slip, b = 2 d);
- wall_friction: the plane mesh plus the side walls' Coulomb friction mu_w p 2/W, mu_w "auto" =
  the grains' mu_s.

The issue's tolerance, 5 % on runout and final height at equal in-plane resolution (measured here
at 1 cm: runout 26.9 against 26.3 cm, -2.1 %; height 10.92 against 11.10 cm, +1.7 %; docs/kinds.md
has the 5 mm numbers). Both are far from the plane 2D run of the same scene (51 cm): a slot
experiment is not a plane one. The resolved slot reports the spread of its deposit across the
width, and the wall-friction run costs a fraction of it (half the cells, and fewer steps: measured
2 s against 12 s; the test compares the cell-steps, which do not depend on the machine's load).
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.openfoam

COARSE = ["numerics.cell_size=0.01"]


def foampile(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "foampile", *args], capture_output=True, text=True, timeout=900)


def run(root: Path, name: str, *overrides: str) -> dict:
    case = root / name
    sets = [item for o in (*COARSE, *overrides) for item in ("--set", o)]
    for args in (["setup", "--preset", "mui-slot", *sets, str(case)], ["run", str(case)], ["post", str(case)]):
        result = foampile(*args)
        assert result.returncode == 0, f"foampile {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}"
    return json.loads((case / "post" / "summary.json").read_text())


@pytest.fixture(scope="module")
def slots(tmp_path_factory: pytest.TempPathFactory, library: Path) -> dict[str, dict]:
    root = tmp_path_factory.mktemp("slot")
    return {"resolved": run(root, "resolved"), "wall_friction": run(root, "wall_friction", "geometry.slot_model=wall_friction"),
            "root": {"path": str(root)}}


def test_both_slot_models_come_to_rest_and_conserve_the_grains(slots: dict) -> None:
    for model in ("resolved", "wall_friction"):
        s = slots[model]
        assert s["at_rest"] is True and s["status"] == "at_rest", model
        assert abs(s["grain_volume_error"]) < 0.01, model
        # (The bulk never nears the far wall, 0.6 m away, or the run would have stopped as far_wall;
        # at 1 cm cells a film a few mm thin creeps there in the resolved slot, which
        # far_wall_reached reports.)
        assert s["scene"]["geometry"]["slot_model"] == model


def test_the_wall_friction_slot_agrees_with_the_resolved_one_within_five_percent(slots: dict) -> None:
    resolved, cheap = slots["resolved"], slots["wall_friction"]
    assert abs(cheap["runout_m"] / resolved["runout_m"] - 1) < 0.05
    assert abs(cheap["final_height_m"] / resolved["final_height_m"] - 1) < 0.05
    # The side walls matter: a plane run of this scene goes some 50 cm (docs/kinds.md), a slot under 32 cm.
    assert resolved["runout_m"] < 0.32 and cheap["runout_m"] < 0.32
    # At a fraction of the cost: half the cells (two layers across the meshed half-width), so about
    # half the cell-steps (the work; wall times are the benchmarks', not a test's: they depend on what
    # else the machine runs). With the law that stops (issue 23) the cheap slot takes about the
    # resolved one's steps (294 against 274 at Courant 0.5, 553 against 455 at mu(I)'s default of
    # 0.25: its side-wall friction fades below 1 % of sqrt(g H), the rest speed, so its last
    # deceleration is the law's alone); with the creeping law it took fewer.
    assert cheap["cells"] * 2 == resolved["cells"]
    assert cheap["cells"] * cheap["time_steps"] < 0.7 * resolved["cells"] * resolved["time_steps"]


def test_the_resolved_slot_reports_its_deposit_across_the_width(slots: dict) -> None:
    s = slots["resolved"]
    assert s["width_spread_m"] is not None and s["runout_spread_m"] is not None
    # A narrow slot's deposit is nearly the same across its width (measured: h within 0.5 mm).
    assert 0 <= s["width_spread_m"] < 0.05 * s["final_height_m"]
    assert slots["wall_friction"]["width_spread_m"] is None
    with open(Path(slots["root"]["path"]) / "resolved" / "post" / "profiles_across.csv") as stream:
        rows = list(csv.DictReader(stream))
    assert {float(r["z_m"]) for r in rows} == {0.0025, 0.0075}  # the two layers of cells, from the side wall
