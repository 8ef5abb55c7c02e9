"""The scene's schema: what a user says about a granular collapse, one frozen dataclass per TOML table.

Each field carries its unit, its allowed range and a line of documentation in its metadata, so that
loading, overriding, validation, error messages and the documentation of the format
(``foampile keys``) all come from this one place (``validation`` reads the metadata).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Literal

AUTO = "auto"
GRAVITY = 9.81  # m/s^2
# The numbers an OpenFOAM dictionary holds: v1912 reads a magnitude at or below 1e-300 as 0 and
# refuses one above 1e300 (doubleScalarVSMALL and VGREAT, src/OpenFOAM/primitives/Scalar/Scalar.C).
# Every number of a scene, and every one derived from it for the case, must be 0 or within them.
FOAM_SMALLEST = 1e-300
FOAM_LARGEST = 1e300


def foam_holds(value: float) -> bool:
    """Whether OpenFOAM reads ``value`` from a dictionary as the number it is."""
    return value == 0 or FOAM_SMALLEST < abs(value) <= FOAM_LARGEST


def _spec(
    doc: str,
    unit: str = "",
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    solver: dict[str, dict[str, float]] | None = None,
    only: str | None = None,
) -> dict[str, Any]:
    """A key's metadata: its doc line, unit and range; ``solver``, a tighter range that holds with one
    solver (``{"granularInterFoam": {"le": 1.0}}``); ``only``, the one solver that uses the key (with
    another its default is the only value allowed)."""
    return {"doc": doc, "unit": unit, "gt": gt, "ge": ge, "lt": lt, "le": le, "solver": solver or {}, "only": only}


def _f(default: Any, doc: str, unit: str = "", **bounds: Any) -> Any:
    return field(default=default, metadata=_spec(doc, unit, **bounds))


@dataclass(frozen=True)
class Pile:
    """The initial rectangle of grains, leaning on the back wall (x = 0) and the floor (y = 0).

    In an axisymmetric scene the rectangle turns about the axis x = 0: a cylinder of radius L.
    """

    length: float = _f(
        0.20, "initial length L of the pile along the channel (an axisymmetric column's radius)", "m", gt=0
    )
    height: float = _f(0.10, "initial height H of the pile", "m", gt=0)

    @property
    def aspect_ratio(self) -> float:
        return self.height / self.length

    @property
    def area(self) -> float:
        """L H: the grains' volume per metre of depth of the 2D scene [m^2]."""
        return self.length * self.height


GeometryKind = Literal["plane", "axisymmetric", "slot"]
SlotModel = Literal["resolved", "wall_friction"]

# The wedge of an axisymmetric case: one cell thick, its two faces at +/- half this angle about
# the axis. Fixed: OpenFOAM's wedge needs a small angle (its guide: at most 5 deg), and nothing
# in the answer depends on it, since the sums over the wedge are scaled to a whole revolution.
WEDGE_ANGLE = 5.0  # [deg]


@dataclass(frozen=True)
class Geometry:
    """What the pile stands in (docs/model.md, "Three kinds of scene").

    plane: a 2D channel, per metre of depth (the seed paper's scene). axisymmetric: a column of
    radius pile.length about the axis x = 0, on a wedge mesh, per whole revolution. slot: a
    channel of finite width slot_width whose side walls hold the grains back, either resolved
    (a 3D mesh across the width) or as wall_friction (the plane mesh plus the side walls'
    Coulomb friction, mu_w p 2/W against the motion).
    """

    kind: GeometryKind = _f(
        "plane", "plane (2D channel), axisymmetric (a cylinder on the axis x = 0) or slot (finite width)"
    )
    slot_width: float = _f(
        0.0, "slot width W, > 0 and < the domain's length (geometry.kind = slot; 0 for the other kinds)", "m", ge=0
    )
    slot_model: SlotModel = _f(
        "resolved", "a slot's side walls: resolved (3D mesh across the width) or wall_friction (2D + Coulomb sink)"
    )
    slot_cells: int = _f(
        4,
        "resolved slot: cells across the width W, even (half of it is meshed, with a symmetry plane)",
        "",
        ge=2,
        le=400,
    )
    wall_friction: float | str = _f(
        AUTO,
        "wall_friction slot: the side walls' Coulomb coefficient mu_w, or \"auto\" (the grains' mu_s or sin phi)",
        "",
        ge=0,
        le=2,
    )
    wall_friction_speed: float | str = _f(
        AUTO,
        'wall_friction slot: below this speed the friction fades linearly to 0, or "auto" (1 % of sqrt(g H))',
        "m/s",
        gt=0,
    )
    # A slope tilts gravity, not the mesh: the box stays in the channel's frame (x downhill along
    # the floor, y normal to it), so runout, heights and profiles are measured along and normal to
    # the floor as on a flat one (docs/kinds.md, "Slopes").
    slope: float = _f(
        0.0,
        "the floor's inclination theta, the channel's x running downhill (plane and slot kinds)",
        "deg",
        ge=0,
        lt=90,
    )
    periodic: bool = _f(
        False,
        "an infinite uniform layer (plane kind): the channel repeats along x (cyclic back and far patches),"
        " the pile fills it up to a flat free surface (slip, p = 0); the bagnold preset",
    )


