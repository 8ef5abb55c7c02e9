"""The paper's gravity ramp (0 to g over a ramp time), done by the library's gravityRamp function
object on g, gh and ghf: gravity really is reduced during the ramp, and the deposit is the same."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from foampile.case import write_case
from foampile.scene import load_scene
from foampile.results import post_process, read_history
from foampile.run import run_case

pytestmark = pytest.mark.openfoam


def test_gravity_ramp_slows_the_start_and_keeps_the_deposit(tmp_path: Path, library: Path) -> None:
    results = {}
    for ramp in (0.0, 0.05):
        scene = load_scene(preset="case-i", overrides=["numerics.cell_size=0.01", f"numerics.gravity_ramp={ramp}"])
        case = tmp_path / f"ramp{ramp}"
        write_case(scene, case, library)
        run_case(case, report=lambda m: None)
        results[ramp] = (post_process(case, report=lambda m: None), read_history(case))
    (plain, plain_history), (ramped, ramped_history) = results[0.0], results[0.05]
    # Released from rest, the kinetic energy grows as g^2 t^2; at t = 0.02 s the ramp's mean
    # gravity is (0.02/0.05)/2 of g, so the energy must be several times smaller.
    at = 0.02
    energy = {k: float(np.interp(at, h["time_s"], h["kinetic_energy_J_per_m"]))
              for k, h in (("plain", plain_history), ("ramped", ramped_history))}
    assert energy["ramped"] < 0.2 * energy["plain"]
    assert ramped.at_rest and plain.at_rest
    assert abs(ramped.runout_m - plain.runout_m) < 0.01
    assert abs(ramped.final_height_m - plain.final_height_m) < 0.01
