"""Values that follow from a scene alone and that both its validation and ``resolve`` need: the rest
thresholds with their "auto" rules, and the first time step. One place, so that a rule checked at
validation is the rule the case is built with."""

from __future__ import annotations

from .geometry import Mesh, time_scale, velocity_scale
from .schema import AUTO, Scene

# The first step: the grains start at rest, where the law's viscosity may sit at its cap before
# the Courant numbers know of any flow. A first viscous number nu_max dt/dx^2 of 1700 (mu(I) with
# a 100 m^2/s cap at 2.5 mm) diverged within 3 steps; 80 is the old, measured-stable limit, and
# interFoam grows the step from there by at most 20 % per step.
FIRST_STEP_VISCOUS_NUMBER = 80.0


def _pick(value: float | str, auto: float) -> float:
    return auto if value == AUTO else float(value)


def rest_speed(scene: Scene) -> float:
    """[m/s] rest.speed: "auto" is 5 % of sqrt(g H)."""
    return _pick(scene.rest.speed, 0.05 * velocity_scale(scene.pile))


def rest_duration(scene: Scene) -> float:
    """[s] rest.duration: "auto" is 0.5 sqrt(H/g)."""
    return _pick(scene.rest.duration, 0.5 * time_scale(scene.pile))


def rest_check_from(scene: Scene) -> float:
    """[s] rest.check_from: "auto" is 2 sqrt(H/g)."""
    return _pick(scene.rest.check_from, 2.0 * time_scale(scene.pile))


def runout_threshold(scene: Scene) -> float:
    """[m] post.runout_threshold: "auto" is 1 % of H."""
    return _pick(scene.post.runout_threshold, 0.01 * scene.pile.height)


def first_time_step(scene: Scene, mesh: Mesh) -> float:
    """[s] A first step well inside the Courant limit and the viscous one (the adaptive step takes
    over at once), to the 3 digits the solver is given (case.json records what it gets)."""
    spacing = mesh.smallest_spacing
    step = min(0.05 * spacing / velocity_scale(scene.pile),
               FIRST_STEP_VISCOUS_NUMBER * spacing**2 / scene.rheology.viscosity_cap)
    return float(f"{step:.3g}")
