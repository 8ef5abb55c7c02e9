"""The summary of a run, ``post/summary.json``: the numbers a report, a sweep or a study reads."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import write_json
from ..errors import FoampileError
from ..run import RunRecord, Status
from ..run.progress import time_to_rest
from ..scene import Pile, ResolvedScene, scene_to_dict, time_scale
from .bed import bed_profile
from .deposit import height_ratio, normalised_runout, runout, tail_fraction
from .profiles import Profiles
from .steady_layer import LayerProfile

POST_DIR = "post"
SUMMARY_FILE = "summary.json"


@dataclass(frozen=True)
class Summary:
    """A run's deposit and how it got there. Lengths in metres, times in seconds."""

    runout_m: float  # farthest x where the deposit is thicker than runout_threshold_m
    final_height_m: float  # largest h of the last profile
    back_wall_height_m: float
    t_final_s: float
    at_rest: bool  # the grainsAtRest record's last word
    # The end of the collapse: from this time on the peak grain speed stayed below
    # rest_speed_m_per_s (the run itself stopped rest.duration later, at t_final_s).
    time_to_rest_s: float | None
    grain_volume_error: float  # relative to L x H (pi L^2 H for an axisymmetric column)
    runout_threshold_m: float
    rest_speed_m_per_s: float
    final_peak_speed_m_per_s: float | None
    far_wall_reached: bool
    cells: int
    cell_size_m: tuple[float, float]
    domain_m: tuple[float, float]
    wall_time_s: float | None
    time_steps: int | None
    openfoam_version: str | None
    status: Status | None
    scene: dict[str, Any]
    # Across a resolved slot (None for the other kinds): the largest difference in the final
    # deposit's thickness between the layers of cells across the width, and the spread of the
    # runouts those layers give. Defaults, so that a summary written before they existed reads.
    width_spread_m: float | None = None
    runout_spread_m: float | None = None
    cpu_time_s: float | None = None  # the solver's own, summed over the run's segments
    # Every step computed, summed over the run's segments (time_steps is the solution's: a resumed
    # run computes again the steps after its last write).
    steps_computed: int | None = None
    # An erodible bed (bed.thickness > 0; results.bed): runout and final height are then measured
    # above its initial surface, and eroded_depth_m is how deep the flow dug into it.
    bed_thickness_m: float | None = None
    eroded_depth_m: float | None = None
    # A periodic layer (the bagnold preset; results.steady_layer): the relative L2 error of its u(z)
    # against Bagnold's exact profile, and its surface speed.
    bagnold_error: float | None = None
    surface_speed_m_per_s: float | None = None
    # The share of the grains beyond the runout, in a film thinner than the threshold (None: a periodic
    # layer, a deposit over an erodible bed, or a summary written before it existed).
    tail_fraction: float | None = None

    @property
    def layer_said(self) -> str | None:
        """A periodic layer as every line reporting it says it (None for a deposit): it fills its
        channel, so its answer is its surface speed and its error against Bagnold's profile."""
        if self.surface_speed_m_per_s is None:
            return None
        error = "" if self.bagnold_error is None else f", Bagnold error {100 * self.bagnold_error:.2f} %"
        return f"a periodic layer, surface speed {self.surface_speed_m_per_s:.4g} m/s{error}"

    @property
    def far_wall_note(self) -> str:
        """What every line reporting the deposit adds when it lies against the far wall: the runout
        is then the box's length, not the deposit's (make the domain longer)."""
        return (
            " (the deposit reaches the far wall: the runout is at least this; make the domain longer)"
            if self.far_wall_reached
            else ""
        )

    @property
    def ending(self) -> str:
        """How the run ended, in words: at rest, or stopped at the end time it was to run to (a run to a
        chosen time, numerics.stop_at = end_time), at rest by then or not."""
        rest = "at rest" if self.at_rest else "not at rest"
        if self.status == Status.AT_END_TIME:
            return f"stopped at the end time it was to run to (numerics.stop_at = end_time), {rest}"
        return "at rest" if self.at_rest else "NOT at rest"

    @property
    def kind(self) -> str:
        """The scene's geometry.kind (plane for a summary of a case from before the kinds)."""
        return str(self.scene.get("geometry", {}).get("kind", "plane"))

    @property
    def pile_length(self) -> float:
        return float(self.scene["pile"]["length"])

    @property
    def pile_height(self) -> float:
        return float(self.scene["pile"]["height"])

    @property
    def aspect_ratio(self) -> float:
        return self.pile_height / self.pile_length

    @property
    def normalised_runout(self) -> float:
        """(l_inf - L)/L."""
        return normalised_runout(self.runout_m, self.pile_length)

    @property
    def height_ratio(self) -> float:
        """H/h_inf."""
        return height_ratio(self.final_height_m, self.pile_height)

    @property
    def normalised_rest_time(self) -> float | None:
        """t_rest / sqrt(H/g)."""
        return (
            None
            if self.time_to_rest_s is None
            else self.time_to_rest_s / time_scale(Pile(self.pile_length, self.pile_height))
        )

    def to_json(self) -> dict[str, Any]:
        data = dataclasses.asdict(self)
        data["cell_size_m"], data["domain_m"] = list(self.cell_size_m), list(self.domain_m)
        return data

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Summary:
        if not isinstance(data, dict) or not isinstance(data.get("scene"), dict):
            raise TypeError("not a summary")
        for key in ("runout_m", "final_height_m", "t_final_s", "grain_volume_error"):
            if isinstance(data.get(key), bool) or not isinstance(data.get(key), (int, float)):
                raise TypeError(f"{key} is not a number")
        names = {f.name for f in dataclasses.fields(cls)}
        values = {k: v for k, v in data.items() if k in names}
        values["cell_size_m"] = tuple(values.get("cell_size_m", ()))
        values["domain_m"] = tuple(values.get("domain_m", ()))
        values["status"] = Status(values["status"]) if values.get("status") else None
        return cls(**values)