@dataclass(frozen=True)
class Bed:
    """An erodible bed: a layer of the pile's own grains at rest on the floor, from the pile's foot
    (x = L) to the end of the channel. The deposit is measured above its initial surface."""

    thickness: float = _f(0.0, "thickness e of the erodible bed of the same grains (0: a rigid floor)", "m", ge=0)


@dataclass(frozen=True)
class Domain:
    """The box the flow lives in. "auto" sizes it from an estimate of the runout."""

    length: float | str = _f(AUTO, 'channel length, or "auto" (runout estimate x runout_margin)', "m", gt=0)
    height: float | str = _f(AUTO, 'box height, or "auto" (pile height x headroom)', "m", gt=0)
    runout_margin: float = _f(1.4, "auto length: factor on the estimated runout", "", ge=1, le=10)
    headroom: float = _f(1.15, "auto height: factor on the pile height", "", ge=1, le=10)


@dataclass(frozen=True)
class Grains:
    density: float = _f(2600.0, "grain material density (bulk, as the paper)", "kg/m^3", gt=0)
    friction_angle: float = _f(34.0, "internal friction angle phi", "deg", gt=0, lt=90)
    diameter: float = _f(0.001, "mean grain diameter d (mu(I)'s d; sets the default slip length)", "m", gt=0)


RheologyModel = Literal["MohrCoulombVonMises", "muI"]
Regularisation = Literal["paper", "cap", "exponential", "bi_viscous"]
InterfaceStress = Literal["auto", "mixture", "bulk"]
MuIPreset = Literal["glass_beads", "lagree2011"]

# (mu_s, mu_2, I0) of the mu(I) presets: glass beads (Jop, Forterre & Pouliquen 2006) and the
# values Lagree, Staron & Popinet (2011) fitted to their contact-dynamics columns.
MU_I_PRESETS: dict[str, tuple[float, float, float]] = {
    "glass_beads": (math.tan(math.radians(20.9)), math.tan(math.radians(32.76)), 0.279),
    "lagree2011": (0.32, 0.60, 0.4),  # their mu_s = 0.32, delta mu = 0.28
}


