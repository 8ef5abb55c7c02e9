"""Run a case: blockMesh, setFields, (decomposePar,) the solver its controlDict names (granularInterFoam
or interFoam), with live progress and each tool's log kept.

The solver's output is read line by line as it is written (``progress``), checked for the failure
classes at every step (``failures``), and the outcome recorded in ``run.json`` (``record``).
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path
from typing import Callable, TextIO

from ..case import ALPHA_FIELD, case_lock, read_case, require_times
from ..errors import RunError
from ..openfoam import files
from ..openfoam.build import expected_library_path
from ..openfoam.install import require_openfoam
from ..openfoam.tools import ToolFailed, describe_exit, log_tail, run_tool
from ..scene import ResolvedScene
from . import failures
from .parallel import arrange, check_ranks, solver_command
from .progress import Progress, ProgressPrinter, RestWatch, time_to_rest
from .record import RUN_RECORD, RunRecord, Work, read_run_record, read_work, write_run_record, write_work
from .status import Status
from .steady import SteadyWatch, restore_stop, stop_solver

# What a restart reads from the latest written time, besides the phase field.
RESTART_FIELDS = ("U", "p_rgh")
# How often the running solver's time is recorded (.foampile-work.json): what a SIGKILL may lose of it
# (a write costs some 0.1 ms).
WORK_SAVE_INTERVAL_S = 0.25


def solver_log(solver: str) -> str:
    """The name of a solver's log in a case: ``log.<solver>`` (``log.granularInterFoam``)."""
    return f"log.{solver}"


class RunFailed(RunError):
    """A run that ended in one of the failure classes; its record is in ``run.json``."""

    def __init__(self, record: RunRecord, case_dir: Path):
        self.record = record
        super().__init__(f"{case_dir}: run stopped, {record.status}: {record.reason}")


class _Stop(Exception):
    """Raised from the log reader to stop the solver when a failure shows."""

    def __init__(self, failure: failures.Failure):
        self.failure = failure


def set_aside_incomplete_times(case_dir: Path, report: Callable[[str], None]) -> None:
    """Rename cut-short latest time folders to ``T.incomplete`` (kept, not deleted) before a restart.

    A solver killed while writing leaves a folder with some fields missing or cut short, and
    interFoam would then refuse to continue from it.
    """
    roots = files.processor_roots(case_dir)
    required = (*RESTART_FIELDS, ALPHA_FIELD)
    for name in reversed(files.written_times(case_dir)):
        if float(name) == 0.0 or all(files.time_folder_complete(root / name, required) for root in roots):
            return
        for root in roots:
            folder = root / name
            if folder.exists():
                aside = folder.with_name(f"{name}.incomplete")
                n = 1
                while aside.exists():
                    aside, n = folder.with_name(f"{name}.incomplete{n}"), n + 1
                os.replace(folder, aside)
        report(f"t = {name} s was written only in part (an interrupted run): set aside as {name}.incomplete")


def earlier_segments(case_dir: Path, solver: str) -> list[Path]:
    """The logs of the solver runs an interrupted or failed run left, oldest first
    (``log.granularInterFoam.1``, ``.2``, ...): the run continues from them and costs them too."""
    found = []
    for path in Path(case_dir).glob(f"{solver_log(solver)}.*"):
        if path.suffix[1:].isdigit():
            found.append((int(path.suffix[1:]), path))
    return [path for _, path in sorted(found)]


def _keep_earlier_segment(case_dir: Path, solver: str) -> files.SolverCost:
    """Keep the log of a solver run that did not end the case's run (it is overwritten otherwise),
    and return what all earlier segments cost."""
    earlier = earlier_segments(case_dir, solver)
    log = solver_log(solver)
    if (case_dir / log).is_file():
        kept = case_dir / f"{log}.{len(earlier) + 1}"
        os.replace(case_dir / log, kept)
        earlier.append(kept)
    cost = files.NO_COST
    for segment in earlier:
        cost = cost + files.solver_cost(segment)
    return cost


