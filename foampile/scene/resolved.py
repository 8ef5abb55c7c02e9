"""The resolved scene: a scene with its mesh and every "auto" value and threshold made concrete.

``resolve(scene)`` runs once, at setup; the case records the result (``case.json``, through its
JSON form here) and every later stage (run, post, sweep, study, report) reads it back from the
case instead of deriving it again. So a case post-processed by a later version of foampile is
measured with the thresholds it was run with.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import dataclass
from typing import Any, Mapping

from .._version import __version__
from ..errors import ConfigError
from .derived import (
    first_time_step,
    interface_alpha_min,
    interface_stress,
    rest_check_from,
    rest_duration,
    rest_speed,
    runout_threshold,
    viscosity_cap,
)
from .geometry import Mesh, estimate_runout, initial_volume, mesh_for, resolved_slot, time_scale, velocity_scale
from .schema import AUTO, GRANULAR, GRAVITY, Numerics, Scene
from .validation import finite_number, scene_from_dict, scene_to_dict

# A cell belongs to the bulk of the grains when its grain fraction exceeds this: the rest
# detector, the front, the free surface and the dead zone all use it.
BULK_ALPHA = 0.5
# How far the grain fraction may leave [0, 1]: MULES keeps it within a few 1e-6 (measured on Case I
# and II: -8e-8 to 1 + 2.3e-6), 1 + 6.2e-4 on Case I at 1.25 mm, where the last pressure solve's
# tolerance sets it (docs/model.md, "The grain fraction's bound"); beyond this the run has lost
# boundedness, which the run stops on (at the step) and post refuses (in a written field).
ALPHA_TOLERANCE = 1e-3

# The grains are so viscous that at Courant-limited steps their viscous number nu dt / dx^2 is in
# the hundreds. Each of interFoam's PISO correctors is then one Jacobi sweep of the viscous
# operator: with too few the pressure-velocity coupling is not converged at the end of a step, the
# pressure overshoots and the deposit jitters from step to step (docs/model.md). Once converged,
# more correctors change nothing; the number needed grows like 1/dx (measured on Case I and II:
# 4-5 at 5 mm, 8-10 at 2.5 mm, 10-12 at 2 mm; docs/speed-accuracy.md).
PRESSURE_CORRECTOR_LENGTH = 0.025  # [m]: correctors = this / cell size
MIN_PRESSURE_CORRECTORS = 5
# granularInterFoam's correctors each solve the momentum equation and one pressure equation built
# for a stiff phase; each cuts the pressure residual about threefold whatever the viscous number,
# and with the pressure extrapolated in time two leave the deposit within 0.5 % of the converged
# loop (docs/model.md, "The pressure-velocity coupling").
GRANULAR_PRESSURE_CORRECTORS = 2
# Two hold up to the default cap at Courant numbers up to the default. Above either, two lost the
# grain fraction's bounds or crashed on the stability maps (the shipped law at a cap of 10^4 m^2/s on
# Case I at 2.5 mm, Courant 0.5: 1.001 at t = 0.385 s; mu(I) at Courant 1: a floating-point exception
# at a cap of 2, unbounded at 100-1000 on 3.3 mm) and four rest (docs/speed-accuracy.md, "The shipped
# law's cap"). Correctors come in even counts (odd ones diverge).
TWO_CORRECTORS_CAP = 1000.0  # [m^2/s]
TWO_CORRECTORS_COURANT = 0.5
STIFF_PRESSURE_CORRECTORS = 4
# The Courant numbers each solver is run at by default (docs/speed-accuracy.md): interFoam's at
# 0.25, where halving it changes the deposit by under 1 % and its converged loop does not flicker;
# granularInterFoam's over the grains only (the air squirting ahead of the front does not set the
# step), at 0.5.
DEFAULT_COURANT = {"interFoam": 0.25, "granularInterFoam": 0.5}
# mu(I) with granularInterFoam: the law's viscosity follows the strain rate and the pressure of the
# step before, a first-order error in time where the collapse accelerates. At 0.5 halving the step
# moved Case I's runout by -1.2 % (5 mm); at 0.25 the peer scene's height by +1.21 % (5 mm, its own
# mesh); at 0.177 (0.25 / sqrt 2) halving moves every deposit measured by under 1 % (the peer scene
# +0.90 % / +0.88 %; 0.2 missed by 0.01 points), for 1.3x the steps of 0.25 (docs/model.md, "The
# time step and the law").
MU_I_COURANT = 0.177
DEFAULT_PRESSURE_SOLVER = {"interFoam": "PCG", "granularInterFoam": "GAMG"}
# One MULES correction with granularInterFoam: with the step set over the grains a second changed
# the deposit by 0.1 % and cost a third of the phase fraction's time (docs/speed-accuracy.md).
# interFoam's as it was measured.
DEFAULT_ALPHA_CORRECTORS = {"interFoam": 2, "granularInterFoam": 1}
# Each of granularInterFoam's correctors starts its momentum solve from the last one's velocity:
# two orders of magnitude are enough in each (the deposit is that of relTol 0 to 0.01 %). Looser
# in the first corrector alone (0.1) diverged on Case I at 2.5 mm; looser in the last (0.05, 0.1)
# saved 14-20 % of Case I's CPU but nothing on Case II, whose height it moved by 0.6-1.2 %; 0.1 in
# both saved 19-30 % but moved Case II's height by -1.5 % (docs/speed-accuracy.md, "Inside a step").
DEFAULT_VELOCITY_TOLERANCE = {"interFoam": 0.0, "granularInterFoam": 0.01}
DEFAULT_FINAL_VELOCITY_TOLERANCE = {"interFoam": 0.0, "granularInterFoam": 0.01}
# PBiCGStab's preconditioner for the momentum equation: DILU, whose iterations double per halving
# of the cells with the viscous number nu dt/dx^2 (Case I, shipped law: 14 / 27 / 47 / 99 a step
# at 10 / 5 / 2.5 / 1.25 mm). GAMG (one V-cycle per application) keeps them near flat (8.3 / 11.1 /
# 13.7 / 18.5, the last with the pressure tolerance below), but an iteration costs some four DILU
# ones: the same CPU per step at 5 and 2.5 mm, 1.35x on Case II at 2.5 mm, 0.87x on Case I at
# 1.25 mm: it pays on the finest mesh measured only (docs/speed-accuracy.md, "Inside a step").
DEFAULT_VELOCITY_PRECONDITIONER = "DILU"  # both solvers
# The last pressure solve's absolute tolerance, by the momentum solve's preconditioner: the flux it
# leaves diverges by about its tolerance, which takes the grain fraction above 1 where the flux
# converges on full cells (docs/model.md, "The grain fraction's bound"). 1e-7 holds from 10 to
# 1.25 mm with DILU (Case I: 1 + 6.2e-4 at 1.25 mm; 1 + 1.0e-4 at 1 mm, run to t = 0.15 s only);
# GAMG's answers took 1.25 mm to 1 + 1e-3 there, 1e-8 to 1 + 9e-5 for 4 more pressure iterations
# in the last solve (3 % of the CPU at 2.5 mm).
# Measured with granularInterFoam; interFoam with GAMG for its momentum solve takes the same, unmeasured.
# ("none": smoothSolver, which takes no preconditioner.)
FINAL_PRESSURE_TOLERANCE_BY_PRECONDITIONER = {"DILU": 1e-7, "GAMG": 1e-8, "none": 1e-7}
# With numerics.max_step_overshoot the last solve starts ten times looser than that and
# granularInterFoam tightens it in the steps whose flux would take the grain fraction above 1 by
# more than the bound (docs/model.md, "The grain fraction's bound"; measured from DILU's 1e-6).
OVERSHOOT_CONTROL_LOOSENING = 10.0
# The Courant numbers set the step. Once the grains are slow (the end of the collapse, a pile at
# rest) they would let it grow without bound, and the viscous number with it, beyond what the
# pressure correctors converge; so the step is also kept to the Courant number's at half the
# collapse's velocity scale sqrt(g H). Like the correctors this bound goes with dx, so the viscous
# number per corrector stays about the same on every mesh (measured: a layer at rest then stays
# hydrostatic to 1.5 % and still to 1e-4 m/s; at the full sqrt(g H), 0.9 % at 10 % more steps).
SLOW_SPEED_FRACTION = 0.5

# The bulk's front in one of the last columns of cells before the far wall: the run counts as stopped
# by it (the front's centre is compared with the face this many cells from the wall).
FAR_WALL_CELLS = 3.0

# What case.json's layout is; a case written in another layout is refused with a clear line.
CASE_FORMAT = 1


@dataclass(frozen=True)
class FailureLimits:
    """The thresholds a run is stopped on (``foampile.run.failures``), fixed at setup."""

    max_courant: float  # diverged above this Courant number
    max_speed: float  # [m/s] diverged: grains faster than this
    min_time_step: float  # [s] diverged: the adaptive step collapsed below this
    volume_tolerance: float  # volume_drift beyond this fraction of the initial volume
    far_wall_front: float | None  # [m] far_wall: the bulk's front reached this x (None: a layer, never)
    # diverged: the grain fraction left [0, 1] by more than this (a default: cases recorded before it read)
    alpha_tolerance: float = ALPHA_TOLERANCE


@dataclass(frozen=True)
class WallFriction:
    """The side walls of a wall_friction slot, as the library's sideWallFriction fvOption takes them."""

    width: float  # [m] W
    mu_w: float  # the walls' Coulomb friction coefficient
    speed: float  # [m/s] below it the friction fades linearly to zero


