"""A parameter study: the grid of scenes a base scene and ``--vary KEY=V1,V2,...`` make, run concurrently.

Each point of the grid is an ordinary case, in a folder named by its varied values
(``OUT_DIR/friction_angle=38.75``), set up with ``write_case``, run with ``run_case`` and
post-processed with ``post_process``: a sweep adds no physics of its own. At most ``jobs`` cases
run at a time, each a serial interFoam in its own worker process, so the default of one per core
never oversubscribes the machine. A case that fails is recorded with its status and the others go
on. ``OUT_DIR/sweep.csv`` gathers the results, rewritten as each case ends; ``OUT_DIR/sweep.json``
records how the sweep was made.

One derived key: ``pile.aspect_ratio`` (a = H/L) is not a scene key, it sets ``pile.length`` and
``pile.height`` together, keeping the base pile's area (its volume per metre of depth), its
length or its height (``keep``).
"""

from __future__ import annotations

import csv
import difflib
import itertools
import json
import math
import multiprocessing
import multiprocessing.connection
import os
import re
import signal
import sys
import time
import traceback
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable, Literal, Sequence

from .atomic import write_atomically, write_json
from .config import ConfigError, Pile, Scene, describe_keys, load_scene, parse_override
from .errors import FoampileError

ASPECT_RATIO = "pile.aspect_ratio"
Keep = Literal["area", "length", "height"]
KEEP_CHOICES: tuple[Keep, ...] = ("area", "length", "height")

SWEEP_FILE = "sweep.json"
RESULTS_FILE = "sweep.csv"
CASE_STATUS_FILE = "sweep-status.json"  # written by the worker into its case folder
CASE_LOG = "log.foampile"  # the worker's own messages and the solver's progress

# Statuses a sweep adds to the runner's (at_rest and the failure classes of foampile.failures).
INVALID = "invalid"  # the scene was refused (a value out of range, a mesh too coarse for the pile)
FAILED = "failed"  # setup or a tool failed before interFoam ran
ERROR = "error"  # an unexpected error: a bug; its traceback is in the case's sweep-status.json
INTERRUPTED = "interrupted"
# A creeping run (the end-time cap reached before rest) still leaves a deposit worth post-processing.
POSTABLE_FAILURES = ("creeping",)

RESULT_COLUMNS = (
    "status", "runout_m", "final_height_m", "time_to_rest_s", "t_final_s", "wall_time_s",
    "grain_volume_error", "cells", "reason",
)


@dataclass(frozen=True)
class Axis:
    """One ``--vary``: a scene key and its values (as parsed from TOML, and as typed for names)."""

    key: str
    values: tuple[Any, ...]
    labels: tuple[str, ...]


@dataclass(frozen=True)
class Point:
    """One case of the grid: its folder name, its varied values and the overrides that make it."""

    name: str
    values: dict[str, Any]
    overrides: tuple[str, ...]


@dataclass
class CaseResult:
    """One row of ``sweep.csv``."""

    name: str
    values: dict[str, Any]
    status: str
    reason: str = ""
    summary: dict[str, Any] | None = None

    def row(self) -> dict[str, Any]:
        s = self.summary or {}
        return {
            "status": self.status,
            "runout_m": s.get("runout_m"),
            "final_height_m": s.get("final_height_m"),
            "time_to_rest_s": s.get("rest_since_s"),
            "t_final_s": s.get("t_final_s"),
            "wall_time_s": s.get("wall_time_s"),
            "grain_volume_error": s.get("grain_volume_error"),
            "cells": s.get("cells"),
            "reason": self.reason,
        }


@dataclass(frozen=True)
class Base:
    """The scene every case starts from: a file or a preset, and ``--set`` overrides."""

    config: Path | None = None
    preset: str | None = None
    sets: tuple[str, ...] = ()

    def load(self, extra: Sequence[str] = ()) -> Scene:
        return load_scene(self.config, preset=self.preset, overrides=[*self.sets, *extra])