@dataclass(frozen=True)
class Rheology:
    """The grains' viscosity eta = mu p / gamma_dot, regularised; docs/rheology.md.

    mu is sin(phi) for MohrCoulombVonMises (the paper's law) and mu(I) for muI. The
    regularisation keeps eta finite at rest: bi_viscous (the default), eta = alpha + mu p /
    gamma_dot bounded only by viscosity_cap, so that a deposit at rest sits at the cap and stops;
    paper, eta = alpha + mu p / sqrt(gamma_dot^2 + 4 beta) (its Eq. 5, whose finite viscosity at
    rest creeps); cap, eta = mu p / gamma_dot bounded only by viscosity_cap; exponential,
    eta = mu p (1 - exp(-gamma_dot / strain_rate_scale)) / gamma_dot. In all, p is
    max(p, pressure_floor) and nu = eta / rho <= viscosity_cap (docs/model.md, "At rest").
    """

    model: RheologyModel = _f(
        "MohrCoulombVonMises", "viscosity law: MohrCoulombVonMises (mu = sin phi, the paper) or muI (mu(I))"
    )
    regularisation: Regularisation = _f(
        "bi_viscous",
        "how eta stays finite at rest: bi_viscous (alpha + the law up to viscosity_cap: it stops),"
        " paper (alpha, beta: the paper's Eq. 5, it creeps), cap (viscosity_cap only) or exponential",
    )
    alpha: float = _f(
        1.0, "viscosity floor alpha (the paper's Eq. 5; regularisations bi_viscous and paper)", "Pa s", ge=0
    )
    beta: float = _f(0.075, "strain-rate regularisation beta (the paper's Eq. 5; regularisation paper)", "1/s^2", gt=0)
    strain_rate_scale: float = _f(
        0.5, "gamma_0 of regularisation exponential: eta at rest is mu p / gamma_0", "1/s", gt=0
    )
    viscosity_cap: float | str = _f(
        AUTO,
        'cap on the grains\' kinematic viscosity, or "auto" (1000 for bi_viscous, cap and exponential: a'
        " deposit at rest stops; 2 for paper, whose beta bounds it anyway, and with stock interFoam, whose PISO"
        ' loop cannot hold more); at most 10^4: 10^5 and 10^6 diverged on Case I (above 1000, the "auto"'
        ' pressure correctors are 4; docs/speed-accuracy.md, "The shipped law\'s cap")',
        "m^2/s",
        gt=0,
        le=1e4,
    )
    pressure_floor: float = _f(0.0, "pressure floor in the yield stress (and in mu(I)'s I)", "Pa", ge=0)
    interface_stress: InterfaceStress = _f(
        AUTO,
        "what a cell the interface crosses carries of the grains' stress: mixture (alpha times it, as"
        " interFoam mixes), bulk (all of it above interface_alpha_min, as OpenFOAM-muI: a thin film stops"
        ' with the deposit, the free surface stiffens) or "auto" (bulk for muI, whose film otherwise runs on;'
        " mixture for MohrCoulombVonMises; docs/model.md)",
    )
    pressure_average: bool = _f(
        True,
        "the law reads the mean of the last two time steps' pressures (false: the last one's): the"
        " coupling's step-to-step alternation cancels, which at large caps took a resting cell's yield stress",
    )
    interface_alpha_min: float | str = _f(
        AUTO,
        "interface_stress bulk: below this grain fraction a cell carries alpha / this of the grains' stress,"
        ' or "auto" (0.1 for muI: with 0.01 its deposit moved 1.6 % on halving the step; 0.01 for'
        " MohrCoulombVonMises, whose slopes were measured with it; docs/model.md)",
        "",
        gt=0,
        le=1,
    )
    mu_i_preset: MuIPreset = _f(
        "glass_beads", "muI parameters: glass_beads (Jop et al. 2006) or lagree2011 (Lagree et al. 2011)"
    )
    mu_s: float | str = _f(AUTO, 'muI static friction coefficient mu_s, or "auto" (from mu_i_preset)', "", ge=0)
    mu_2: float | str = _f(AUTO, 'muI limiting friction coefficient mu_2, or "auto" (from mu_i_preset)', "", gt=0)
    i0: float | str = _f(AUTO, 'muI inertial number scale I0, or "auto" (from mu_i_preset)', "", gt=0)

    def mu_i_coefficients(self) -> tuple[float, float, float]:
        """(mu_s, mu_2, I0): the preset's, with any number given in the scene taking precedence."""
        preset = MU_I_PRESETS[self.mu_i_preset]
        given = (self.mu_s, self.mu_2, self.i0)
        mu_s, mu_2, i0 = (p if v == AUTO else float(v) for v, p in zip(given, preset, strict=True))
        return mu_s, mu_2, i0


@dataclass(frozen=True)
class Air:
    density: float = _f(1.0, "air density (the paper's Table 2)", "kg/m^3", gt=0)
    viscosity: float = _f(1e-5, "air dynamic viscosity (the paper's Table 2)", "Pa s", gt=0)