@dataclass(frozen=True)
class ResolvedScene:
    """A scene and everything derived from it, as the case was built."""

    scene: Scene
    mesh: Mesh
    runout_estimate: float  # [m] what the auto domain was sized from
    time_scale: float  # sqrt(H/g) [s]
    grain_volume: float  # the pile's initial volume per metre of depth, L H [m^2]
    slip_length: float  # [m]
    rest_speed: float  # [m/s]
    rest_duration: float  # [s]
    rest_check_from: float  # [s]
    runout_threshold: float  # [m]
    bulk_alpha: float
    max_time_step: float  # [s]
    initial_time_step: float  # [s]
    pressure_correctors: int
    limits: FailureLimits
    # The Courant numbers and the pressure's linear solver as the case got them ("auto" resolved
    # for its solver). Defaults: cases recorded before they existed ran interFoam at these.
    max_courant: float = 0.25
    max_alpha_courant: float = 0.25
    pressure_solver: str = "PCG"
    foampile_version: str = __version__
    # The kinds of scene (docs/model.md): what the grainsAtRest record's sums are multiplied by
    # (None: per metre of depth of a plane mesh), a slot's side-wall condition, and the side
    # walls of a wall_friction slot. Defaults, so that a case recorded before they existed reads.
    record_scale: float | None = None
    side_wall: str | None = None
    wall_friction: WallFriction | None = None
    # The grains' viscosity cap as the library gets it ("auto" resolved; cases recorded before it
    # was "auto" had 2 m^2/s unless their scene said otherwise).
    viscosity_cap: float = 2.0
    # granularInterFoam with the step over the grains: the bound on every cell's Courant number
    # (None: none, as cases recorded before it had).
    max_courant_all_cells: float | None = None
    # The MULES corrections and the momentum solve's relative tolerance ("auto" resolved for the
    # solver; the defaults are what cases recorded before them were run with).
    alpha_correctors: int = 1
    velocity_tolerance: float = 0.01
    # The last corrector's (None: velocity_tolerance's, as cases recorded before it were run with).
    final_velocity_tolerance: float | None = None
    # PBiCGStab's preconditioner for the momentum equation, "none" with smoothSolver (DILU: cases
    # recorded before it was chosen).
    velocity_preconditioner: str = "DILU"
    # The last pressure solve's absolute tolerance ("auto" resolved; cases recorded before it had 1e-7).
    final_pressure_tolerance: float = 1e-7
    # rest.stop = "steady": the run ends once the grains' kinetic energy changed by less than
    # steady_tolerance (relative) over steady_time, sqrt(H/g) (None: it ends at rest).
    steady_time: float | None = None
    steady_tolerance: float | None = None
    # What an interface cell carries of the grains' stress, and the bulk's floor ("auto" resolved;
    # a case recorded before they were "auto" reads them from its scene, which held them then).
    interface_stress: str = "mixture"
    interface_alpha_min: float = 0.01

    @property
    def name(self) -> str:
        return self.scene.name

    @property
    def last_velocity_tolerance(self) -> float:
        """The last corrector's momentum tolerance (UFinal's), as the case runs with it."""
        return self.velocity_tolerance if self.final_velocity_tolerance is None else self.final_velocity_tolerance

    def to_json(self) -> dict[str, Any]:
        data = dataclasses.asdict(self)
        data["scene"] = scene_to_dict(self.scene)
        return {"format": CASE_FORMAT, **data}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> ResolvedScene:
        """The resolved scene a case recorded; ConfigError if it is not one this version reads."""
        if not isinstance(data, Mapping) or data.get("format") != CASE_FORMAT:
            found = data.get("format") if isinstance(data, Mapping) else None
            raise ConfigError(f"case format {found!r} is not the one this foampile reads ({CASE_FORMAT})")
        values = {k: v for k, v in data.items() if k != "format"}
        try:
            values["scene"] = scene_from_dict(values["scene"], check_mesh=False)
            # A case recorded before the interface was "auto": its scene holds what it ran with.
            values.setdefault("interface_stress", interface_stress(values["scene"]))
            values.setdefault("interface_alpha_min", interface_alpha_min(values["scene"]))
            values["mesh"] = _typed(Mesh, values["mesh"])
            values["limits"] = _typed(FailureLimits, values["limits"])
            if values.get("wall_friction") is not None:
                values["wall_friction"] = _typed(WallFriction, values["wall_friction"])
            return _typed(cls, values)
        except (KeyError, TypeError, AttributeError) as error:
            raise ConfigError(f"the recorded case is incomplete or damaged ({error})") from None


