"""Run a rendered case: blockMesh, setFields, interFoam, with live progress and each tool's log kept.

The solver's output is read line by line as it is written: the four kinds of line progress needs
(time, Courant number, time step, the grainsAtRest record) are matched here directly. PyFoam's
runners do this too, but leave state files in the case and report success from the log alone,
whatever the exit code; a small reader of our own does neither.
"""

from __future__ import annotations

import ctypes
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from collections import deque
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, TextIO

from . import failures
from .atomic import write_json
from .case import ALPHA_FIELD, read_case_scene, written_times
from .domain import resolve
from .errors import FoampileError
from .openfoam import openfoam_env, require_openfoam

RUN_RECORD = "run.json"
LOG_TAIL_LINES = 25

_TIME = re.compile(r"^Time = ([-+0-9.eE]+)\s*$")
_NUMBER = r"([-+0-9.eE]+|-?nan|-?inf)"
_COURANT = re.compile(r"^Courant Number mean: \S+ max: " + _NUMBER)
_DELTA_T = re.compile(r"^deltaT = " + _NUMBER)
_REST = re.compile(
    r"^grainsAtRest \S+: kineticEnergy (\S+) grainVolume (\S+) peakSpeed (\S+) front (\S+) atRest (\d)"
)
_AT_REST_END = re.compile(r"^grainsAtRest \S+: grains at rest since t = (\S+) s")


@dataclass
class Progress:
    """What the solver has said so far."""

    time: float = 0.0
    courant: float = 0.0
    delta_t: float = 0.0
    kinetic_energy: float = 0.0
    grain_volume: float = 0.0
    peak_speed: float = 0.0
    front: float = 0.0
    steps: int = 0
    rest_since: float | None = None

    def update(self, line: str) -> bool:
        """Take one log line; True when it completed a time step's record."""
        if m := _TIME.match(line):
            self.time = float(m.group(1))
            self.steps += 1
        elif m := _COURANT.match(line):
            self.courant = float(m.group(1))
        elif m := _DELTA_T.match(line):
            self.delta_t = float(m.group(1))
        elif m := _REST.match(line):
            self.kinetic_energy, self.grain_volume, self.peak_speed, self.front = (
                float(g) for g in m.groups()[:4]
            )
            return True
        elif m := _AT_REST_END.match(line):
            self.rest_since = float(m.group(1))
        return False


@dataclass
class RunRecord:
    """Written to ``run.json`` when a run ends, whichever way; the case counts as run once it exists.

    ``status`` is ``at_rest`` or one of ``failures.FAILURE_CLASSES``, explained by ``reason``.
    """

    status: str
    simulated_time_s: float
    steps: int
    wall_time_s: float
    rest_since_s: float | None
    cells: int
    tools: dict[str, float] = field(default_factory=dict)
    reason: str | None = None
    log_tail: str | None = None
    ranks: int = 1

    @property
    def ok(self) -> bool:
        return self.status == failures.OK


class RunFailed(FoampileError):
    """A run that ended in one of the failure classes; its record is in ``run.json``."""

    def __init__(self, record: RunRecord, case_dir: Path):
        self.record = record
        super().__init__(f"{case_dir}: run stopped, {record.status}: {record.reason}")


class _Stop(Exception):
    """Raised from the log reader to stop the solver when a failure shows."""

    def __init__(self, failure: failures.Failure):
        self.failure = failure


def _tail(path: Path, lines: int = LOG_TAIL_LINES) -> str:
    try:
        with open(path, errors="replace") as stream:
            return "".join(deque(stream, maxlen=lines))
    except FileNotFoundError:
        return "(no log)"


class ProgressPrinter:
    """One status line: rewritten in place on a terminal, printed every few seconds otherwise."""

    def __init__(self, end_time: float, stream: TextIO = sys.stdout, interval_s: float = 5.0):
        self.end_time = end_time
        self.stream = stream
        self.tty = stream.isatty()
        self.interval_s = 0.5 if self.tty else interval_s
        self.started = time.monotonic()
        self.last_print = -math.inf

    def __call__(self, progress: Progress, final: bool = False) -> None:
        now = time.monotonic()
        if not final and now - self.last_print < self.interval_s:
            return
        self.last_print = now
        elapsed = now - self.started
        fraction = min(1.0, progress.time / self.end_time) if self.end_time > 0 else 1.0
        eta = elapsed * (1 - fraction) / fraction if fraction > 0 else math.inf
        line = (
            f"  interFoam t = {progress.time:.4g}/{self.end_time:g} s ({100 * fraction:3.0f}%)"
            f"  Co {progress.courant:.2f}  dt {progress.delta_t:.2e} s"
            f"  peak grain speed {progress.peak_speed:.3f} m/s"
            f"  wall {elapsed:.0f} s  ETA (cap) {eta:.0f} s"
        )
        if self.tty:
            self.stream.write("\r" + line.ljust(120)[:160] + ("\n" if final else ""))
        else:
            self.stream.write(line + "\n")
        self.stream.flush()


