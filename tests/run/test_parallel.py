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


@pytest.mark.openfoam
@pytest.mark.filterwarnings("ignore:--np 2 on:foampile.errors.FoampileWarning")  # few cells per rank: said, and meant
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


@pytest.mark.parametrize("np_", ["64", "3"])
def test_more_ranks_than_cores_are_refused_in_one_line(tmp_path: Path, np_: str,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    from foampile.cli import main
    from foampile.run.parallel import usable_cores

    if int(np_) <= usable_cores():
        pytest.skip(f"this machine has {usable_cores()} cores")
    case = tmp_path / "c"
    write_case(load_scene(preset="case-i"), case, Path("/nonexistent/lib.so"))
    assert main(["run", "--np", np_, str(case)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"foampile: error: --np {np_} is more ranks than the {usable_cores()} cores this machine gives:"
                   f" allowed --np <= {usable_cores()} (pass --oversubscribe if you mean it: each rank then waits for a core)"]
    assert not (case / "log.blockMesh").exists()


@pytest.mark.openfoam
def test_a_decomposed_case_continues_serially_and_on_ranks_again(tmp_path: Path, library: Path) -> None:
    import warnings

    from foampile.errors import FoampileWarning
    from foampile.openfoam.files import read_grains_at_rest, set_entries, written_times
    from foampile.run import RunFailed

    case = tmp_path / "c"
    write_case(load_scene(preset="case-i", overrides=["numerics.cell_size=0.01", "numerics.write_interval=0.01"]),
               case, library)
    for end, ranks in ((0.02, 2), (0.04, 1), (0.06, 2)):
        set_entries(case / "system" / "controlDict", {"endTime": end})
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            with pytest.raises(RunFailed, match="creeping"):  # the short cap comes first, as meant
                run_case(case, ranks=ranks, retry=True, report=lambda m: None)
        assert [w for w in caught if issubclass(w.category, FoampileWarning)] if ranks > 1 else True, \
            "540 cells on 2 ranks are too few to gain: said"
        assert (case / "processor1").is_dir() == (ranks > 1)
        assert float(written_times(case)[-1]) == pytest.approx(end)
    times = read_grains_at_rest(case)["time_s"]
    assert times[0] < 0.01 and times[-1] == pytest.approx(0.06) and (times[1:] > times[:-1]).all()
