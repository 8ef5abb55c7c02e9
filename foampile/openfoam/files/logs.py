"""What the solver leaves besides fields: the log lines foampile reads, and the ``grainsAtRest``
function object's table across restart segments.

PyFoam's log analysers need custom line analysers for all but two of the lines needed here and
file a step's Courant number one step late, so the few patterns are matched here directly.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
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
    "rest_since": re.compile(rf"^{GRAINS_AT_REST} \S+: grains at rest since t = (\S+) s"),
    GRAINS_AT_REST: re.compile(
        rf"^{GRAINS_AT_REST} \S+: " + " ".join(f"{column} (\\S+)" for column, _ in GRAINS_AT_REST_COLUMNS)
    ),
}


@dataclass(frozen=True)
class LogLine:
    """One line of interFoam's output that foampile reads: its kind and its numbers (or the name of
    the dictionary it re-read)."""

    kind: str  # time, courant, delta_t, rest_since, grainsAtRest or re_read
    values: tuple[float, ...] = ()
    name: str = ""


def parse_log_line(line: str) -> LogLine | None:
    for kind, pattern in _LOG_PATTERNS.items():
        if m := pattern.match(line):
            return LogLine(kind, tuple(float(g) for g in m.groups()))
    if m := _RE_READ.search(line):  # after the name of the function that printed it
        return LogLine("re_read", name=m.group(1))
    return None


def solver_iterations(log: Path) -> dict[str, float]:
    """Mean linear-solver iterations per solve of each field, from a solver log."""
    pattern = re.compile(r"Solving for (\S+), Initial residual = \S+, Final residual = \S+, No Iterations (\d+)")
    counts: dict[str, list[int]] = {}
    for line in Path(log).read_text(errors="replace").splitlines():
        if m := pattern.search(line):
            counts.setdefault(m.group(1), []).append(int(m.group(2)))
    return {field: sum(n) / len(n) for field, n in counts.items()}


def read_grains_at_rest(case: Path) -> dict[str, np.ndarray]:
    """The grainsAtRest record of every time step, {"time_s": ..., "kinetic_energy_J_per_m": ...}.

    A run continued from a later time T writes a new segment, ``postProcessing/grainsAtRest/T/``;
    the segments are read in order, and what an earlier segment recorded after T (steps of an
    interrupted run that were computed again) gives way to the later one. Empty if none was written.
    """
    folder = Path(case) / "postProcessing" / GRAINS_AT_REST
    segments = sorted(
        ((value, entry) for entry in (folder.iterdir() if folder.is_dir() else ())
         if (value := time_value(entry.name)) is not None and (entry / f"{GRAINS_AT_REST}.dat").is_file()),
        key=lambda item: item[0],
    )
    width = 1 + len(GRAINS_AT_REST_COLUMNS)
    tables = []
    for k, (start, entry) in enumerate(segments):
        data = _read_table(entry / f"{GRAINS_AT_REST}.dat", width)
        if k + 1 < len(segments):
            data = data[data[:, 0] <= segments[k + 1][0] * (1 + 1e-12)]
        tables.append(data)
    data = np.concatenate(tables) if tables else np.zeros((0, width))
    names = ["time_s", *(name for _, name in GRAINS_AT_REST_COLUMNS)]
    return {name: data[:, i] for i, name in enumerate(names)} if len(data) else {}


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
