"""A case on 2 MPI ranks (decomposePar, mpirun as root) leaves the same deposit as the serial run.

Not bit for bit: the decomposition changes the smoothers' sweep order, so the comparison is on the
physics, the deposit's runout and height within a cell and its profile within 2 % (L1).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from foampile.case import read_case, write_case
from foampile.scene import load_scene
from foampile.results import post_process, read_profiles
from foampile.run import run_case
from foampile.studies.accuracy import profile_l1_distance

pytestmark = pytest.mark.openfoam


def test_two_ranks_give_the_serial_deposit(tmp_path: Path, library: Path) -> None:
    scene = load_scene(preset="case-i", overrides=["numerics.cell_size=0.0067"])
    results = {}
    for ranks in (1, 2):
        case = tmp_path / f"np{ranks}"
        write_case(scene, case, library)
        record = run_case(case, ranks=ranks, report=lambda m: None)
        assert record.ok and record.ranks == ranks
        results[ranks] = (post_process(case, report=lambda m: None), read_profiles(case, read_case(case)))
    assert (tmp_path / "np2" / "processor1").is_dir()
    (serial, serial_profiles), (parallel, parallel_profiles) = results[1], results[2]
    cell = scene.numerics.cell_size
    assert abs(parallel.runout_m - serial.runout_m) < cell
    assert abs(parallel.final_height_m - serial.final_height_m) < cell
    assert abs(parallel.grain_volume_error) < 0.01
    l1 = profile_l1_distance(parallel_profiles.x, parallel_profiles.heights[-1],
                             serial_profiles.x, serial_profiles.heights[-1])
    assert l1 < 0.02