def _typed(cls: type, values: Any) -> Any:
    """``cls(**values)`` with every number checked to be one (a hand-edited case.json may hold anything)."""
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if f.name not in values and f.default is not dataclasses.MISSING:
            continue  # a field added later: the case was recorded without it
        value, kind = values[f.name], hints[f.name]
        numeric = kind in (int, float) or (kind == float | None and value is not None)
        if numeric and finite_number(value) is None:
            raise TypeError(f"{cls.__name__}.{f.name} = {value!r} is not a number")
        if kind is int and not float(value).is_integer():
            raise TypeError(f"{cls.__name__}.{f.name} = {value!r} is not a whole number")
    return cls(**{k: (int(v) if hints.get(k) is int else v) for k, v in values.items()})


def resolve(scene: Scene) -> ResolvedScene:
    """The scene with its mesh and every "auto" value made concrete."""
    pile = scene.pile
    mesh = mesh_for(scene)

    def pick(value: float | str, auto: float) -> float:
        return auto if value == AUTO else float(value)

    numerics = scene.numerics
    max_courant = pick(numerics.max_courant, _default_courant(scene))
    preconditioner = _velocity_preconditioner(numerics)
    max_alpha_courant = pick(numerics.max_alpha_courant, max_courant)
    # The steps are set to a few digits, as a person writes a step: the solver gets these values,
    # and case.json records them as it gets them (the first step too: derived.first_time_step).
    max_time_step = _digits(
        4,
        pick(
            numerics.max_time_step,
            max_courant * mesh.smallest_spacing / (SLOW_SPEED_FRACTION * velocity_scale(pile)),
        ),
    )
    slip_length = pick(scene.walls.slip_length, 2.0 * scene.grains.diameter)
    if numerics.solver == "granularInterFoam":
        stiff = viscosity_cap(scene) > TWO_CORRECTORS_CAP or max_courant > TWO_CORRECTORS_COURANT
        correctors = STIFF_PRESSURE_CORRECTORS if stiff else GRANULAR_PRESSURE_CORRECTORS
    else:
        correctors = max(MIN_PRESSURE_CORRECTORS, math.ceil(PRESSURE_CORRECTOR_LENGTH / mesh.smallest_spacing - 1e-9))
    # grainsAtRest reports the bulk's front (alpha > 0.5) by cell centres. A front that comes to rest
    # against the far wall stops within the interface's width of it, one or two cells (a Case I front
    # stopped at the third column's centre from a far wall 5 cm beyond the pile, measured): that is the
    # wall's doing. A layer that fills the channel touches the far wall from the start: no failure. So
    # does an erodible bed, which lies against the far wall from the start.
    nearest = mesh.length - FAR_WALL_CELLS * mesh.dx
    far_wall = nearest if pile.length < nearest and scene.bed.thickness == 0 else None
    return ResolvedScene(
        scene=scene,
        mesh=mesh,
        runout_estimate=estimate_runout(pile, scene.geometry.kind, scene.geometry.slope),
        time_scale=time_scale(pile),
        grain_volume=initial_volume(scene),
        slip_length=slip_length,
        rest_speed=rest_speed(scene),
        rest_duration=rest_duration(scene),
        rest_check_from=rest_check_from(scene),
        runout_threshold=runout_threshold(scene),
        bulk_alpha=BULK_ALPHA,
        max_time_step=max_time_step,
        initial_time_step=first_time_step(scene, mesh),
        pressure_correctors=int(pick(numerics.pressure_correctors, correctors)),
        max_courant=max_courant,
        max_alpha_courant=max_alpha_courant,
        pressure_solver=(
            DEFAULT_PRESSURE_SOLVER[numerics.solver] if numerics.pressure_solver == AUTO else numerics.pressure_solver
        ),
        limits=FailureLimits(
            max_courant=10.0 * max(max_courant, max_alpha_courant),
            max_speed=10.0 * math.sqrt(2.0 * GRAVITY * mesh.height),
            min_time_step=1e-4 * max_time_step,
            volume_tolerance=numerics.volume_tolerance,
            far_wall_front=far_wall,
        ),
        record_scale=_record_scale(scene, mesh),
        side_wall=_side_wall(scene),
        wall_friction=_wall_friction(scene),
        viscosity_cap=viscosity_cap(scene),
        max_courant_all_cells=_max_courant_all_cells(scene, max_courant),
        alpha_correctors=int(pick(numerics.alpha_correctors, DEFAULT_ALPHA_CORRECTORS[numerics.solver])),
        velocity_tolerance=pick(numerics.velocity_tolerance, DEFAULT_VELOCITY_TOLERANCE[numerics.solver]),
        final_velocity_tolerance=pick(
            numerics.final_velocity_tolerance, DEFAULT_FINAL_VELOCITY_TOLERANCE[numerics.solver]
        ),
        velocity_preconditioner=preconditioner,
        final_pressure_tolerance=pick(
            numerics.final_pressure_tolerance,
            FINAL_PRESSURE_TOLERANCE_BY_PRECONDITIONER[preconditioner]
            * (OVERSHOOT_CONTROL_LOOSENING if numerics.max_step_overshoot > 0 else 1.0),
        ),
        steady_time=time_scale(pile) if scene.rest.stop == "steady" else None,
        steady_tolerance=scene.rest.steady_tolerance if scene.rest.stop == "steady" else None,
        interface_stress=interface_stress(scene),
        interface_alpha_min=interface_alpha_min(scene),
    )