@dataclass
class SweepPlan:
    """What ``sweep.json`` records: enough to see how the sweep was made and to rerun it."""

    base_config: str | None
    base_preset: str | None
    sets: list[str]
    vary: list[dict[str, Any]]
    keep: str
    jobs: int
    ranks: int = 1
    cases: list[dict[str, Any]] = field(default_factory=list)


# ---------------------------------------------------------------------------------------------
# The grid


def scene_keys() -> set[str]:
    return {row[0] for row in describe_keys()}


def parse_vary(text: str) -> Axis:
    """``"grains.friction_angle=30,34,38.75"`` -> Axis; each value is a TOML value, as ``--set`` takes."""
    key, sep, raw = text.partition("=")
    key = key.strip()
    labels = tuple(v.strip() for v in raw.split(","))
    if not sep or not key or not raw.strip() or any(not v for v in labels):
        raise ConfigError(f"--vary {text!r}: expected KEY=V1,V2,..., e.g. grains.friction_angle=30,34,38.75")
    known = scene_keys() | {ASPECT_RATIO}
    if key not in known:
        close = difflib.get_close_matches(key, sorted(known), n=1)
        hint = f" (did you mean {close[0]}?)" if close else " (see `foampile keys`)"
        raise ConfigError(f"--vary {key}: unknown key{hint}")
    if len(set(labels)) != len(labels):
        raise ConfigError(f"--vary {key}: a value is repeated")
    values = tuple(parse_override(f"{key}={label}")[1] for label in labels)
    if key == ASPECT_RATIO:
        for label, value in zip(labels, values):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
                raise ConfigError(f"--vary {ASPECT_RATIO}: {label!r} is not a number > 0")
    return Axis(key, values, labels)


def pile_for_aspect_ratio(pile: Pile, a: float, keep: Keep) -> tuple[float, float]:
    """(L, H) with H/L = a, keeping the base pile's area L H, its length L or its height H."""
    if keep == "area":
        area = pile.length * pile.height
        return math.sqrt(area / a), math.sqrt(area * a)
    if keep == "length":
        return pile.length, a * pile.length
    if keep == "height":
        return pile.height / a, pile.height
    raise ValueError(f"keep must be one of {KEEP_CHOICES}, not {keep!r}")


_UNSAFE = re.compile(r"[^A-Za-z0-9_.+=-]")


def _short_names(keys: Sequence[str]) -> dict[str, str]:
    """The last part of each key (``friction_angle``), or the whole key where two would clash."""
    last = [k.rsplit(".", 1)[-1] for k in keys]
    return {k: (s if last.count(s) == 1 else k) for k, s in zip(keys, last)}


def build_grid(axes: Sequence[Axis], base: Scene, keep: Keep = "area") -> list[Point]:
    """Every combination of the axes' values, in the order given (the last axis varies fastest)."""
    keys = [a.key for a in axes]
    if len(set(keys)) != len(keys):
        raise ConfigError("--vary: the same key is given twice")
    if ASPECT_RATIO in keys and ({"pile.length", "pile.height"} & set(keys)):
        raise ConfigError(f"--vary {ASPECT_RATIO} sets pile.length and pile.height: do not vary them as well")
    short = _short_names(keys)
    points = []
    for combination in itertools.product(*(list(zip(a.values, a.labels)) for a in axes)):
        overrides, values, parts = [], {}, []
        for axis, (value, label) in zip(axes, combination):
            values[axis.key] = value
            parts.append(_UNSAFE.sub("_", f"{short[axis.key]}={label}"))
            if axis.key == ASPECT_RATIO:
                length, height = pile_for_aspect_ratio(base.pile, float(value), keep)
                overrides += [f"pile.length={length!r}", f"pile.height={height!r}"]
            else:
                overrides.append(f"{axis.key}={label}")
        points.append(Point(",".join(parts), values, tuple(overrides)))
    return points


# ---------------------------------------------------------------------------------------------
# One case, in a worker process


