"""Running a case: the plain-OpenFOAM Allrun, a failing tool's report, the progress reader."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from foampile.case import write_case
from foampile.config import load_scene
from foampile.errors import FoampileError
from foampile.openfoam import openfoam_env
from foampile.runner import Progress, run_case

TINY = ["numerics.cell_size=0.01", "numerics.end_time=0.02", "numerics.write_interval=0.01"]


def test_progress_reads_interfoam_lines() -> None:
    progress = Progress()
    lines = [
        "Courant Number mean: 0.01 max: 0.43",
        "deltaT = 0.00064",
        "Time = 0.266",
        "grainsAtRest grainsAtRest: kineticEnergy 0.5 grainVolume 0.02 peakSpeed 0.29 front 0.3 atRest 0",
    ]
    done = [progress.update(line) for line in lines]
    assert done == [False, False, False, True]
    assert (progress.time, progress.courant, progress.delta_t, progress.peak_speed) == (0.266, 0.43, 0.00064, 0.29)
    assert progress.steps == 1
    progress.update("grainsAtRest grainsAtRest: grains at rest since t = 0.378 s (peak speed below 0.05 m/s)")
    assert progress.rest_since == 0.378


@pytest.mark.openfoam
def test_allrun_runs_the_case_with_plain_openfoam(tmp_path: Path, library: Path) -> None:
    case = write_case(load_scene(preset="case-i", overrides=TINY), tmp_path / "c", library)
    subprocess.run(["./Allrun"], cwd=case, env=openfoam_env(), check=True, timeout=300)
    assert "\nEnd\n" in (case / "log.interFoam").read_text()
    assert (case / "0.02" / "alpha.grains").is_file()
    assert (case / "case.foam").is_file()


@pytest.mark.openfoam
def test_a_failing_tool_says_so_with_the_end_of_its_log(tmp_path: Path, library: Path) -> None:
    case = write_case(load_scene(preset="case-i", overrides=TINY), tmp_path / "c", library)
    transport = case / "constant" / "transportProperties"
    transport.write_text(transport.read_text().replace("frictionAngle   34", "frictionAngle   95"))
    with pytest.raises(FoampileError) as error:
        run_case(case, report=lambda m: None)
    message = str(error.value)
    assert message.startswith("interFoam failed (exit code")
    assert "frictionAngle 95 deg is outside (0, 90) deg" in message  # the library's own check, from the log
    assert not (case / "run.json").exists(), "a failed run must not count as run"


@pytest.mark.openfoam
def test_a_finished_run_is_not_repeated(tmp_path: Path, library: Path) -> None:
    case = write_case(load_scene(preset="case-i", overrides=TINY), tmp_path / "c", library)
    first = run_case(case, report=lambda m: None)
    assert first.status == "end_time"
    messages: list[str] = []
    second = run_case(case, report=messages.append)
    assert second == first
    assert "already run" in messages[0]