def _die_with_parent() -> None:
    """In the child, before exec: ask Linux to send SIGTERM when foampile dies, even by SIGKILL,
    so that no solver is left running without anyone to read it."""
    PR_SET_PDEATHSIG = 1
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


def run_tool(
    case_dir: Path,
    args: list[str],
    on_line: Callable[[str], None] | None = None,
    log_name: str | None = None,
) -> float:
    """Run one OpenFOAM tool in the case, its output to ``log.<tool>``; returns the wall time.

    The tool runs in its own process group so that Ctrl-C or a kill of foampile stops it too.
    """
    log_path = case_dir / (log_name or f"log.{args[0]}")
    started = time.monotonic()
    with open(log_path, "w") as log:
        process = subprocess.Popen(
            args,
            cwd=case_dir,
            env={**openfoam_env(), "PWD": str(case_dir.resolve())},  # OpenFOAM warns when PWD is not the cwd
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            text=True,
            bufsize=1,
            start_new_session=True,
            preexec_fn=_die_with_parent,
        )
        try:
            assert process.stdout is not None
            for line in process.stdout:
                log.write(line)
                if on_line is not None:
                    on_line(line.rstrip("\n"))
            code = process.wait()
        except BaseException:
            _stop(process)
            raise
    if code != 0:
        raise ToolFailed(args[0], code, log_path)
    return time.monotonic() - started


class ToolFailed(FoampileError):
    """An OpenFOAM tool that exited with an error; the message ends with its log's last lines."""

    def __init__(self, tool: str, code: int, log_path: Path):
        self.tool, self.code, self.tail = tool, code, _tail(log_path)
        super().__init__(
            f"{tool} failed (exit code {code}) in {log_path.parent}; the end of {log_path.name}:\n{self.tail}"
        )


def _stop(process: subprocess.Popen[str]) -> None:
    """Stop a tool and everything it started (mpirun's ranks included)."""
    if process.poll() is not None:
        return
    try:
        os.killpg(process.pid, signal.SIGTERM)
        process.wait(timeout=10)
    except (ProcessLookupError, subprocess.TimeoutExpired):
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        process.wait()


def read_run_record(case_dir: Path) -> RunRecord | None:
    path = Path(case_dir) / RUN_RECORD
    if not path.is_file():
        return None
    return RunRecord(**json.loads(path.read_text()))


_FOOTER = "// ****"
_RESTART_FIELDS = ("U", "p_rgh")


def _time_folder_complete(folder: Path, phase_field: str) -> bool:
    """Whether a written time holds every field a restart reads, each written to its last line.

    A solver killed while writing leaves a folder with some fields missing or cut short, and
    interFoam would then refuse to continue from it.
    """
    for name in (*_RESTART_FIELDS, phase_field):
        if not (folder / name).is_file():
            return False
    for path in folder.iterdir():
        if path.is_file():
            with open(path, "rb") as stream:
                stream.seek(max(0, path.stat().st_size - 200))
                lines = stream.read().decode(errors="replace").strip().splitlines()
            if not lines or not lines[-1].startswith(_FOOTER):
                return False
    return True


def set_aside_incomplete_times(case_dir: Path, report: Callable[[str], None]) -> None:
    """Rename cut-short latest time folders to ``T.incomplete`` (kept, not deleted) before a restart."""
    roots = sorted(case_dir.glob("processor[0-9]*")) or [case_dir]
    names = written_times(case_dir)
    for name in reversed(names):
        if float(name) == 0.0 or all(_time_folder_complete(root / name, ALPHA_FIELD) for root in roots):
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


def _decompose(case_dir: Path, ranks: int, report: Callable[[str], None]) -> float:
    """Cut the case into ``ranks`` pieces along x, unless it already is."""
    processors = sorted(case_dir.glob("processor[0-9]*"))
    if len(processors) == ranks:
        return 0.0
    if processors:
        raise FoampileError(
            f"{case_dir} is decomposed for {len(processors)} ranks: run it with --np {len(processors)}"
        )
    report(f"decomposePar: cutting the box into {ranks} pieces")
    decompose_dict = "system/decomposeParDict"
    started = time.monotonic()
    for key, value in (("numberOfSubdomains", str(ranks)), ("simpleCoeffs.n", f"({ranks} 1 1)")):
        run_tool(case_dir, ["foamDictionary", "-entry", key, "-set", value, decompose_dict], log_name="log.foamDictionary")
    run_tool(case_dir, ["decomposePar"])
    return time.monotonic() - started


