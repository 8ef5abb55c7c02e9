"""Grains at any stiffness: each former crash of granularInterFoam with a large viscosity, reproduced
on a small mesh (issue 23; docs/model.md, "Stiff grains"), with the physics it must keep.

What each one was, and what changed it:
- mu(I) for glass beads at the plain cap of 2 m^2/s, Case I at 5 mm, Courant 0.5: a floating-point
  exception in GAMG's correction of p_rgh at t = 0.39 s. The rotational pressure correction at its
  whole Jacobi estimate reversed the roughest pressure mode's error instead of removing it (the mode's
  viscous answer is twice the estimate's diagonal), and near the walls that error grew. Now half of
  it: the deposit comes to rest.
- mu(I) at a cap of 10^4 m^2/s, Case I at 5 mm: the top of the a = 0.5 pile, which the collapse never
  reaches (Lajeunesse et al. 2005), sank to 9.2 cm of 10: cells of the deposit at rest whose pressure
  swung negative from one step to the next lost their yield stress (the cap's viscosity fell 10^7-fold)
  and flowed. The law now reads the mean of the last two steps' pressures.
- A cone of the law at a cap of 100 m^2/s (the plain cap, or the shipped bi_viscous) on the axis of an
  axisymmetric wedge, its slope at 50 deg: the cell on the axis at the apex blew up (the plain cap: a
  floating-point exception at t = 0.1 s; bi_viscous: 70 m/s within 20 steps): the rotational
  correction again.
- A mu(I) column in a light, viscous ambient at 1.56 mm cells (H/64): the step followed the grains'
  Courant number alone while the air's went 0.3 -> 1.7 -> 13 -> 109 in three steps, and the grains
  went to 10^13 m/s. Every cell's Courant number is now bounded too (twice the grains', at most 1).
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from foampile.case import read_case, write_case
from foampile.openfoam import files
from foampile.results import read_history, read_profiles
from foampile.scene import GRAVITY, load_scene
from support.runs import run_preset
from support.verification import Heap, run_tools, write_heap

pytestmark = pytest.mark.openfoam

MU_I_CAP = ["rheology.model=muI", "rheology.regularisation=cap", "numerics.cell_size=0.005"]


def test_mu_i_at_the_small_cap_comes_to_rest(tmp_path: Path, library: Path) -> None:
    case, record, summary = run_preset(tmp_path, library, "c", *MU_I_CAP, "rheology.viscosity_cap=2",
                                       "domain.runout_margin=2")
    assert record.status == "at_rest" and summary.at_rest
    assert abs(summary.grain_volume_error) < 1e-3


def test_the_shipped_law_at_a_cap_ten_times_the_default_comes_to_rest_on_a_fine_mesh(tmp_path: Path,
                                                                                     library: Path) -> None:
    """Issue 23's stability map: the shipped law at a cap of 10^4 m^2/s on Case I at 2.5 mm, Courant
    0.5, lost the grain fraction's bounds (1.001 at t = 0.385 s) with two correctors; "auto" now gives
    four above the default cap of 1000 m^2/s, and the deposit rests as at the default cap."""
    case, record, summary = run_preset(tmp_path, library, "c", "rheology.viscosity_cap=10000",
                                       "numerics.cell_size=0.0025")
    assert read_case(case).pressure_correctors == 4
    assert record.status == "at_rest" and summary.at_rest
    assert abs(summary.grain_volume_error) < 1e-3
    # The default cap's deposit on this mesh: 32.3 cm, 10.0 cm (docs/studies/stability/shipped-cap-courant.csv).
    assert summary.runout_m == pytest.approx(0.323, rel=0.02) and summary.final_height_m == pytest.approx(0.1, rel=0.01)


def test_mu_i_at_courant_one_comes_to_rest(tmp_path: Path, library: Path) -> None:
    """Issue 23's stability map: mu(I) at the plain cap of 2 m^2/s, Case I at 5 mm, Courant 1 (the
    largest the solver accepts) crashed with a floating-point exception with two correctors; "auto"
    gives four above Courant 0.5."""
    case, record, summary = run_preset(tmp_path, library, "c", *MU_I_CAP, "rheology.viscosity_cap=2",
                                       "domain.runout_margin=2", "numerics.max_courant=1")
    assert read_case(case).pressure_correctors == 4
    assert record.status == "at_rest" and summary.at_rest
    assert abs(summary.grain_volume_error) < 1e-3


def test_mu_i_at_a_huge_cap_leaves_the_top_of_a_squat_pile_untouched(tmp_path: Path, library: Path) -> None:
    case, record, summary = run_preset(tmp_path, library, "c", *MU_I_CAP, "rheology.viscosity_cap=10000")
    assert record.status == "at_rest"
    # a = 0.5: the failure plane leaves the pile's top; 10.0 cm at caps of 100 and 1000 m^2/s.
    assert summary.final_height_m >= 0.98 * 0.10
    history = read_history(case)
    after_the_collapse = history["time_s"] > 0.3
    # The deposit does not jump (measured, the old coupling: 11 m/s at t = 0.67 s, against 1 m/s at
    # t = 0.13 s): after the collapse the peak speed never climbs more than 10 % above what it was at
    # its start (at Courant 0.25, mu(I)'s default then: 0.61 of a 1.07 m/s peak at t = 0.3 s, a bump from
    # 0.53 to 0.57 m/s at t = 0.34 s, then a smooth fall). It was once held below half the peak, which
    # pinned Courant 0.5's deceleration (0.52 against 1.09 m/s).
    speed = history["peak_speed_m_per_s"][after_the_collapse]
    assert speed.max() <= 1.1 * speed[0]


@pytest.mark.parametrize("regularisation", ["cap", "bi_viscous"])
def test_a_stiff_cone_on_the_axis_fails_without_blowing_up(tmp_path: Path, library: Path, regularisation: str) -> None:
    cone = 0.05
    scene = load_scene(preset="case-i", overrides=[
        "geometry.kind=axisymmetric", f"pile.height={cone}", "pile.length=0.05", "domain.length=0.2",
        "domain.height=0.065", "numerics.end_time=0.3", "numerics.write_interval=0.3", "rest.check_from=0.29",
        f"rheology.regularisation={regularisation}", "rheology.viscosity_cap=100",
    ])
    case = write_heap(tmp_path / "cone", scene, library, Heap(height=cone, slope=50.0))
    run_tools(case)
    history, heights = read_history(case), read_profiles(case, read_case(case)).heights
    # A grain falling freely from the apex to the floor reaches sqrt(2 g H) = 1 m/s; measured 0.27 m/s.
    assert history["peak_speed_m_per_s"].max() < math.sqrt(2 * GRAVITY * cone)
    assert heights[0].max() - heights[-1].max() > cone / 5, "above the friction angle it fails"
    assert abs(history["grain_volume_m2"][-1] / history["grain_volume_m2"][0] - 1) < 0.01


def test_a_fine_column_in_a_light_ambient_keeps_the_air_within_its_courant_bound(tmp_path: Path,
                                                                               library: Path) -> None:
    # The issue's scene (a lagree2011 mu(I) column, a light phase of 1e-3 the grains' density) in a
    # smaller box; it diverged by t = 0.026 s with the step over the grains alone.
    scene = load_scene(preset="case-i", overrides=[
        "domain.length=0.25", "domain.height=0.15", "grains.diameter=0.0033333", "rheology.model=muI",
        "rheology.regularisation=cap", "rheology.mu_i_preset=lagree2011", "air.density=2.6",
        "air.viscosity=0.02575", "walls.back=slip", "walls.floor=no_slip", "walls.far=slip",
        "numerics.cell_size=0.0015625", "numerics.end_time=0.04", "numerics.write_interval=0.04",
        "rest.check_from=0.035",
    ])
    case = tmp_path / "fine"
    write_case(scene, case, library)
    run_tools(case, "blockMesh", "setFields", files.case_application(case))
    history = read_history(case)
    assert history["time_s"][-1] == pytest.approx(0.04)
    # At t = 0.04 s the column's front moves at 0.4 m/s; nothing near free fall from H.
    assert history["peak_speed_m_per_s"].max() < math.sqrt(2 * GRAVITY * 0.1)
    every_cell = [line for line in (case / "log.granularInterFoam").read_text().splitlines()
                  if line.startswith("Courant Number of all cells max:")]
    worst = max(float(line.split()[-1]) for line in every_cell)
    # The bound is 1 (twice the grains' 0.5); a step's growth overshoots it by at most a few tenths
    # before the next step is cut back (measured 1.1-2.0). Without the bound: 109 before it diverged.
    assert worst < 2.5