def _velocity_preconditioner(numerics: Numerics) -> str:
    """PBiCGStab's preconditioner as the case runs with it; "none" for smoothSolver."""
    if numerics.velocity_solver != "PBiCGStab":
        return "none"
    if numerics.velocity_preconditioner == AUTO:
        return DEFAULT_VELOCITY_PRECONDITIONER
    return numerics.velocity_preconditioner


# A steady layer (rest.stop = "steady", a periodic layer only) does not accelerate once spun up: the
# bagnold preset's error moved by at most 0.03 points between 0.5 and 0.25 at 10 to 80 cells, its
# surface speed by under 0.05 % (docs/kinds.md, "The Bagnold layer"), so it keeps the solver's.
def _default_courant(scene: Scene) -> float:
    """numerics.max_courant "auto": the solver's, and MU_I_COURANT with mu(I) and granularInterFoam (except
    in a steady layer)."""
    if scene.numerics.solver == GRANULAR and scene.rheology.model == "muI" and scene.rest.stop != "steady":
        return MU_I_COURANT
    return DEFAULT_COURANT[scene.numerics.solver]


# The bound on every cell's Courant number, where the step is the grains': twice theirs (the air
# squirts ahead of a front at two to three times the grains' speed, and need not set the step), but
# at most 1: the momentum equation convects the air with the last step's flux, and beyond 1 the
# air ran away and took the grains with it (a mu(I) column at 1.56 mm; docs/model.md).
ALL_CELLS_COURANT_FACTOR = 2.0
MAX_ALL_CELLS_COURANT = 1.0
# mu(I)'s bulk interface (its "auto"): at most 0.5. Its light interface cells carry the grains' whole
# stress, and at the grains' Courant number 1 (every cell's 1.06) the flow ran away within a step
# (Case I at 5 mm, cap 2 m^2/s: a floating-point exception, t = 0.35 s); at 0.5 every cap from 2 to
# 10^4 m^2/s rests at every Courant number (docs/speed-accuracy.md, "Stability where methods fail").
MAX_ALL_CELLS_COURANT_MU_I_BULK = 0.5


