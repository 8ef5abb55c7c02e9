"""Run a rendered case: blockMesh, setFields, interFoam, with live progress and each tool's log kept.

The solver's output is read line by line as it is written: the four kinds of line progress needs
(time, Courant number, time step, the grainsAtRest record) are matched here directly. PyFoam's
runners do this too, but leave state files in the case and report success from the log alone,
whatever the exit code; a small reader of our own does neither.
"""

from __future__ import annotations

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

from .case import read_case_scene
from .errors import FoampileError
from .openfoam import openfoam_env, require_openfoam

RUN_RECORD = "run.json"
LOG_TAIL_LINES = 25

_TIME = re.compile(r"^Time = ([-+0-9.eE]+)\s*$")
_COURANT = re.compile(r"^Courant Number mean: \S+ max: ([-+0-9.eE]+|nan|inf)")
_DELTA_T = re.compile(r"^deltaT = ([-+0-9.eE]+|nan|inf)")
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
            self.kinetic_energy, _, self.peak_speed, self.front = (float(g) for g in m.groups()[:4])
            return True
        elif m := _AT_REST_END.match(line):
            self.rest_since = float(m.group(1))
        return False


@dataclass
class RunRecord:
    """Written to ``run.json`` when a run ends; the case counts as run only once it exists."""

    status: str  # "at_rest" or "end_time"
    simulated_time_s: float
    steps: int
    wall_time_s: float
    rest_since_s: float | None
    cells: int
    tools: dict[str, float] = field(default_factory=dict)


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
            env=openfoam_env(),
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            text=True,
            bufsize=1,
            start_new_session=True,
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
        raise FoampileError(
            f"{args[0]} failed (exit code {code}) in {case_dir}; the end of {log_path.name}:\n{_tail(log_path)}"
        )
    return time.monotonic() - started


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


def _written_times(case_dir: Path) -> list[float]:
    times = []
    for entry in case_dir.iterdir():
        try:
            value = float(entry.name)
        except ValueError:
            continue
        if entry.is_dir():
            times.append(value)
    return sorted(times)


def read_run_record(case_dir: Path) -> RunRecord | None:
    path = Path(case_dir) / RUN_RECORD
    if not path.is_file():
        return None
    return RunRecord(**json.loads(path.read_text()))


def _write_json_atomically(path: Path, data: object) -> None:
    partial = path.with_name(path.name + ".partial")
    partial.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(partial, path)


def run_case(
    case_dir: Path,
    *,
    report: Callable[[str], None] = print,
    progress_stream: TextIO = sys.stdout,
) -> RunRecord:
    """blockMesh and setFields (once), then interFoam from the last written time until rest or the cap."""
    case_dir = Path(case_dir)
    scene = read_case_scene(case_dir)
    require_openfoam()
    if (record := read_run_record(case_dir)) is not None:
        report(f"{case_dir}: already run ({record.status} at t = {record.simulated_time_s:g} s); nothing to do")
        return record

    tools: dict[str, float] = {}
    started = time.monotonic()
    if not (case_dir / "constant" / "polyMesh" / "owner").is_file():
        report("blockMesh: meshing the box")
        tools["blockMesh"] = run_tool(case_dir, ["blockMesh"])
    written = _written_times(case_dir)
    if written == [0.0]:
        report("setFields: filling the pile")
        tools["setFields"] = run_tool(case_dir, ["setFields"])
    else:
        report(f"interFoam: continuing from t = {written[-1]:g} s")

    progress = Progress(time=written[-1] if written else 0.0)
    printer = ProgressPrinter(scene.numerics.end_time, progress_stream)

    def on_line(line: str) -> None:
        if progress.update(line):
            printer(progress)

    report(f"interFoam: running to rest or t = {scene.numerics.end_time:g} s")
    try:
        tools["interFoam"] = run_tool(case_dir, ["interFoam"], on_line)
    finally:
        printer(progress, final=True)
    record = RunRecord(
        status="at_rest" if progress.rest_since is not None else "end_time",
        simulated_time_s=progress.time,
        steps=progress.steps,
        wall_time_s=time.monotonic() - started,
        rest_since_s=progress.rest_since,
        cells=_cell_count(case_dir),
        tools=tools,
    )
    _write_json_atomically(case_dir / RUN_RECORD, asdict(record))
    report(
        f"interFoam: {'grains at rest' if record.status == 'at_rest' else 'reached the end-time cap'}"
        f" at t = {record.simulated_time_s:g} s after {record.steps} steps, {record.wall_time_s:.1f} s wall"
    )
    return record


def _cell_count(case_dir: Path) -> int:
    owner = case_dir / "constant" / "polyMesh" / "owner"
    # The header's note carries "nCells:N"; reading it avoids parsing the mesh.
    with open(owner, errors="replace") as stream:
        for line in stream:
            if m := re.search(r"nCells:\s*(\d+)", line):
                return int(m.group(1))
            if line.startswith("("):
                break
    return 0
