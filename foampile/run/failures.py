"""How a run can fail, recognised while it runs, so that it is stopped early and the failure is named.

Each class is decided from what interFoam and the grainsAtRest function object print at every
time step (``progress.Progress``), against the thresholds fixed at setup
(``scene.FailureLimits``, recorded in the case):

- ``diverged``: a NaN or infinity, a Courant number ten times its limit, grains faster than ten
  times the free-fall speed from the top of the box, a time step collapsed below 1e-4 of its
  cap (interFoam shrinks the step without bound as a solution blows up), or a grain fraction
  outside [0, 1] (lost boundedness: what post would refuse);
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

from ..scene import FailureLimits
from .progress import Progress
from .status import Status

_WARM_UP_STEPS = 20  # the first steps start from a deliberately small time step


@dataclass(frozen=True)
class Failure:
    kind: Status
    reason: str


def check_step(progress: Progress, limits: FailureLimits, initial_volume: float) -> Failure | None:
    """The failure this time step shows, if any."""
    values = (progress.courant, progress.delta_t, progress.kinetic_energy, progress.peak_speed, progress.grain_volume)
    if not all(math.isfinite(v) for v in values):
        return Failure(Status.DIVERGED, f"a NaN or infinity in the solution at t = {progress.time:g} s")
    if progress.courant > limits.max_courant:
        return Failure(
            Status.DIVERGED,
            f"Courant number {progress.courant:.3g} > {limits.max_courant:g} at t = {progress.time:g} s",
        )
    if progress.peak_speed > limits.max_speed:
        return Failure(
            Status.DIVERGED,
            f"grain speed {progress.peak_speed:.3g} m/s > {limits.max_speed:.3g} m/s at t = {progress.time:g} s",
        )
    if progress.steps > _WARM_UP_STEPS and 0 < progress.delta_t < limits.min_time_step:
        return Failure(
            Status.DIVERGED,
            f"time step collapsed to {progress.delta_t:.3g} s (< {limits.min_time_step:.3g} s)"
            f" at t = {progress.time:g} s",
        )
    drift = progress.grain_volume / initial_volume - 1.0
    if progress.grain_volume > 0 and abs(drift) > limits.volume_tolerance:
        return Failure(
            Status.VOLUME_DRIFT,
            f"grain volume changed by {100 * drift:+.2f} % (> {100 * limits.volume_tolerance:g} %)"
            f" at t = {progress.time:g} s",
        )
    if limits.far_wall_front is not None and progress.front >= limits.far_wall_front:
        return Failure(
            Status.FAR_WALL,
            f"grains reached the far wall (x = {progress.front:.3g} m) at t = {progress.time:g} s:"
            " make the domain longer (domain.length or domain.runout_margin)",
        )
    if progress.alpha_min < -limits.alpha_tolerance or progress.alpha_max > 1 + limits.alpha_tolerance:
        return Failure(
            Status.DIVERGED,
            f"the grain fraction spans {progress.alpha_min:.4g} to {progress.alpha_max:.4g} at t = {progress.time:g} s,"
            f" outside [0, 1] by more than {limits.alpha_tolerance:g}: the run lost boundedness (a Courant number too"
            " large for its step, too few pressure correctors, a loose momentum solve (numerics.velocity_tolerance)"
            " or last pressure solve (numerics.final_pressure_tolerance):"
            ' docs/model.md, "The grain fraction\'s bound")',
        )
    return None


# Measured on slopes of 16 deg and more (docs/model.md, "Stiff grains"): with the mixture's interface
# stress the free surface's cells slide on at a few cm/s, and the run never rests; bulk's rest.
SLOPE_MIXTURE_ADVICE = (
    "; on a slope the free surface's cells slide on with rheology.interface_stress = mixture: try"
    ' --set rheology.interface_stress=bulk (docs/model.md, "Stiff grains")'
)


def creeping(
    progress: Progress,
    end_time: float,
    rest_speed: float,
    rest_duration: float,
    check_from: float,
    *,
    sloped_mixture: bool = False,
) -> Failure:
    """Not at rest by the end-time cap, and why, as the run shows it (``sloped_mixture``: the floor
    slopes and the interface stress is the mixture's)."""
    where = f"not at rest by the end-time cap t = {end_time:g} s"
    if progress.steps == 0:
        why = "the solver took no time step"
    elif progress.time < check_from:
        why = (
            f"the run ended at t = {progress.time:g} s, before rest.check_from = {check_from:.3g} s, from"
            " when the rest is checked (raise numerics.end_time)"
        )
    elif progress.peak_speed < rest_speed:
        why = (
            f"the peak grain speed, {progress.peak_speed:.3g} m/s, was below rest.speed = {rest_speed:.3g} m/s"
            f" at the end, but not yet for rest.duration = {rest_duration:.3g} s (raise numerics.end_time)"
        )
    else:
        why = (
            f"peak grain speed {progress.peak_speed:.3g} m/s > rest.speed = {rest_speed:.3g} m/s"
            " (raise numerics.end_time, or see docs/model.md on creep)"
        ) + (SLOPE_MIXTURE_ADVICE if sloped_mixture else "")
    return Failure(Status.CREEPING, f"{where}: {why}")