@dataclass(frozen=True)
class Interface:
    # The paper's 2e-5 N/m (kept in its presets) changes nothing measurable here: 0 is the default.
    surface_tension: float = _f(0.0, "grain-air surface tension (the paper's stabiliser: 2e-5)", "N/m", ge=0)
    compression: float = _f(1.0, "VOF interface compression cAlpha", "", ge=0, le=4)
    semi_implicit: bool = _f(
        True, "semi-implicit MULES (MULESCorr); false: explicit, needed where alpha = 1 fills the box"
    )


WallKind = Literal["no_slip", "slip", "partial_slip"]
SideWallKind = Literal["auto", "no_slip", "slip", "partial_slip"]
TopKind = Literal["open", "slip"]


@dataclass(frozen=True)
class Walls:
    """Back wall (x = 0), floor (y = 0), far wall (x = domain length) and top."""

    back: WallKind = _f("partial_slip", "back wall: no_slip, slip or partial_slip")
    floor: WallKind = _f("partial_slip", "floor: no_slip, slip or partial_slip")
    far: WallKind = _f("no_slip", "far wall: no_slip, slip or partial_slip")
    top: TopKind = _f("open", "top: open (zero gauge pressure) or slip (closed box)")
    slip_length: float | str = _f(AUTO, 'Navier slip length b, or "auto" (two grain diameters)', "m", gt=0)
    side: SideWallKind = _f(
        "auto", "a slot's side walls: no_slip, slip or partial_slip, or auto (as the floor); geometry.kind = slot only"
    )


Solver = Literal["granularInterFoam", "interFoam"]
CourantCells = Literal["grains", "all"]
GRANULAR = "granularInterFoam"
# granularInterFoam's coupling diverged at Courant 2 on every stability map and is sound up to 1
# (docs/speed-accuracy.md); its couplingControls refuse the same values.
GRANULAR_COURANT = {GRANULAR: {"le": 1.0}}
StopAt = Literal["rest", "end_time"]
VelocitySolver = Literal["PBiCGStab", "smoothSolver"]
VelocityPreconditioner = Literal["auto", "DILU", "GAMG"]
PressureSolver = Literal["auto", "PCG", "GAMG"]


