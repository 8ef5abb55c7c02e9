"""What the solver leaves besides fields: the log lines foampile reads, and the ``grainsAtRest``
function object's table across restart segments.

PyFoam's log analysers need custom line analysers for all but two of the lines needed here and
file a step's Courant number one step late, so the few patterns are matched here directly.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from pathlib import Path

import numpy as np

from .layout import time_value

GRAINS_AT_REST = "grainsAtRest"
# The columns grainsAtRest writes (openfoam_src/functionObjects/grainsAtRest) and the names
# foampile gives them; the log line and the .dat table carry the same ones.
GRAINS_AT_REST_COLUMNS = (
    ("kineticEnergy", "kinetic_energy_J_per_m"),
    ("grainVolume", "grain_volume_m2"),
    ("peakSpeed", "peak_speed_m_per_s"),
    ("front", "front_m"),
    ("atRest", "at_rest"),
)

_NUMBER = r"([-+0-9.eE]+|-?nan|-?inf)"
# runTimeModifiable: the solver says so when it re-reads an edited dictionary.
_RE_READ = re.compile(r"Re-reading object (\S+) from file")
_LOG_PATTERNS = {
    "time": re.compile(r"^Time = ([-+0-9.eE]+)\s*$"),
    "courant": re.compile(r"^Courant Number mean: \S+ max: " + _NUMBER),
    "delta_t": re.compile(r"^deltaT = " + _NUMBER),
    # After every step: the solver's CPU time and wall-clock time since it started.
    "execution": re.compile(r"^ExecutionTime = ([-+0-9.eE]+) s\s+ClockTime = ([-+0-9.eE]+) s"),
    # After every step: the phase fraction's volume and bounds (the phase's name is the case's).
    "phase_bounds": re.compile(
        r"^Phase-1 volume fraction = \S+\s+Min\(\S+\) = " + _NUMBER + r"\s+Max\(\S+\) = " + _NUMBER
    ),
    "rest_since": re.compile(rf"^{GRAINS_AT_REST} \S+: grains at rest since t = (\S+) s"),
    GRAINS_AT_REST: re.compile(
        rf"^{GRAINS_AT_REST} \S+: " + " ".join(f"{column} (\\S+)" for column, _ in GRAINS_AT_REST_COLUMNS)
    ),
}


@dataclass(frozen=True)
class LogLine:
    """One line of interFoam's output that foampile reads: its kind and its numbers (or the name of
    the dictionary it re-read)."""

    kind: str  # time, courant, delta_t, execution, phase_bounds, rest_since, grainsAtRest or re_read
    values: tuple[float, ...] = ()
    name: str = ""


def parse_log_line(line: str) -> LogLine | None:
    for kind, pattern in _LOG_PATTERNS.items():
        if m := pattern.match(line):
            return LogLine(kind, tuple(float(g) for g in m.groups()))
    if m := _RE_READ.search(line):  # after the name of the function that printed it
        return LogLine("re_read", name=m.group(1))
    return None


@dataclass(frozen=True)
class SolverCost:
    """What one solver run (a segment of a case's run) cost, from its log."""

    steps: int
    cpu_time_s: float
    clock_time_s: float

    def __add__(self, other: SolverCost) -> SolverCost:
        return SolverCost(
            self.steps + other.steps, self.cpu_time_s + other.cpu_time_s, self.clock_time_s + other.clock_time_s
        )


NO_COST = SolverCost(0, 0.0, 0.0)


def solver_cost(log: Path) -> SolverCost:
    """The steps a solver log shows and the CPU and clock time of its last step (what it cost up to
    where it ended, an interrupted run included)."""
    steps, cpu, clock = 0, 0.0, 0.0
    with open(log, errors="replace") as stream:
        for line in stream:
            parsed = parse_log_line(line.rstrip("\n"))
            if parsed is None:
                continue
            if parsed.kind == "time":
                steps += 1
            elif parsed.kind == "execution":
                cpu, clock = parsed.values
    return SolverCost(steps, cpu, clock)


def grain_fraction_peak(log: Path) -> float:
    """The largest grain fraction a solver log reports after any step (1 where nothing was reported):
    how close a run came to the bound the runner stops at."""
    peak = 1.0
    with open(log, errors="replace") as stream:
        for line in stream:
            parsed = parse_log_line(line.rstrip("\n"))
            if parsed is not None and parsed.kind == "phase_bounds":
                peak = max(peak, parsed.values[1])
    return peak


_SOLVE = re.compile(
    r"Solving for (?P<field>\S+), Initial residual = (?P<initial>\S+), Final residual = (?P<final>\S+),"
    r" No Iterations (?P<iterations>\d+)"
)
# granularInterFoam's per-step profile (openfoam_src/solvers/granularInterFoam/stepProfile.H).
_PROFILE = re.compile(r"^Profile:((?: [A-Za-z]+ [-+0-9.eE]+)+) s$")


def solver_iterations(log: Path) -> dict[str, float]:
    """Mean linear-solver iterations per solve of each field, from a solver log."""
    counts: dict[str, list[int]] = {}
    for line in Path(log).read_text(errors="replace").splitlines():
        if m := _SOLVE.search(line):
            counts.setdefault(m["field"], []).append(int(m["iterations"]))
    return {field: sum(n) / len(n) for field, n in counts.items()}


@dataclass(frozen=True)
class StepWork:
    """What one time step of a solver log did: its linear solves and their iterations per field
    (``{"p_rgh": [12, 3], "Ux": [5, 4], ...}``), each solve's initial and final residuals in the
    same order (how far each corrector started from converged, and where its solve stopped), and,
    from granularInterFoam, the CPU seconds of each part of the step (``alpha``, ``viscosity``,
    ``momentum`` (its assembly), ``momentumSolve``, ``pressure``, ``pressureSolve``, ``other``;
    empty for interFoam, which does not say)."""

    time: float
    solves: dict[str, list[int]]
    profile: dict[str, float]
    residuals: dict[str, list[float]] = dataclass_field(default_factory=dict)
    final_residuals: dict[str, list[float]] = dataclass_field(default_factory=dict)

    def count(self, field: str) -> int:
        """How many times ``field`` was solved for in this step (``p_rgh``: the pressure solves)."""
        return len(self.solves.get(field, []))

    def iterations(self, *fields: str) -> int:
        """The linear-solver iterations of this step's solves of ``fields``, summed (``"Ux", "Uy"``:
        the momentum solves')."""
        return sum(sum(self.solves.get(field, [])) for field in fields)


def step_work(log: Path) -> list[StepWork]:
    """Every time step of a solver log, in order (a step cut short by the end of the log included)."""
    steps: list[StepWork] = []
    for line in Path(log).read_text(errors="replace").splitlines():
        parsed = _LOG_PATTERNS["time"].match(line)
        if parsed:
            steps.append(StepWork(float(parsed.group(1)), {}, {}))
        elif not steps:
            continue
        elif m := _SOLVE.search(line):
            steps[-1].solves.setdefault(m["field"], []).append(int(m["iterations"]))
            steps[-1].residuals.setdefault(m["field"], []).append(float(m["initial"]))
            steps[-1].final_residuals.setdefault(m["field"], []).append(float(m["final"]))
        elif m := _PROFILE.match(line):
            words = m.group(1).split()
            steps[-1].profile.update({name: float(value) for name, value in zip(words[::2], words[1::2])})
    return steps


def read_grains_at_rest(case: Path) -> dict[str, np.ndarray]:
    """The grainsAtRest record of every time step, {"time_s": ..., "kinetic_energy_J_per_m": ...}.

    A run continued from a later time T writes a new segment, ``postProcessing/grainsAtRest/T/``;
    the segments are read in order, and what an earlier segment recorded after T (steps of an
    interrupted run that were computed again) gives way to the later one. Empty if none was written.
    """
    width = 1 + len(GRAINS_AT_REST_COLUMNS)
    segments = grains_at_rest_segments(case)
    tables = []
    for k, (_, path) in enumerate(segments):
        data = _read_table(path, width)
        if k + 1 < len(segments):
            data = data[data[:, 0] <= segments[k + 1][0] * (1 + 1e-12)]
        tables.append(data)
    data = np.concatenate(tables) if tables else np.zeros((0, width))
    names = ["time_s", *(name for _, name in GRAINS_AT_REST_COLUMNS)]
    return {name: data[:, i] for i, name in enumerate(names)} if len(data) else {}


def steps_recorded(case: Path) -> int:
    """Every step the solver recorded in grainsAtRest's tables, across the restart segments, the steps
    an interrupted segment computed after its last write (and computed again) included: the steps
    computed, as the solver itself wrote them (its log, read through a runner that was killed, may
    lack the last ones). 0 if none was written."""
    width = 1 + len(GRAINS_AT_REST_COLUMNS)
    return sum(len(_read_table(path, width)) for _, path in grains_at_rest_segments(case))


def grains_at_rest_segments(case: Path) -> list[tuple[float, Path]]:
    """Every table grainsAtRest wrote, as (start time, file), in the order they were written.

    A run started again from the same time (one killed before its first write, then rerun from 0)
    writes into the same folder: OpenFOAM keeps the earlier ``grainsAtRest.dat`` and names the new
    table ``grainsAtRest_<start>.dat``. The later of two tables of one start is the one that counts.
    """
    folder = Path(case) / "postProcessing" / GRAINS_AT_REST
    found = []
    for entry in folder.iterdir() if folder.is_dir() else ():
        if (start := time_value(entry.name)) is None or not entry.is_dir():
            continue
        for table in entry.glob(f"{GRAINS_AT_REST}*.dat"):
            found.append((start, table.stat().st_mtime_ns, table.name != f"{GRAINS_AT_REST}.dat", table))
    return [(start, table) for start, *_, table in sorted(found, key=lambda item: item[:3])]


def _read_table(path: Path, width: int) -> np.ndarray:
    """A function object's table; a last line cut short by a kill is dropped."""
    rows = []
    for line in path.read_text(errors="replace").splitlines():
        if line.startswith("#") or not line.strip():
            continue
        cells = line.split()
        try:
            values = [float(c) for c in cells]
        except ValueError:
            values = []
        if len(values) == width:
            rows.append(values)
    return np.array(rows, dtype=float).reshape(-1, width)
