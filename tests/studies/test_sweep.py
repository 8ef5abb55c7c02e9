"""Sweeps: the grid, the aspect-ratio key, and (with the real solver) failures, concurrency and reruns."""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from foampile.cli import main
from foampile.errors import ConfigError
from foampile.scene import Pile, load_scene
from foampile.results import Summary
from foampile.run import Status
from foampile.studies import ASPECT_RATIO, Axis, CaseResult, build_grid, default_jobs, parse_vary, pile_for_aspect_ratio
from foampile.studies.table import RESULT_COLUMNS, format_result, write_results_csv

TINY = ["--set", "numerics.cell_size=0.01"]  # Case I at 10 mm cells: 540 cells, about 1 s a run


def foampile(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "foampile", *args], capture_output=True, text=True, timeout=600)


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as stream:
        return list(csv.DictReader(stream))


def test_vary_values_are_toml_values() -> None:
    axis = parse_vary("grains.friction_angle=30, 34,38.75")
    assert axis == Axis("grains.friction_angle", (30, 34, 38.75), ("30", "34", "38.75"))
    assert parse_vary("walls.far=slip,no_slip").values == ("slip", "no_slip")


@pytest.mark.parametrize(
    "text, message",
    [
        ("grains.friction_angel=30", "did you mean grains.friction_angle"),
        ("grains.friction_angle", "expected KEY=V1,V2"),
        ("grains.friction_angle=30,,34", "expected KEY=V1,V2"),
        ("grains.friction_angle=30,30", "repeated"),
        ("pile.aspect_ratio=1,-2", "not a number > 0"),
        ("pile.aspect_ratio=tall", "not a number > 0"),
    ],
)
def test_bad_vary_is_refused(text: str, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        parse_vary(text)


def test_the_grid_is_every_combination_in_order_with_readable_names() -> None:
    base = load_scene(preset="case-i")
    axes = [parse_vary("grains.friction_angle=30,38.75"), parse_vary("numerics.cell_size=0.01,0.005")]
    grid = build_grid(axes, base)
    assert [p.name for p in grid] == [
        "friction_angle=30,cell_size=0.01", "friction_angle=30,cell_size=0.005",
        "friction_angle=38.75,cell_size=0.01", "friction_angle=38.75,cell_size=0.005",
    ]
    assert grid[1].overrides == ("grains.friction_angle=30", "numerics.cell_size=0.005")
    assert grid[1].values == {"grains.friction_angle": 30, "numerics.cell_size": 0.005}


def test_keys_with_the_same_last_part_keep_their_whole_name() -> None:
    grid = build_grid([parse_vary("grains.density=2500"), parse_vary("air.density=1.2")], load_scene(preset="case-i"))
    assert grid[0].name == "grains.density=2500,air.density=1.2"


@pytest.mark.parametrize("a", [0.5, 1.0, 12.5])
def test_aspect_ratio_keeps_area_length_or_height(a: float) -> None:
    pile = Pile(length=0.2, height=0.1)
    L, H = pile_for_aspect_ratio(pile, a, "area")
    assert H / L == pytest.approx(a) and L * H == pytest.approx(0.02)
    L, H = pile_for_aspect_ratio(pile, a, "length")
    assert (L, H / L) == (0.2, pytest.approx(a))
    L, H = pile_for_aspect_ratio(pile, a, "height")
    assert (H, H / L) == (0.1, pytest.approx(a))


def test_an_aspect_ratio_sweep_sets_length_and_height_and_the_scenes_have_that_a() -> None:
    base = load_scene(preset="case-ii")
    grid = build_grid([parse_vary("pile.aspect_ratio=0.5,1,2,5,12.5")], base, keep="area")
    assert [p.name for p in grid][0] == "aspect_ratio=0.5"
    for point, a in zip(grid, (0.5, 1, 2, 5, 12.5)):
        scene = load_scene(preset="case-ii", overrides=list(point.overrides))
        assert scene.pile.aspect_ratio == pytest.approx(a)
        assert scene.pile.length * scene.pile.height == pytest.approx(0.02 * 0.25)


def test_values_that_would_share_a_folder_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(ConfigError, match="would share the folder 'description=a_b'"):
        build_grid([parse_vary("description=a b,a/b")], load_scene(preset="case-i"))
    out = tmp_path / "s"
    assert main(["sweep", "--preset", "case-i", "--vary", "description=a b,a/b", "--dry-run", str(out)]) == 2
    assert "would share the folder" in capsys.readouterr().err and not out.exists()


def test_aspect_ratio_cannot_be_varied_with_length_or_twice() -> None:
    base = load_scene(preset="case-i")
    with pytest.raises(ConfigError, match="do not vary them as well"):
        build_grid([parse_vary("pile.aspect_ratio=1,2"), parse_vary("pile.length=0.1")], base)
    with pytest.raises(ConfigError, match="same key is given twice"):
        build_grid([parse_vary("grains.friction_angle=30"), parse_vary("grains.friction_angle=34")], base)


def test_results_csv_has_every_varied_value_and_the_derived_pile(tmp_path: Path) -> None:
    summary = Summary(
        runout_m=0.3, final_height_m=0.09, back_wall_height_m=0.09, t_final_s=0.45, at_rest=True, time_to_rest_s=0.4,
        grain_volume_error=1e-6, runout_threshold_m=0.002, rest_speed_m_per_s=0.07, final_peak_speed_m_per_s=0.01,
        far_wall_reached=False, cells=540, cell_size_m=(0.01, 0.01), domain_m=(0.5, 0.25), wall_time_s=2.5,
        time_steps=100, openfoam_version="v1912", status=Status.AT_REST,
        scene={"pile": {"length": 0.1, "height": 0.2}},
    )
    results = [CaseResult("aspect_ratio=2", {ASPECT_RATIO: 2}, Status.AT_REST, "", summary),
               CaseResult("aspect_ratio=1000", {ASPECT_RATIO: 1000}, Status.INVALID, "too thin")]
    write_results_csv(tmp_path / "s.csv", [parse_vary("pile.aspect_ratio=2,1000")], results)
    rows = read_csv(tmp_path / "s.csv")
    assert list(rows[0]) == ["case", "pile.aspect_ratio", "pile.length", "pile.height", *RESULT_COLUMNS]
    assert rows[0]["runout_m"] == "0.3" and rows[0]["time_to_rest_s"] == "0.4" and rows[0]["pile.height"] == "0.2"
    assert rows[1]["status"] == "invalid" and rows[1]["runout_m"] == "" and rows[1]["reason"] == "too thin"


def test_each_row_records_the_solver_its_courant_number_and_the_foampile_version(tmp_path: Path) -> None:
    """Issue 26 item 19: a row's numbers depend on the solver and its Courant number, whose defaults
    changed between versions; sweep.csv took neither, nor the version. They come from case.json."""
    from foampile import __version__
    from foampile.case import write_case
    from foampile.studies.grid import Point
    from foampile.studies.worker import CASE_STATUS_FILE, read_result

    axis = parse_vary("numerics.solver=granularInterFoam,interFoam")
    results = []
    for point in build_grid([axis], load_scene(preset="case-i")):
        case_dir = tmp_path / point.name
        write_case(load_scene(preset="case-i", overrides=list(point.overrides)), case_dir, Path("/cache/libfoampile.so"))
        (case_dir / CASE_STATUS_FILE).write_text('{"status": "not_run", "reason": ""}')
        results.append(read_result(point, case_dir))
    results.append(read_result(Point("gone", {axis.key: "interFoam"}, ()), tmp_path / "gone"))  # never set up
    write_results_csv(tmp_path / "s.csv", [axis], results)
    rows = read_csv(tmp_path / "s.csv")
    assert [(r["solver"], r["max_courant"], r["foampile_version"]) for r in rows] == [
        ("granularInterFoam", "0.5", __version__), ("interFoam", "0.25", __version__), ("", "", "")]


def a_summary() -> Summary:
    return Summary(
        runout_m=0.2, final_height_m=0.1, back_wall_height_m=0.1, t_final_s=0.45, at_rest=True, time_to_rest_s=0.4,
        grain_volume_error=1e-6, runout_threshold_m=0.001, rest_speed_m_per_s=0.05, final_peak_speed_m_per_s=0.01,
        far_wall_reached=True, cells=540, cell_size_m=(0.01, 0.01), domain_m=(0.2, 0.12), wall_time_s=2.5,
        time_steps=100, openfoam_version="v1912", status=Status.AT_REST, scene={},
    )


def test_a_deposit_against_the_far_wall_is_said_on_the_sweeps_line() -> None:
    summary = a_summary()
    line = format_result(CaseResult("layer", {}, Status.AT_REST, "", summary))
    assert line.startswith("layer: at_rest, runout 20.0 cm (the deposit reaches the far wall: the runout is at least")
    assert "reaches the far wall" not in format_result(
        CaseResult("free", {}, Status.AT_REST, "", dataclasses.replace(summary, far_wall_reached=False)))


def test_a_periodic_layer_is_told_by_its_surface_speed_not_a_runout() -> None:
    layer = dataclasses.replace(a_summary(), surface_speed_m_per_s=0.09204, bagnold_error=0.00498, far_wall_reached=True)
    line = format_result(CaseResult("bagnold", {}, Status.STEADY, "", layer))
    assert line.startswith("bagnold: steady, a periodic layer, surface speed 0.09204 m/s, Bagnold error 0.50 %")
    assert "runout" not in line and "far wall" not in line


def test_default_jobs_is_one_per_usable_core() -> None:
    assert default_jobs() == len(os.sched_getaffinity(0))


def test_dry_run_lists_the_cases(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "s"
    assert main(["sweep", "--preset", "case-ii", "--set", "numerics.cell_size=0.004", "--vary", "pile.aspect_ratio=1,4",
                 "--keep", "length", "--dry-run", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == [
        f"[foampile] {out}/aspect_ratio=1: --set pile.length=0.02 --set pile.height=0.02",
        f"[foampile] {out}/aspect_ratio=4: --set pile.length=0.02 --set pile.height=0.08",
    ]
    assert not out.exists()
    assert main(["sweep", "--preset", "case-ii", "--set", "numerics.cell_size=0.004", "--vary", "pile.aspect_ratio=0.5",
                 "--keep", "length", "--dry-run", str(out)]) == 0
    assert "(invalid: numerics.cell_size = 0.004 m leaves 2.5 cells" in capsys.readouterr().out


def test_an_unknown_key_fails_before_anything_runs(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sweep", "--preset", "case-i", "--vary", "grains.phi=30,34", str(tmp_path / "s")]) == 2
    assert "unknown key" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()


@pytest.mark.openfoam
def test_failed_and_invalid_cases_are_recorded_and_the_sweep_goes_on(tmp_path: Path, library: Path) -> None:
    # end_time = 0.05 s, one write, stops the real run long before rest (the runner's class
    # "creeping"); -1 is refused by the scene's validation. Neither stops the 0.6 s case.
    out = tmp_path / "s"
    result = foampile("sweep", "--preset", "case-i", *TINY, "--vary", "numerics.end_time=0.05,-1,0.6", "--jobs", "1",
                      str(out))
    assert result.returncode == 3, result.stdout + result.stderr  # a run failed (creeping)
    rows = {r["case"]: r for r in read_csv(out / "sweep.csv")}
    assert [r["status"] for r in rows.values()] == ["creeping", "invalid", "at_rest"]
    assert "not at rest by the end-time cap t = 0.05 s" in rows["end_time=0.05"]["reason"]
    assert "numerics.end_time = -1 s is out of range" in rows["end_time=-1"]["reason"]
    assert not (out / "end_time=-1").exists()
    assert float(rows["end_time=0.6"]["runout_m"]) > 0.2
    # With one job the cases ran one after the other.
    spans = [json.loads((out / n / "sweep-status.json").read_text()) for n in ("end_time=0.05", "end_time=0.6")]
    assert spans[0]["ended_at"] <= spans[1]["started_at"]


@pytest.mark.openfoam
def test_two_jobs_run_at_once_and_a_rerun_reuses_the_cases(tmp_path: Path, library: Path) -> None:
    out = tmp_path / "s"
    args = ["sweep", "--preset", "case-i", *TINY, "--vary", "grains.friction_angle=30,38.75", "--jobs", "2", str(out)]
    first = foampile(*args)
    assert first.returncode == 0, first.stdout + first.stderr
    spans = [json.loads((out / n / "sweep-status.json").read_text()) for n in ("friction_angle=30", "friction_angle=38.75")]
    assert spans[1]["started_at"] < spans[0]["ended_at"] and spans[0]["started_at"] < spans[1]["ended_at"]
    before = read_csv(out / "sweep.csv")
    again = foampile(*args)
    assert again.returncode == 0, again.stdout + again.stderr
    assert read_csv(out / "sweep.csv") == before
    # Nothing run or post-processed again: the finished cases are reported as they are.
    assert "sweep: started" not in again.stdout and again.stdout.count("(already done)") == 2
    changed = foampile(*args[:-1], "--set", "grains.density=2500", str(out))
    assert changed.returncode == 2 and "holds a different scene" in changed.stderr


def solvers_running_in(folder: Path) -> list[int]:
    """Processes whose working directory is inside ``folder`` (the sweep's interFoams)."""
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            if str(folder) in os.readlink(proc / "cwd"):
                found.append(int(proc.name))
        except OSError:
            continue
    return found


@pytest.mark.openfoam
def test_a_killed_sweep_stops_its_solvers_and_a_rerun_continues_them(tmp_path: Path, library: Path) -> None:
    import signal
    import time

    out = tmp_path / "s"
    # rest.check_from = 0.99 s, less than rest.duration before the 1 s cap: the runs go on to it (about 2 s each at 10 mm cells).
    args = [sys.executable, "-m", "foampile", "sweep", "--preset", "case-i", *TINY, "--set", "rest.check_from=0.99",
            "--set", "numerics.end_time=1", "--vary", "grains.friction_angle=30,38.75,45,95", "--jobs", "2", str(out)]
    sweep = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + 60
    # Both solvers under way and each past its first write, so that the rerun has something to
    # continue from in both (waiting for either one's alone let the other be killed before its
    # first write: it then started afresh, and the check of its continuation below failed).
    while len(list(out.glob("*/0.1"))) < 2 and time.monotonic() < deadline:
        time.sleep(0.2)
    assert len(solvers_running_in(out)) >= 2
    sweep.send_signal(signal.SIGTERM)
    output, _ = sweep.communicate(timeout=60)
    assert sweep.returncode == 130, output
    assert solvers_running_in(out) == [], "an interFoam outlived the sweep"
    rows = read_csv(out / "sweep.csv")
    # Every case has its row: the one not started yet says so, the invalid one (95 deg) why.
    assert [r["status"] for r in rows] == ["interrupted", "interrupted", "not run", "invalid"]
    assert not any((out / r["case"] / "run.json").exists() for r in rows)  # nothing marked done
    again = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert again.returncode == 3  # the 1 s cap comes before rest: creeping, as meant (a failed run)
    assert "(4/4)" in again.stdout and "(1/" not in again.stdout, "the invalid case is counted among the done"
    statuses = {r["case"]: r["status"] for r in read_csv(out / "sweep.csv")}
    crashed = {c: json.loads((out / c / "run.json").read_text()).get("log_tail", "")[-400:]
               for c, status in statuses.items() if status not in ("creeping", "invalid")}
    # A solver killed while writing can leave a time folder without all its fields; continuing
    # from it must not crash.
    assert not crashed, f"the continued run failed: {crashed}"
    assert "granularInterFoam: continuing from t = " in (out / "friction_angle=30" / "log.foampile").read_text()
    # The same command once more starts nothing and post-processes nothing: it reports what was done.
    summaries = {c: (out / c / "post" / "summary.json").stat().st_mtime_ns for c, s in statuses.items() if s != "invalid"}
    third = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert third.returncode == 3 and third.stdout.count("(already done)") == 3, third.stdout
    assert "sweep: started" not in third.stdout, third.stdout
    assert {c: (out / c / "post" / "summary.json").stat().st_mtime_ns for c in summaries} == summaries
    assert {r["case"]: r["status"] for r in read_csv(out / "sweep.csv")} == statuses


def test_the_sweep_says_how_each_running_case_is_doing(tmp_path: Path) -> None:
    from foampile.studies.grid import Point
    from foampile.studies.local import sweep_status
    from foampile.studies.worker import CASE_PROGRESS

    (tmp_path / "a").mkdir()
    (tmp_path / "a" / CASE_PROGRESS).write_text("t = 0.21 s, rest in ~3 s\n")
    (tmp_path / "b").mkdir()
    import time

    running = {"a": (Point("a", {}, ()), tmp_path / "a", None, time.monotonic() - 5),
               "b": (Point("b", {}, ()), tmp_path / "b", None, time.monotonic())}
    line = sweep_status(running, pending=3, done=1, total=6, walls=[8.0], jobs=2)
    assert line.startswith("running a (t = 0.21 s, rest in ~3 s, 5 s); b (starting, 0 s)")
    assert "1/6 done, 3 waiting; all done in ~24 s" in line