@dataclass(frozen=True)
class Numerics:
    solver: Solver = _f(
        "granularInterFoam",
        "granularInterFoam (interFoam with a pressure-velocity coupling for stiff grains: openfoam_src/solvers,"
        " docs/model.md) or interFoam (stock, the reference)",
    )
    cell_size: float = _f(0.005, "target cell size (snapped so the pile spans whole cells)", "m", gt=0)
    max_courant: float | str = _f(
        AUTO,
        'maximum Courant number: it sets the time step, or "auto" (granularInterFoam 0.5 over the grains,'
        " 0.177 with rheology.model = muI unless rest.stop = steady; interFoam 0.25 over every cell)",
        "",
        gt=0,
        le=10,
        solver=GRANULAR_COURANT,
    )
    max_alpha_courant: float | str = _f(
        AUTO,
        'maximum interface Courant number, or "auto" (as max_courant)',
        "",
        gt=0,
        le=10,
        solver=GRANULAR_COURANT,
    )
    courant_cells: CourantCells = _f(
        "grains",
        "granularInterFoam: the cells whose Courant number max_courant bounds: grains (alpha >= 0.5:"
        " the air squirting ahead of a front does not set the step) or all",
        only=GRANULAR,
    )
    max_courant_all_cells: float | str = _f(
        AUTO,
        "granularInterFoam, courant_cells = grains: every cell's Courant number stays below this too, or"
        ' "auto" (2 max_courant, at most 1: the air, convected with the last step\'s flux, must not run away;'
        " at most 0.5 with mu(I)'s bulk interface, whose light cells carry the grains' whole stress)",
        "",
        gt=0,
        le=1,
        only=GRANULAR,
    )
    max_time_step: float | str = _f(
        AUTO,
        'largest time step, or "auto" (max_courant dx / (0.5 sqrt(g H)): the Courant step at half the'
        " collapse's speed, a bound for slow grains)",
        "s",
        gt=0,
    )
    write_interval: float = _f(0.05, "simulated time between written fields", "s", gt=0)
    end_time: float = _f(
        2.0,
        "the end time: a cap if the grains never come to rest (numerics.stop_at = rest), else where the run stops",
        "s",
        gt=0,
    )
    stop_at: StopAt = _f(
        "rest",
        "rest: stop once the grains are at rest (numerics.end_time a cap); end_time: run to numerics.end_time,"
        " at rest or not (a snapshot of a front still moving, to compare with an experiment at that time)",
    )
    min_cells_across_pile: int = _f(4, "fewest cells across the pile's shorter side", "", ge=2, le=1000)
    gravity_ramp: float = _f(
        0.0, "gravity rises from 0 to g over this time (the paper: 0.01 s); 0 = full from the start", "s", ge=0
    )
    max_cells: int = _f(2_000_000, "refuse a mesh larger than this (a typo in a size, not a study)", "", ge=1)
    volume_tolerance: float = _f(
        0.01, "a run whose grain volume drifts further than this fraction is stopped", "", gt=0, le=1
    )
    momentum_predictor: bool = _f(True, "solve the momentum equation before the pressure (PIMPLE momentumPredictor)")
    outer_correctors: int = _f(
        1,
        "PIMPLE outer correctors per step (each re-evaluates the viscosity; granularInterFoam: 1, its"
        " pressure_correctors each solve the momentum equation)",
        "",
        ge=1,
        le=100,
        solver={GRANULAR: {"le": 1}},
    )
    pressure_correctors: int | str = _f(
        AUTO,
        'pressure correctors per step (PIMPLE nCorrectors), or "auto" (granularInterFoam: 2, each a momentum'
        " and a pressure solve, 4 above a viscosity cap of 1000 m^2/s or a Courant number of 0.5; interFoam: 0.025"
        " m / cell size, at least 5: a converged PISO loop)",
        "",
        ge=1,
        le=200,
    )
    alpha_correctors: int | str = _f(
        AUTO,
        'MULES corrections of the grain fraction per step (nAlphaCorr), or "auto" (granularInterFoam 1, interFoam 2)',
        "",
        ge=1,
        le=10,
    )
    velocity_tolerance: float | str = _f(
        AUTO,
        'relative tolerance of the momentum solves before the last corrector of a step, or "auto"'
        " (granularInterFoam 0.01: the next corrector starts from that velocity; interFoam 0)",
        "",
        ge=0,
        lt=1,
    )
    final_velocity_tolerance: float | str = _f(
        AUTO,
        'relative tolerance of the last momentum solve of a step, or "auto" (granularInterFoam 0.01: it'
        " starts from the last corrector's velocity; interFoam 0)",
        "",
        ge=0,
        lt=1,
    )
    pressure_tolerance: float = _f(
        0.05, "relative tolerance of the pressure solves before the last of a step (the last: 0)", "", ge=0, lt=1
    )
    final_pressure_tolerance: float | str = _f(
        AUTO,
        'absolute tolerance of the last pressure solve of a step, or "auto" (1e-7; 1e-8 with'
        " velocity_preconditioner GAMG: the flux it leaves unbounds the grain fraction on fine meshes,"
        ' docs/model.md, "The grain fraction\'s bound"; ten times looser with max_step_overshoot, which tightens it)',
        "",
        gt=0,
        le=1e-5,
    )
    max_step_overshoot: float = _f(
        0.0,
        "granularInterFoam: the last pressure solve of a step goes on, ten times tighter each time and at most"
        " three times, until dt max(-div phi, 0) over the cells of grains, the rise above 1 its flux leaves a"
        " full cell the next step, is at most this; 0: off, its tolerance alone (an option, measured in"
        ' docs/model.md, "The grain fraction\'s bound": it pays with DILU, not with velocity_preconditioner'
        " GAMG; a tightening logs as another pressure solve)",
        "",
        ge=0,
        lt=1e-3,
        only=GRANULAR,
    )
    velocity_solver: VelocitySolver = _f(
        "PBiCGStab",
        "linear solver of the momentum equation: PBiCGStab (preconditioned as velocity_preconditioner says)"
        " or smoothSolver (symGaussSeidel)",
    )
    velocity_preconditioner: VelocityPreconditioner = _f(
        AUTO,
        "PBiCGStab's preconditioner for the momentum equation: DILU, GAMG (one V-cycle), or"
        ' "auto" (DILU: with GAMG the iterations stay near flat as the mesh is refined, but cost more;'
        " docs/speed-accuracy.md)",
    )
    pressure_solver: PressureSolver = _f(
        AUTO,
        'linear solver of the pressure equation: PCG (with DIC), GAMG, or "auto" (granularInterFoam GAMG,'
        " interFoam PCG)",
    )
    viscous_pressure: float = _f(
        0.5,
        "granularInterFoam: the factor on the rotational pressure correction -mu div(U*) (a Jacobi estimate:"
        " 1 reverses the roughest mode's error, 0.5 removes it; docs/model.md)",
        "",
        ge=0,
        le=1,
        only=GRANULAR,
    )
    consistent_floor: float = _f(
        0.5,
        "granularInterFoam: the pressure equation's coefficient 1/(A - H1) is at least this times rho/dt",
        "",
        gt=0,
        le=1,
        only=GRANULAR,
    )
    extrapolate_pressure: bool = _f(
        True,
        "granularInterFoam: the correctors start from the pressure extrapolated in time (second order in the step)",
        only=GRANULAR,
    )