def summarise(
    resolved: ResolvedScene,
    profiles: Profiles,
    history: dict[str, np.ndarray],
    record: RunRecord | None,
    *,
    eroded_depth: float | None = None,
    layer: LayerProfile | None = None,
) -> Summary:
    mesh, bed = resolved.mesh, resolved.scene.bed.thickness
    # Above the bed's initial surface (none under the pile, nor without a bed).
    final = profiles.heights[-1] - bed_profile(profiles.x, resolved.scene.pile.length, bed)
    across = profiles.across[-1]
    if len(across) > 1:
        width_spread = float((across.max(axis=0) - across.min(axis=0)).max())
        runouts = [runout(profiles.x, h, resolved.runout_threshold) for h in across]
        runout_spread: float | None = max(runouts) - min(runouts)
    else:
        width_spread, runout_spread = None, None
    runout_m = runout(profiles.x, final, resolved.runout_threshold)
    return Summary(
        runout_m=runout_m,
        final_height_m=float(final.max()),
        back_wall_height_m=float(profiles.heights[-1, 0]),
        t_final_s=float(profiles.times[-1]),
        at_rest=bool(history and history["at_rest"][-1] > 0),
        time_to_rest_s=time_to_rest(history, resolved.rest_speed, resolved.rest_check_from),
        grain_volume_error=float(profiles.grain_volumes[-1] / resolved.grain_volume - 1.0),
        runout_threshold_m=resolved.runout_threshold,
        rest_speed_m_per_s=resolved.rest_speed,
        final_peak_speed_m_per_s=float(history["peak_speed_m_per_s"][-1]) if history else None,
        far_wall_reached=bool(final[-1] >= resolved.runout_threshold),
        cells=mesh.cells,
        cell_size_m=(mesh.dx, mesh.dy),
        domain_m=(mesh.length, mesh.height),
        wall_time_s=record.wall_time_s if record else None,
        time_steps=record.steps if record else None,
        openfoam_version=record.openfoam_version if record else None,
        status=record.status if record else None,
        scene=scene_to_dict(resolved.scene),
        width_spread_m=width_spread,
        runout_spread_m=runout_spread,
        cpu_time_s=record.cpu_time_s if record else None,
        steps_computed=record.steps_computed if record else None,
        bed_thickness_m=bed if bed > 0 else None,
        eroded_depth_m=eroded_depth if bed > 0 else None,
        bagnold_error=layer.error if layer else None,
        surface_speed_m_per_s=float(layer.u[-1]) if layer else None,
        # Not over an erodible bed: beyond the runout its "deposit" is the bed's erosion and fill.
        tail_fraction=None if layer or bed > 0 else tail_fraction(profiles.x, final, runout_m, mesh),
    )


def summary_path(case_dir: Path) -> Path:
    return Path(case_dir) / POST_DIR / SUMMARY_FILE


def read_summary(case_dir: Path) -> Summary | None:
    """The case's summary, or None if it was not post-processed; a folder that is not there is an error
    (no summary is not the answer for a case that does not exist)."""
    if not Path(case_dir).is_dir():
        raise FoampileError(f"{case_dir} does not exist (or is not a folder): give a case folder")
    path = summary_path(case_dir)
    if not path.is_file():
        return None
    try:
        return Summary.from_json(json.loads(path.read_text()))
    except (UnicodeDecodeError, TypeError, ValueError, AttributeError, KeyError) as error:
        raise FoampileError(f"{path} is damaged ({type(error).__name__}): run `foampile post` again") from None


def write_summary(case_dir: Path, summary: Summary) -> None:
    write_json(summary_path(case_dir), summary.to_json())