def default_jobs() -> int:
    """Concurrent serial cases: one per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def run_one_case(case_dir: Path, retry: bool = False, ranks: int = 1) -> dict[str, Any]:
    """Run and post-process one case, its messages into its own log; returns (and records) its status.

    This is what a worker process does. The record goes to ``CASE/sweep-status.json`` so that the
    sweep reads every outcome, a crash of the worker included, from the case folder.
    """
    from .post import POST_DIR, post_process
    from .runner import RunFailed, run_case

    status: dict[str, Any]
    started_at = time.time()
    with open(case_dir / CASE_LOG, "a") as log:

        def report(message: str) -> None:
            log.write(f"[foampile] {message}\n")
            log.flush()

        summary_path = case_dir / POST_DIR / "summary.json"
        try:
            try:
                record = run_case(case_dir, ranks=ranks, retry=retry, report=report, progress_stream=log)
                status = {"status": record.status, "reason": record.reason or ""}
            except RunFailed as failure:
                status = {"status": failure.record.status, "reason": failure.record.reason or ""}
            if status["status"] == "at_rest" or status["status"] in POSTABLE_FAILURES:
                post_process(case_dir, report=report)
            elif summary_path.exists():
                summary_path.unlink()  # a summary of an earlier run must not pass for this one
        except KeyboardInterrupt:
            status = {"status": INTERRUPTED, "reason": "interrupted; rerun the sweep to continue"}
        except FoampileError as error:
            status = {"status": FAILED, "reason": str(error).splitlines()[0]}
            report(str(error))
        except Exception as error:  # a bug: keep the traceback, let the other cases go on
            status = {"status": ERROR, "reason": f"{type(error).__name__}: {error}",
                      "traceback": traceback.format_exc()}
            report(status["traceback"])
    # Wall-clock start and end: they show how many cases ran at once.
    status.update(started_at=started_at, ended_at=time.time())
    write_json(case_dir / CASE_STATUS_FILE, status)
    return status


def _raise_interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def _interrupt_once(signum: int, frame: Any) -> None:
    """The first Ctrl-C or kill interrupts; later ones are ignored, so they cannot cut short the
    runner's stopping of its solver (a Ctrl-C reaches a worker both from the terminal and from
    the sweep)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise KeyboardInterrupt


def _worker_main(case_dir: str, retry: bool, ranks: int) -> None:
    # A kill stops the worker as Ctrl-C does: the runner then stops its interFoam and nothing
    # is marked done.
    signal.signal(signal.SIGTERM, _interrupt_once)
    signal.signal(signal.SIGINT, _interrupt_once)
    code = 0
    try:
        result = run_one_case(Path(case_dir), retry, ranks)
        code = 130 if result["status"] == INTERRUPTED else 0
    finally:
        sys.stdout.flush()
    os._exit(code)  # skip the parent's atexit handlers, inherited through fork


# ---------------------------------------------------------------------------------------------
# The sweep


def format_result(result: CaseResult) -> str:
    s = result.summary
    if s is None:
        return f"{result.name}: {result.status}" + (f" ({result.reason})" if result.reason else "")
    rest = f"at rest from t = {s['rest_since_s']:.3g} s" if s.get("rest_since_s") is not None else "not at rest"
    wall = f", {s['wall_time_s']:.1f} s wall" if s.get("wall_time_s") is not None else ""
    return (
        f"{result.name}: {result.status}, runout {100 * s['runout_m']:.1f} cm,"
        f" final height {100 * s['final_height_m']:.1f} cm, {rest}{wall}"
    )