StopWhen = Literal["rest", "steady"]


@dataclass(frozen=True)
class Rest:
    """The grains are at rest once their peak speed stays below `speed` for `duration`."""

    speed: float | str = _f(
        AUTO, 'peak grain speed at rest, or "auto" (1 % of sqrt(g H); 5 % under regularisation paper)', "m/s", gt=0
    )
    duration: float | str = _f(AUTO, 'how long it must hold, or "auto" (0.5 sqrt(H/g))', "s", gt=0)
    check_from: float | str = _f(AUTO, 'no stop before this time, or "auto" (2 sqrt(H/g))', "s", ge=0)
    stop: StopWhen = _f(
        "rest",
        "when the run ends: rest (the grains at rest) or steady (a steady flow: its kinetic energy"
        " changes by less than steady_tolerance over one sqrt(H/g))",
    )
    steady_tolerance: float = _f(
        0.001, "stop = steady: the largest relative change of the kinetic energy over sqrt(H/g)", "", gt=0, lt=1
    )


@dataclass(frozen=True)
class Post:
    runout_threshold: float | str = _f(
        AUTO, 'deposit thickness that counts for runout, or "auto" (1 % of H)', "m", gt=0
    )


@dataclass(frozen=True)
class Experiment:
    """A measured deposit to compare the run with: a profile (CSV) and/or its runout and height.

    The CSV format is in docs/reports.md (columns x_m,h_m in metres, an optional
    ``# citation: ...`` line). Any measurement needs a citation, here or in the CSV.
    """

    profile: str = _f("", "CSV of the measured deposit h(x) (x_m,h_m; docs/reports.md), relative to the scene file")
    citation: str = _f("", "where the measurement comes from (overrides the CSV's # citation line)")
    runout: float | str = _f(AUTO, 'measured runout l_inf, or "auto" (from the profile, if one is given)', "m", gt=0)
    final_height: float | str = _f(
        AUTO, 'measured final height h_inf, or "auto" (from the profile, if one is given)', "m", gt=0
    )


@dataclass(frozen=True)
class Scene:
    name: str = _f("scene", "a short name (letters, digits, _ . -)")
    description: str = _f("", "free text, kept in the case")
    pile: Pile = field(default_factory=Pile)
    geometry: Geometry = field(default_factory=Geometry)
    bed: Bed = field(default_factory=Bed)
    domain: Domain = field(default_factory=Domain)
    grains: Grains = field(default_factory=Grains)
    rheology: Rheology = field(default_factory=Rheology)
    air: Air = field(default_factory=Air)
    interface: Interface = field(default_factory=Interface)
    walls: Walls = field(default_factory=Walls)
    numerics: Numerics = field(default_factory=Numerics)
    rest: Rest = field(default_factory=Rest)
    post: Post = field(default_factory=Post)
    experiment: Experiment = field(default_factory=Experiment)
