"""From a scene to numbers the case needs: the runout estimate, the box, the mesh, the "auto" values.

Everything here is a pure function of the scene, so the same scene always gives the same case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .config import AUTO, GRAVITY, Pile, Scene
from .experiments import glass_bead_runout


def estimate_runout(pile: Pile) -> float:
    """Final runout l_inf [m] from the 2D glass-bead laws (experiments.glass_bead_runout).

    Glass beads are less frictional than grit, so this over-estimates grit's runout: the safe side
    for sizing a domain.
    """
    return pile.length * (1.0 + float(glass_bead_runout(pile.aspect_ratio)))


def time_scale(pile: Pile) -> float:
    """The collapse's time scale sqrt(H/g) [s]."""
    return math.sqrt(pile.height / GRAVITY)


def velocity_scale(pile: Pile) -> float:
    """The free-fall speed scale sqrt(g H) [m/s]."""
    return math.sqrt(GRAVITY * pile.height)


@dataclass(frozen=True)
class Mesh:
    """A uniform blockMesh box whose cell faces fall on the pile's edges, so its volume is exact."""

    dx: float
    dy: float
    nx: int
    ny: int

    @property
    def length(self) -> float:
        return self.nx * self.dx

    @property
    def height(self) -> float:
        return self.ny * self.dy

    @property
    def thickness(self) -> float:
        """One cell deep: the 2D case's empty direction."""
        return self.dx

    @property
    def cells(self) -> int:
        return self.nx * self.ny


def mesh_for(scene: Scene) -> Mesh:
    pile, domain, cell = scene.pile, scene.domain, scene.numerics.cell_size
    dx = pile.length / max(1, round(pile.length / cell))
    dy = pile.height / max(1, round(pile.height / cell))
    length = estimate_runout(pile) * domain.runout_margin if domain.length == AUTO else float(domain.length)
    height = pile.height * domain.headroom if domain.height == AUTO else float(domain.height)
    # At least one cell of air above the pile; along the channel the pile may fill it (a layer).
    nx = max(math.ceil(length / dx - 1e-9), round(pile.length / dx))
    ny = max(math.ceil(height / dy - 1e-9), round(pile.height / dy) + 1)
    return Mesh(dx=dx, dy=dy, nx=nx, ny=ny)


@dataclass(frozen=True)
class Resolved:
    """The scene's "auto" values made concrete."""

    slip_length: float
    rest_speed: float
    rest_duration: float
    rest_check_from: float
    runout_threshold: float
    max_time_step: float


# The grains' viscosity is evaluated from the previous step's velocity and pressure, and the
# transposed-gradient part of the viscous stress is explicit: with a time step above about
# 80 dx^2 / nu_max the deposit starts to jitter and then runs away (measured on Case I at 5 and
# 2.5 mm cells; docs/model.md). The Courant limits alone allow steps ten times larger.
VISCOUS_STEP_NUMBER = 80.0


def resolve(scene: Scene) -> Resolved:
    pile = scene.pile
    mesh = mesh_for(scene)

    def pick(value: float | str, auto: float) -> float:
        return auto if value == AUTO else float(value)

    return Resolved(
        slip_length=pick(scene.walls.slip_length, 2.0 * scene.grains.diameter),
        rest_speed=pick(scene.rest.speed, 0.05 * velocity_scale(pile)),
        rest_duration=pick(scene.rest.duration, 0.5 * time_scale(pile)),
        rest_check_from=pick(scene.rest.check_from, 2.0 * time_scale(pile)),
        runout_threshold=pick(scene.post.runout_threshold, 0.01 * pile.height),
        max_time_step=pick(
            scene.numerics.max_time_step,
            VISCOUS_STEP_NUMBER * min(mesh.dx, mesh.dy) ** 2 / scene.rheology.viscosity_cap,
        ),
    )
