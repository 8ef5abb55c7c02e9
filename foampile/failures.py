"""How a run can fail, recognised while it runs, so that it is stopped early and the failure is named.

Each class is decided from what interFoam and the grainsAtRest function object print at every
time step (see ``runner.Progress``):

- ``diverged``: a NaN or infinity, a Courant number ten times its limit, grains faster than ten
  times the free-fall speed from the top of the box, or a time step collapsed below 1e-4 of its
  cap (interFoam shrinks the step without bound as a solution blows up);
- ``volume_drift``: the grain volume has left the initial L x H by more than
  ``numerics.volume_tolerance`` (VOF conserves it to round-off when all is well);
- ``far_wall``: the bulk of the grains (alpha > 0.5) has reached the far wall, so the domain was too
  short for the runout and the deposit would be wrong;
- ``creeping``: the run reached the end-time cap without coming to rest (decided at the end);
- ``crashed``: the solver exited with an error of its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .config import GRAVITY, Scene
from .domain import mesh_for, resolve

if TYPE_CHECKING:
    from .runner import Progress

OK = "at_rest"
DIVERGED = "diverged"
VOLUME_DRIFT = "volume_drift"
FAR_WALL = "far_wall"
CREEPING = "creeping"
CRASHED = "crashed"
FAILURE_CLASSES = (DIVERGED, VOLUME_DRIFT, FAR_WALL, CREEPING, CRASHED)

_WARM_UP_STEPS = 20  # the first steps start from a deliberately small time step


@dataclass(frozen=True)
class Failure:
    kind: str
    reason: str


@dataclass(frozen=True)
class Limits:
    """The thresholds of the classes above, for one scene."""

    max_courant: float
    max_speed: float
    min_time_step: float
    initial_volume: float
    volume_tolerance: float
    far_wall_front: float

    @classmethod
    def for_scene(cls, scene: Scene) -> "Limits":
        mesh = mesh_for(scene)
        return cls(
            max_courant=10.0 * max(scene.numerics.max_courant, scene.numerics.max_alpha_courant),
            max_speed=10.0 * math.sqrt(2.0 * GRAVITY * mesh.height),
            min_time_step=1e-4 * resolve(scene).max_time_step,
            initial_volume=scene.pile.length * scene.pile.height,
            volume_tolerance=scene.numerics.volume_tolerance,
            # grainsAtRest reports cell centres: the last column's centre is half a cell from the wall.
            # A layer that fills the channel touches the far wall from the start, and that is no failure.
            far_wall_front=mesh.length - mesh.dx if scene.pile.length < mesh.length - mesh.dx else math.inf,
        )


def check_step(progress: "Progress", limits: Limits) -> Failure | None:
    """The failure this time step shows, if any."""
    values = (progress.courant, progress.delta_t, progress.kinetic_energy, progress.peak_speed, progress.grain_volume)
    if not all(math.isfinite(v) for v in values):
        return Failure(DIVERGED, f"a NaN or infinity in the solution at t = {progress.time:g} s")
    if progress.courant > limits.max_courant:
        return Failure(DIVERGED, f"Courant number {progress.courant:.3g} > {limits.max_courant:g} at t = {progress.time:g} s")
    if progress.peak_speed > limits.max_speed:
        return Failure(
            DIVERGED, f"grain speed {progress.peak_speed:.3g} m/s > {limits.max_speed:.3g} m/s at t = {progress.time:g} s"
        )
    if progress.steps > _WARM_UP_STEPS and 0 < progress.delta_t < limits.min_time_step:
        return Failure(
            DIVERGED, f"time step collapsed to {progress.delta_t:.3g} s (< {limits.min_time_step:.3g} s) at t = {progress.time:g} s"
        )
    drift = progress.grain_volume / limits.initial_volume - 1.0
    if progress.grain_volume > 0 and abs(drift) > limits.volume_tolerance:
        return Failure(
            VOLUME_DRIFT,
            f"grain volume changed by {100 * drift:+.2f} % (> {100 * limits.volume_tolerance:g} %) at t = {progress.time:g} s",
        )
    if progress.front >= limits.far_wall_front:
        return Failure(
            FAR_WALL,
            f"grains reached the far wall (x = {progress.front:.3g} m) at t = {progress.time:g} s:"
            " make the domain longer (domain.length or domain.runout_margin)",
        )
    return None


def creeping(end_time: float, final_peak_speed: float, rest_speed: float) -> Failure:
    return Failure(
        CREEPING,
        f"not at rest by the end-time cap t = {end_time:g} s: peak grain speed {final_peak_speed:.3g} m/s"
        f" > rest.speed = {rest_speed:.3g} m/s (raise numerics.end_time, or see docs/model.md on creep)",
    )