def write_results_csv(path: Path, axes: Sequence[Axis], results: Sequence[CaseResult]) -> None:
    """``sweep.csv``: one row per case, its varied values then its results (docs/reports.md)."""
    varied = [a.key for a in axes]
    derived = ["pile.length", "pile.height"] if ASPECT_RATIO in varied else []

    def write(partial: Path) -> None:
        with open(partial, "w", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(["case", *varied, *derived, *RESULT_COLUMNS])
            for r in results:
                pile = (r.summary or {}).get("scene", {}).get("pile", {})
                row = r.row()
                writer.writerow(
                    [r.name, *(r.values[k] for k in varied), *(pile.get(k.split(".")[1], "") for k in derived),
                     *("" if row[c] is None else row[c] for c in RESULT_COLUMNS)]
                )

    write_atomically(path, write)


def read_result(point: Point, case_dir: Path) -> CaseResult:
    from .post import POST_DIR

    try:
        status = json.loads((case_dir / CASE_STATUS_FILE).read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return CaseResult(point.name, point.values, ERROR, f"the worker left no {CASE_STATUS_FILE}; see {CASE_LOG}")
    summary_path = case_dir / POST_DIR / "summary.json"
    summary = json.loads(summary_path.read_text()) if summary_path.is_file() else None
    return CaseResult(point.name, point.values, status["status"], status.get("reason", ""), summary)


def prepare_cases(
    base: Base, points: Sequence[Point], out_dir: Path, *, force: bool, report: Callable[[str], None]
) -> tuple[list[tuple[Point, Path]], list[CaseResult]]:
    """Render every valid case (or keep an identical existing one); the invalid ones become results.

    Refuses, before anything runs, a folder that holds a different scene: a rerun of the same
    sweep continues it, a changed sweep must not silently mix old and new cases.
    """
    from .case import SCENE_FILE, read_case_scene, write_case
    from .native import library_path

    scenes: list[tuple[Point, Scene]] = []
    invalid: list[CaseResult] = []
    for point in points:
        try:
            scenes.append((point, base.load(point.overrides)))
        except ConfigError as error:
            invalid.append(CaseResult(point.name, point.values, INVALID, str(error)))
            report(f"{point.name}: invalid: {error}")
    for point, scene in scenes:
        case_dir = out_dir / point.name
        if case_dir.exists() and not force:
            if not (case_dir / SCENE_FILE).is_file() or read_case_scene(case_dir) != scene:
                raise FoampileError(
                    f"{case_dir} exists and holds a different scene: choose another OUT_DIR or pass --force"
                )
    library = library_path(build=True, report=report) if scenes else None
    ready = []
    for point, scene in scenes:
        case_dir = out_dir / point.name
        if force or not case_dir.exists():
            write_case(scene, case_dir, library, force=force)  # type: ignore[arg-type]
        (case_dir / CASE_STATUS_FILE).unlink(missing_ok=True)
        ready.append((point, case_dir))
    return ready, invalid


def plan_sweep(
    base: Base,
    axes: Sequence[Axis],
    out_dir: Path,
    *,
    keep: Keep = "area",
    jobs: int = 1,
    ranks: int = 1,
    force: bool = False,
    report: Callable[[str], None] = print,
) -> tuple[list[Point], list[tuple[Point, Path]], list[CaseResult]]:
    """Render every case of the grid and write sweep.json; returns (points, ready cases, invalid)."""
    out_dir = Path(out_dir)
    points = build_grid(axes, base.load(), keep)
    out_dir.mkdir(parents=True, exist_ok=True)
    ready, invalid = prepare_cases(base, points, out_dir, force=force, report=report)
    plan = SweepPlan(
        base_config=str(base.config.resolve()) if base.config else None, base_preset=base.preset,
        sets=list(base.sets), vary=[{"key": a.key, "values": list(a.values)} for a in axes],
        keep=keep, jobs=jobs, ranks=ranks, cases=[{"name": p.name, "values": p.values} for p in points],
    )
    write_json(out_dir / SWEEP_FILE, asdict(plan))
    return points, ready, invalid


def check_cores(jobs: int, ranks: int) -> None:
    """Cases at a time times ranks per case must fit the cores: oversubscribing only slows all down."""
    cores = default_jobs()
    if jobs < 1 or ranks < 1:
        raise ConfigError(f"--jobs {jobs} and --np {ranks}: allowed >= 1")
    if jobs * ranks > cores:
        raise ConfigError(
            f"--jobs {jobs} x --np {ranks} = {jobs * ranks} cores, more than the {cores} this machine gives:"
            f" allowed --jobs <= {max(1, cores // ranks)}"
        )


def run_sweep(
    base: Base,
    axes: Sequence[Axis],
    out_dir: Path,
    *,
    keep: Keep = "area",
    jobs: int | None = None,
    ranks: int = 1,
    force: bool = False,
    retry: bool = False,
    report: Callable[[str], None] = print,
) -> list[CaseResult]:
    """Set up, run and post-process every case of the grid, ``jobs`` at a time; write sweep.csv.

    Each case runs on ``ranks`` MPI ranks; ``jobs`` defaults to as many cases as fit the cores.
    """
    from .openfoam import require_openfoam

    jobs = jobs or max(1, default_jobs() // ranks)
    check_cores(jobs, ranks)
    require_openfoam()
    out_dir = Path(out_dir)
    points, ready, invalid = plan_sweep(base, axes, out_dir, keep=keep, jobs=jobs, ranks=ranks, force=force,
                                        report=report)

    results: dict[str, CaseResult] = {r.name: r for r in invalid}
    order = [p.name for p in points]

    def save() -> None:
        write_results_csv(out_dir / RESULTS_FILE, axes, [results[n] for n in order if n in results])

    save()
    report(f"{len(ready)} case(s) to run in {out_dir}, {min(jobs, max(1, len(ready)))} at a time"
           + (f" on {ranks} ranks each" if ranks > 1 else "")
           + (f"; {len(invalid)} invalid" if invalid else ""))
    _run_concurrently(ready, jobs, retry, ranks, results, save, report)
    return [results[n] for n in order]


def _run_concurrently(
    ready: list[tuple[Point, Path]],
    jobs: int,
    retry: bool,
    ranks: int,
    results: dict[str, CaseResult],
    save: Callable[[], None],
    report: Callable[[str], None],
) -> None:
    """A worker process per case, at most ``jobs`` alive at once; results are read as each ends.

    Processes, not threads: each case's post-processing draws with matplotlib, which is not thread
    safe, and a Ctrl-C reaches every worker, whose runner then stops its interFoam.
    """
    context = multiprocessing.get_context("fork")  # `python -m foampile` cannot be re-imported by spawn
    pending = list(ready)
    running: dict[str, tuple[Point, Path, Any, float]] = {}
    done = 0

    previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        while pending or running:
            while pending and len(running) < jobs:
                point, case_dir = pending.pop(0)
                process = context.Process(target=_worker_main, args=(str(case_dir), retry, ranks), name=point.name)
                process.start()
                running[point.name] = (point, case_dir, process, time.monotonic())
                report(f"started {point.name}")
            multiprocessing.connection.wait([p.sentinel for _, _, p, _ in running.values()], timeout=1.0)
            for name, (point, case_dir, process, started) in list(running.items()):
                if process.is_alive():
                    continue
                process.join()
                del running[name]
                done += 1
                results[name] = read_result(point, case_dir)
                save()
                report(f"({done}/{len(ready)}) {format_result(results[name])}")
    except KeyboardInterrupt:
        for point, case_dir, process, _ in running.values():
            if process.is_alive():
                os.kill(process.pid, signal.SIGINT)  # the worker's runner stops its interFoam
        for point, case_dir, process, _ in running.values():
            process.join(timeout=30)
            if process.is_alive():
                process.kill()
                process.join()
            results[point.name] = read_result(point, case_dir)
        save()
        raise
    finally:
        signal.signal(signal.SIGTERM, previous)


def sweep_exit_code(results: Sequence[CaseResult]) -> int:
    """0 when every case came to rest, 1 otherwise (the sweep itself still went through)."""
    return 0 if results and all(r.status == "at_rest" for r in results) else 1