def solver_command(ranks: int) -> list[str]:
    """interFoam, serial or under mpirun (root is allowed through openfoam_env's variables)."""
    if ranks == 1:
        return ["interFoam"]
    oversubscribe = ["--oversubscribe"] if ranks > (os.cpu_count() or 1) else []
    return ["mpirun", "-np", str(ranks), *oversubscribe, "interFoam", "-parallel"]


def run_case(
    case_dir: Path,
    *,
    ranks: int = 1,
    retry: bool = False,
    report: Callable[[str], None] = print,
    progress_stream: TextIO = sys.stdout,
) -> RunRecord:
    """blockMesh and setFields (once), then interFoam from the last written time until rest.

    The run is watched step by step and stopped as soon as it shows one of the failure classes
    (``failures``); reaching the end-time cap without rest is the class ``creeping``. Whatever
    the outcome, ``run.json`` records it, and a failure raises ``RunFailed``. A case with a
    ``run.json`` is not run again, unless ``retry`` and its run failed: it then continues from its
    last written time.
    """
    case_dir = Path(case_dir)
    scene = read_case_scene(case_dir)
    require_openfoam()
    if (record := read_run_record(case_dir)) is not None:
        if record.ok:
            report(f"{case_dir}: already run (at rest at t = {record.simulated_time_s:g} s); nothing to do")
            return record
        if not retry:
            report(f"{case_dir}: an earlier run failed; pass --retry to run it again")
            raise RunFailed(record, case_dir)
        (case_dir / RUN_RECORD).unlink()

    tools: dict[str, float] = {}
    started = time.monotonic()
    if not (case_dir / "constant" / "polyMesh" / "owner").is_file():
        report("blockMesh: meshing the box")
        tools["blockMesh"] = run_tool(case_dir, ["blockMesh"])
    set_aside_incomplete_times(case_dir, report)
    written = [float(t) for t in written_times(case_dir)]
    if written == [0.0] and not (case_dir / "processor0").is_dir():
        report("setFields: filling the pile")
        tools["setFields"] = run_tool(case_dir, ["setFields"])
    else:
        report(f"interFoam: continuing from t = {written[-1]:g} s")
    if ranks > 1:
        tools["decomposePar"] = _decompose(case_dir, ranks, report)
    elif (case_dir / "processor0").is_dir():
        raise FoampileError(f"{case_dir} is decomposed: run it with --np {len(list(case_dir.glob('processor[0-9]*')))}")

    progress = Progress(time=written[-1] if written else 0.0)
    printer = ProgressPrinter(scene.numerics.end_time, progress_stream)
    limits = failures.Limits.for_scene(scene)

    def on_line(line: str) -> None:
        if progress.update(line):
            printer(progress)
            if (failure := failures.check_step(progress, limits)) is not None:
                raise _Stop(failure)

    ranks_text = f" on {ranks} ranks" if ranks > 1 else ""
    report(f"interFoam{ranks_text}: running to rest or t = {scene.numerics.end_time:g} s")
    failure: failures.Failure | None = None
    log_tail = None
    try:
        tools["interFoam"] = run_tool(case_dir, solver_command(ranks), on_line, log_name="log.interFoam")
    except _Stop as stop:
        failure = stop.failure
    except ToolFailed as crash:
        failure, log_tail = failures.Failure(failures.CRASHED, f"interFoam exited with code {crash.code}"), crash.tail
    finally:
        printer(progress, final=True)
    if failure is None and progress.rest_since is None:
        failure = failures.creeping(scene.numerics.end_time, progress.peak_speed, resolve(scene).rest_speed)
    if failure is not None and log_tail is None:
        log_tail = _tail(case_dir / "log.interFoam")
    record = RunRecord(
        status=failures.OK if failure is None else failure.kind,
        simulated_time_s=progress.time,
        steps=progress.steps,
        wall_time_s=time.monotonic() - started,
        rest_since_s=progress.rest_since,
        cells=cell_count(case_dir),
        tools=tools,
        reason=None if failure is None else failure.reason,
        log_tail=log_tail,
        ranks=ranks,
    )
    write_json(case_dir / RUN_RECORD, asdict(record))
    if failure is not None:
        if failure.kind == failures.CRASHED:
            report(f"interFoam crashed; the end of log.interFoam:\n{log_tail}")
        raise RunFailed(record, case_dir)
    report(
        f"interFoam: grains at rest at t = {record.simulated_time_s:g} s after {record.steps} steps,"
        f" {record.wall_time_s:.1f} s wall"
    )
    return record


def cell_count(case_dir: Path) -> int:
    owner = case_dir / "constant" / "polyMesh" / "owner"
    # The header's note carries "nCells:N"; reading it avoids parsing the mesh.
    with open(owner, errors="replace") as stream:
        for line in stream:
            if m := re.search(r"nCells:\s*(\d+)", line):
                return int(m.group(1))
            if line.startswith("("):
                break
    return 0