def run_case(
    case_dir: Path,
    *,
    ranks: int = 1,
    retry: bool = False,
    oversubscribe: bool = False,
    report: Callable[[str], None] = print,
    progress_stream: TextIO = sys.stdout,
    status_file: Path | None = None,
) -> RunRecord:
    """blockMesh and setFields (once), then the solver from the last written time until rest.

    The run is watched step by step and stopped as soon as it shows one of the failure classes
    (``failures``); reaching the end-time cap without rest is the class ``creeping``. Whatever
    the outcome, ``run.json`` records it, and a failure raises ``RunFailed``. A case with a
    ``run.json`` is not run again, unless ``retry`` and its run failed: it then continues from its
    last written time.
    """
    case_dir = Path(case_dir)
    resolved = read_case(case_dir)
    check_ranks(ranks, resolved.mesh.cells, oversubscribe=oversubscribe)
    install = require_openfoam()
    with case_lock(case_dir, "run"):
        return _run(case_dir, resolved, install.version, ranks, retry, report, progress_stream, status_file)


def _run(
    case_dir: Path,
    resolved: ResolvedScene,
    openfoam_version: str,
    ranks: int,
    retry: bool,
    report: Callable[[str], None],
    progress_stream: TextIO,
    status_file: Path | None,
) -> RunRecord:
    require_times(case_dir)  # checked first: a --retry must not lose run.json to it
    if (record := read_run_record(case_dir)) is not None:
        if record.ok:
            ended = "steady" if record.status == Status.STEADY else f"time to rest {record.time_to_rest_s:g} s"
            report(f"{case_dir}: already run ({ended}); nothing to do")
            return record
        if not retry:
            report(f"{case_dir}: an earlier run failed; pass --retry to run it again")
            raise RunFailed(record, case_dir)
        (case_dir / RUN_RECORD).unlink()

    tools: dict[str, float] = {}
    # The solver and the library as the case was rendered (case.json's scene; its controlDict names
    # the same): read from there, a run needs no dictionary parser (PyFoam's import and parse were a
    # tenth of `foampile run`'s CPU beyond the solver on a small case; benchmarks/fixed_cost.py).
    solver: str = resolved.scene.numerics.solver
    log = solver_log(solver)
    earlier = _keep_earlier_segment(case_dir, solver)
    # The earlier segments' work, as recorded while they ran (or, for a case run before that record,
    # from their logs: the solver's clock in whole seconds).
    done_before = read_work(case_dir) or Work(
        {solver: earlier.clock_time_s} if earlier.steps else {}, earlier.clock_time_s
    )
    started = time.monotonic()
    last_saved = -math.inf

    def save(solver_time: float | None = None) -> Work:
        """The run's work so far, recorded (a kill from now on loses at most WORK_SAVE_INTERVAL_S of it)."""
        nonlocal last_saved
        now = {**tools, **({solver: solver_time} if solver_time is not None else {})}
        work = done_before + Work(now, time.monotonic() - started)
        write_work(case_dir, work)
        last_saved = time.monotonic()
        return work

    def ran(more: dict[str, float]) -> None:
        tools.update(more)
        save()

    if not files.has_mesh(case_dir):
        report("blockMesh: meshing the box")
        ran({"blockMesh": run_tool(case_dir, ["blockMesh"])})
    set_aside_incomplete_times(case_dir, report)
    written = [float(t) for t in files.written_times(case_dir)]
    if written == [0.0] and not files.processor_count(case_dir):
        report("setFields: filling the pile")
        ran({"setFields": run_tool(case_dir, ["setFields"])})
    else:
        report(f"{solver}: continuing from t = {written[-1]:g} s")
    ran(arrange(case_dir, ranks, report))

    numerics = resolved.scene.numerics
    to_end_time = numerics.stop_at == "end_time"  # a run to a chosen time, not to rest
    progress = Progress(time=written[-1] if written else 0.0)
    watch = RestWatch(resolved.time_scale, resolved.rest_speed, resolved.rest_duration, resolved.rest_check_from)
    printer = ProgressPrinter(
        numerics.end_time, watch, progress_stream, status_file=status_file, solver=solver, to_rest=not to_end_time
    )

    steady = (
        None if resolved.steady_time is None else SteadyWatch(resolved.steady_time, resolved.steady_tolerance or 0.0)
    )

    def on_line(line: str) -> None:
        if progress.update(line):
            printer(progress)
            if time.monotonic() - last_saved >= WORK_SAVE_INTERVAL_S:
                save(time.monotonic() - solver_started)
            if (failure := failures.check_step(progress, resolved.limits, resolved.grain_volume)) is not None:
                raise _Stop(failure)
            if steady is not None and steady.update(progress.time, progress.kinetic_energy):
                stop_solver(case_dir)

    ranks_text = f" on {ranks} ranks" if ranks > 1 else ""
    if to_end_time:
        goal = f"to t = {numerics.end_time:g} s (numerics.stop_at = end_time)"
    elif steady is not None:
        goal = f"to a steady flow or t = {numerics.end_time:g} s"
    else:
        goal = f"to rest or t = {numerics.end_time:g} s"
    report(f"{solver}{ranks_text}: running {goal}")
    failure: failures.Failure | None = None
    tail = None
    solver_started = time.monotonic()
    last_saved = -math.inf  # the solver's first step is recorded at once
    try:
        run_tool(case_dir, solver_command(solver, ranks), on_line, log_name=log)
    except _Stop as stop:
        failure = stop.failure
    except ToolFailed as crash:
        failure, tail = failures.Failure(Status.CRASHED, f"{solver} {describe_exit(crash.code)}"), crash.tail
    finally:
        printer(progress, final=True)
        if steady is not None:
            restore_stop(case_dir)
    work = save(time.monotonic() - solver_started)
    history = files.read_grains_at_rest(case_dir)
    # A steady flow's goal is steadiness, not rest: reaching the cap without either is "creeping".
    reached = progress.rest_since if steady is None else steady.steady_since
    if failure is None and reached is None and not to_end_time:
        scene = resolved.scene
        failure = failures.creeping(
            progress,
            numerics.end_time,
            resolved.rest_speed,
            resolved.rest_duration,
            resolved.rest_check_from,
            sloped_mixture=scene.geometry.slope > 0 and resolved.interface_stress == "mixture",
        )
    if failure is not None and tail is None:
        tail = log_tail(case_dir / log)
    record = RunRecord(
        status=(
            failure.kind
            if failure is not None
            else Status.AT_END_TIME
            if to_end_time
            else Status.AT_REST
            if steady is None
            else Status.STEADY
        ),
        simulated_time_s=progress.time,
        # The solution's steps: the record of every step, across the segments, with the steps an
        # interrupted segment computed after its last write counted once (read_grains_at_rest drops
        # them); the logs' count should the record lack them.
        steps=len(history["time_s"]) if history else earlier.steps + progress.steps,
        # Every step computed, as the solver's own tables count them (a killed runner's log lacks
        # the steps its solver made before it noticed); the logs' count should they lack them.
        steps_computed=files.steps_recorded(case_dir) or earlier.steps + progress.steps,
        wall_time_s=work.wall_time_s,
        # From the whole record rather than the log: a continued run's rest detector starts again.
        # (The log's own word, should the record ever lack this segment.)
        time_to_rest_s=(time_to_rest(history, resolved.rest_speed, resolved.rest_check_from) or progress.rest_since)
        if failure is None and steady is None
        else None,
        cells=resolved.mesh.cells,  # blockMesh's count (the scene's mesh is resolved to the cell)
        tools=work.tools,
        reason=None if failure is None else failure.reason,
        log_tail=tail,
        ranks=ranks,
        openfoam_version=openfoam_version,
        # Where the library the case names was found (tools.native_env put it on LD_LIBRARY_PATH).
        library=str(expected_library_path()),
        cpu_time_s=earlier.cpu_time_s + progress.cpu_time,
        segments=1 + len(earlier_segments(case_dir, solver)),
    )
    write_run_record(case_dir, record)
    if failure is not None:
        if failure.kind == Status.CRASHED:
            report(f"{solver} crashed; the end of {log}:\n{tail}")
        raise RunFailed(record, case_dir)
    computed = (
        f" ({record.steps_computed} computed over {record.segments} segments)"
        if record.steps_computed != record.steps
        else ""
    )
    cost = f"after {record.steps} steps{computed} and {record.wall_time_s:.1f} s wall"
    if to_end_time:
        rest = (
            "not at rest"
            if record.time_to_rest_s is None
            else f"at rest since t = {record.time_to_rest_s:g} s (time to rest)"
        )
        report(
            f"{solver}: the run stopped at t = {record.simulated_time_s:g} s, the end time it was to run to"
            f" (numerics.stop_at = end_time), {rest}; {cost}"
        )
    elif steady is not None:
        report(
            f"{solver}: the flow was steady at t = {steady.steady_since:g} s (its kinetic energy changed by less"
            f" than {100 * (resolved.steady_tolerance or 0):g} % over {resolved.steady_time:.3g} s); the run stopped at"
            f" t = {record.simulated_time_s:g} s, {cost}"
        )
    else:
        report(
            f"{solver}: the collapse ended at t = {record.time_to_rest_s:g} s (time to rest); the run stopped at"
            f" t = {record.simulated_time_s:g} s, {cost}"
        )
    return record