def _max_courant_all_cells(scene: Scene, max_courant: float) -> float | None:
    numerics = scene.numerics
    if numerics.solver != GRANULAR or numerics.courant_cells == "all":
        return None
    if numerics.max_courant_all_cells != AUTO:
        return float(numerics.max_courant_all_cells)
    bulk = scene.rheology.model == "muI" and interface_stress(scene) == "bulk"
    return min(
        ALL_CELLS_COURANT_FACTOR * max_courant, MAX_ALL_CELLS_COURANT_MU_I_BULK if bulk else MAX_ALL_CELLS_COURANT
    )


def _digits(significant: int, value: float) -> float:
    return float(f"{value:.{significant}g}")


def _record_scale(scene: Scene, mesh: Mesh) -> float | None:
    if mesh.is_wedge:
        return mesh.revolution_factor  # a whole revolution: J and m^3
    if resolved_slot(scene):
        return 2.0 / scene.geometry.slot_width  # half the width meshed: per metre of width
    return None


def _side_wall(scene: Scene) -> str | None:
    if scene.geometry.kind != "slot":
        return None
    return scene.walls.floor if scene.walls.side == AUTO else scene.walls.side


def _wall_friction(scene: Scene) -> WallFriction | None:
    """The side walls' friction of a wall_friction slot (docs/model.md, "Three kinds of scene").

    A number is the walls' Coulomb coefficient mu_w. "auto" is what side walls of the floor's
    kind do to the grains in a resolved slot: none on slip walls; on partial-slip or no-slip walls
    the grains' own static friction, mu_s of mu(I) or sin(phi) of the paper's law. That is the
    wall stress of a granular wall sheared slowly, mu(I -> 0) p, and it is what the resolved
    slot of OpenFOAM-muI's scene was measured to agree with; mu(I) at the walls' slip rate |u|/b
    brakes too hard (docs/kinds.md).
    """
    geometry = scene.geometry
    if geometry.kind != "slot" or geometry.slot_model != "wall_friction":
        return None
    speed = (
        0.01 * velocity_scale(scene.pile)
        if geometry.wall_friction_speed == AUTO
        else float(geometry.wall_friction_speed)
    )
    if geometry.wall_friction != AUTO:
        mu_w = float(geometry.wall_friction)
    elif _side_wall(scene) == "slip":
        mu_w = 0.0
    elif scene.rheology.model == "MohrCoulombVonMises":
        mu_w = math.sin(math.radians(scene.grains.friction_angle))
    else:
        mu_w = scene.rheology.mu_i_coefficients()[0]
    return WallFriction(width=geometry.slot_width, mu_w=mu_w, speed=speed)
