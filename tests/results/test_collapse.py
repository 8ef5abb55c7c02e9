"""The paper's two scenes run through the command line with the real solver on coarse meshes.

What is checked, and why the bands are what they are:
- grain volume is conserved within 1 % (VOF with MULES conserves it to round-off in practice);
- the run ends at rest by the grainsAtRest criterion, and the deposit then stays put;
- Case I (a = 0.5) leaves a truncated deposit: for a below about 0.7 the top of the pile is never
  reached by the failure (Lajeunesse et al. 2005), so 0.9 H <= h_inf <= H; its runout
  (l_inf - L)/L lies between 0.3 and 0.8 (the glass-bead law gives 1.2 a = 0.6, and the paper's
  grit with phi = 34 deg is close to it);
- Case II (a = 12.5) spreads far: (l_inf - L)/L between 5 and 12 (the glass-bead law 1.9 a^(2/3)
  gives 10.2; the seed paper's phi = 34 deg matches Balmforth & Kerswell's runout) and its
  final height is a small fraction of H (H/h_inf between 3 and 8; B&K: H/h_inf ~ a^0.6 ~ 4.5);
The hydrostatic pressure of a pile at rest is checked in test_layer.py.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from foampile.case import read_case
from foampile.results import read_profiles

pytestmark = pytest.mark.openfoam

SUMMARY_KEYS = {"runout_m", "final_height_m", "t_final_s", "at_rest", "grain_volume_error", "scene", "openfoam_version"}


def foampile(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "foampile", *args], capture_output=True, text=True, timeout=900
    )


def run_preset(root: Path, preset: str, *overrides: str) -> Path:
    case = root / preset
    sets = [item for o in overrides for item in ("--set", o)]
    for args in (["setup", "--preset", preset, *sets, str(case)], ["run", str(case)], ["post", str(case)]):
        result = foampile(*args)
        assert result.returncode == 0, f"foampile {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}"
    return case


@pytest.fixture(scope="module")
def case_i(tmp_path_factory: pytest.TempPathFactory, library: Path) -> Path:
    # rest.duration = 0.2 s keeps the run going after rest is first seen, to show the deposit stays put.
    return run_preset(tmp_path_factory.mktemp("collapse"), "case-i", "rest.duration=0.2")


@pytest.fixture(scope="module")
def case_ii(tmp_path_factory: pytest.TempPathFactory, library: Path) -> Path:
    return run_preset(tmp_path_factory.mktemp("collapse"), "case-ii", "numerics.cell_size=0.005")


def summary(case: Path) -> dict:
    return json.loads((case / "post" / "summary.json").read_text())


def test_case_i_summary_has_every_key_and_the_outputs_exist(case_i: Path) -> None:
    s = summary(case_i)
    assert SUMMARY_KEYS <= set(s)
    assert s["openfoam_version"] == "v1912"
    for name in ("profiles.csv", "history.csv", "final_profile.png"):
        assert (case_i / "post" / name).stat().st_size > 0
    for log in ("log.blockMesh", "log.setFields", "log.granularInterFoam"):
        assert (case_i / log).is_file()


def test_case_i_runs_to_rest_and_conserves_grain_volume(case_i: Path) -> None:
    s = summary(case_i)
    assert s["at_rest"] is True
    assert s["t_final_s"] < read_case(case_i).scene.numerics.end_time
    assert abs(s["grain_volume_error"]) < 0.01
    assert not s["far_wall_reached"]


def test_case_i_deposit_is_stable_after_rest(case_i: Path) -> None:
    s = summary(case_i)
    resolved = read_case(case_i)
    scene = resolved.scene
    profiles = read_profiles(case_i, resolved)
    resting = profiles.times >= s["time_to_rest_s"]
    assert resting.sum() >= 3, "the run should have written several times while at rest"
    back_wall = profiles.heights[resting, 0]
    # Over the 0.2 s after rest the back-wall height moves by less than 2 % of H.
    assert np.ptp(back_wall) < 0.02 * scene.pile.height


def test_case_i_runout_and_height_in_band(case_i: Path) -> None:
    s = summary(case_i)
    L, H = 0.20, 0.10
    assert 0.9 * H <= s["final_height_m"] <= H * 1.001
    assert 0.3 <= (s["runout_m"] - L) / L <= 0.8


def test_case_ii_runs_to_rest_within_band(case_ii: Path) -> None:
    s = summary(case_ii)
    L, H = 0.02, 0.25
    assert s["at_rest"] is True
    assert abs(s["grain_volume_error"]) < 0.01
    assert 5 <= (s["runout_m"] - L) / L <= 12
    assert 3 <= H / s["final_height_m"] <= 8
