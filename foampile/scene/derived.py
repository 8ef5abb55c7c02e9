"""Values that follow from a scene alone and that both its validation and ``resolve`` need: the rest
thresholds with their "auto" rules, and the first time step. One place, so that a rule checked at
validation is the rule the case is built with."""

from __future__ import annotations

from .geometry import Mesh, time_scale, velocity_scale
from .schema import AUTO, Scene

# The first step with stock interFoam: the grains start at rest, where the law's viscosity may sit
# at its cap before the Courant numbers know of any flow. A first viscous number nu_max dt/dx^2 of
# 1700 (mu(I) with a 100 m^2/s cap at 2.5 mm) diverged within 3 steps; 80 is the old,
# measured-stable limit, and interFoam grows the step from there by at most 20 % per step.
FIRST_STEP_VISCOUS_NUMBER = 80.0


def _pick(value: float | str, auto: float) -> float:
    return auto if value == AUTO else float(value)


# The grains' kinematic viscosity cap of "auto" (docs/model.md, "At rest"): under a regularisation
# whose viscosity at rest is the cap's, a deposit at rest creeps at about g h^2 / nu_max, 1e-5 m/s
# for a 10 cm heap at 1000 m^2/s: it stops. The paper's regularisation bounds the viscosity at rest
# itself (alpha + p sin(phi) / (2 sqrt(beta)), about 1 m^2/s at the base of its Case I), and its cap
# stays what the paper's cases were run with. So does stock interFoam's, the reference: its PISO
# loop needs correctors in proportion to the viscous number, and at 1000 m^2/s it diverged (Case I,
# 5 mm, its automatic correctors, t = 0.44 s).
STOPPING_VISCOSITY_CAP = 1000.0  # [m^2/s]
PAPER_VISCOSITY_CAP = 2.0  # [m^2/s]
# rest.speed "auto", as a fraction of sqrt(g H): where the law stops, 1 %, which the collapse passes
# on its way to rest (the peak speed falls below 1e-3 sqrt(g H) within a second, and the deposit
# moves by under 1 % after it); under the paper's regularisation, which creeps at 2-3 % of sqrt(g H),
# 5 %: the end of the collapse, not rest (docs/model.md).
REST_SPEED_FRACTION = {"paper": 0.05}
STOPPING_REST_SPEED_FRACTION = 0.01


def viscosity_cap(scene: Scene) -> float:
    """[m^2/s] rheology.viscosity_cap: "auto" is 1000, or 2 under the paper's regularisation or with
    stock interFoam."""
    stiff = scene.rheology.regularisation != "paper" and scene.numerics.solver == "granularInterFoam"
    auto = STOPPING_VISCOSITY_CAP if stiff else PAPER_VISCOSITY_CAP
    return _pick(scene.rheology.viscosity_cap, auto)


# mu(I)'s interface: a cell the interface crosses carries the grains' whole stress down to a grain
# fraction of 0.1. With interFoam's mixing a film of grains thinner than a cell slides on a fraction
# of its friction: on OpenFOAM-muI's scene 1.3 % of the grains ran on more than 2 cm beyond the
# runout, to the far wall at a smaller step; with the whole stress 0.2-0.3 %. Down to 0.01 the
# lightest cells get a hundred times the cap for their mass, and Case I's mu(I) runout moved 1.6 %
# on halving the step (0.3 % at 0.1). docs/model.md, "The interface, and the thin tail". The shipped
# law leaves no such tail and keeps the mixture; on a slope its bulk was measured at 0.01.
MU_I_INTERFACE_STRESS = "bulk"
MU_I_INTERFACE_ALPHA_MIN = 0.1
INTERFACE_ALPHA_MIN = 0.01


def interface_stress(scene: Scene) -> str:
    """rheology.interface_stress: "auto" is bulk for mu(I), mixture for the shipped law."""
    if scene.rheology.interface_stress != AUTO:
        return scene.rheology.interface_stress
    return MU_I_INTERFACE_STRESS if scene.rheology.model == "muI" else "mixture"


def interface_alpha_min(scene: Scene) -> float:
    """rheology.interface_alpha_min: "auto" is 0.1 for mu(I), 0.01 for the shipped law."""
    auto = MU_I_INTERFACE_ALPHA_MIN if scene.rheology.model == "muI" else INTERFACE_ALPHA_MIN
    return _pick(scene.rheology.interface_alpha_min, auto)


def rest_speed(scene: Scene) -> float:
    """[m/s] rest.speed: "auto" is 1 % of sqrt(g H), or 5 % under the paper's regularisation."""
    fraction = REST_SPEED_FRACTION.get(scene.rheology.regularisation, STOPPING_REST_SPEED_FRACTION)
    return _pick(scene.rest.speed, fraction * velocity_scale(scene.pile))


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
    """[s] A first step well inside the Courant limit (the adaptive step takes over at once), and for
    stock interFoam inside the viscous one too, to the 3 digits the solver is given (case.json records
    what it gets). granularInterFoam's coupling takes the grains at their cap from the first step (a
    first viscous number of 12,500 on Case I at a cap of 1000 m^2/s, measured), and a viscous first
    step there would cost the 30-60 steps of growing out of it."""
    spacing = mesh.smallest_spacing
    step = 0.05 * spacing / velocity_scale(scene.pile)
    if scene.numerics.solver != "granularInterFoam":
        step = min(step, FIRST_STEP_VISCOUS_NUMBER * spacing**2 / viscosity_cap(scene))
    return float(f"{step:.3g}")
