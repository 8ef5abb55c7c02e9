"""The scene's geometry: the runout estimate, the time and speed scales, the box and its mesh.

Everything here is a pure function of the scene, so the same scene always gives the same case.
It runs once, at setup (``resolved.resolve``); later stages read the mesh recorded in the case.

Three kinds of scene share one structured mesh of nx x ny cells in the (x, y) plane:

- plane: one cell thick in z (OpenFOAM's empty front and back), per metre of depth;
- axisymmetric: the same plane turned into a wedge about the axis x = 0 (y is the axis), one
  cell thick, its faces at z = +/- x tan(wedge/2), so that x is the radius r on the wedge's
  mid-plane and the cells' volumes times pi / tan(wedge/2) are the rings of a whole revolution;
- slot: resolved, nz cells across half the width W (0 <= z <= W/2, a symmetry plane at W/2);
  with wall_friction, the plane mesh.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .laws import axisymmetric_runout, glass_bead_runout
from .schema import AUTO, GRAVITY, WEDGE_ANGLE, Pile, Scene


def estimate_runout(pile: Pile, kind: str = "plane") -> float:
    """Final runout l_inf [m]: from the 2D glass-bead laws (laws.glass_bead_runout), or for an
    axisymmetric column its radius r_inf from Lube et al. 2004 (laws.axisymmetric_runout).

    Glass beads are less frictional than grit, so this over-estimates grit's runout: the safe side
    for sizing a domain. A slot's side walls shorten the runout: the plane estimate is safe there too.
    """
    law = axisymmetric_runout if kind == "axisymmetric" else glass_bead_runout
    return pile.length * (1.0 + float(law(pile.aspect_ratio)))


def time_scale(pile: Pile) -> float:
    """The collapse's time scale sqrt(H/g) [s]."""
    return math.sqrt(pile.height / GRAVITY)


def velocity_scale(pile: Pile) -> float:
    """The free-fall speed scale sqrt(g H) [m/s]."""
    return math.sqrt(GRAVITY * pile.height)


@dataclass(frozen=True)
class Mesh:
    """A uniform blockMesh box whose cell faces fall on the pile's edges, so its volume is exact.

    nz > 1 (with dz) only for a resolved slot; wedge_angle > 0 [deg] only for an axisymmetric
    scene. Cells are numbered x fastest, then y, then z (blockMesh's order).
    """

    dx: float
    dy: float
    nx: int
    ny: int
    nz: int = 1
    dz: float = 0.0  # [m] across a resolved slot; 0: one cell deep
    wedge_angle: float = 0.0  # [deg] 0: not a wedge

    @property
    def length(self) -> float:
        return self.nx * self.dx

    @property
    def height(self) -> float:
        return self.ny * self.dy

    @property
    def thickness(self) -> float:
        """The extent in z: one cell deep for a plane scene (its empty direction), half the slot's width
        for a resolved slot."""
        return self.nz * self.dz if self.dz > 0 else self.dx

    @property
    def is_wedge(self) -> bool:
        return self.wedge_angle > 0

    @property
    def cells(self) -> int:
        return self.nx * self.ny * self.nz

    @property
    def plane_cells(self) -> int:
        """Cells of one (x, y) layer."""
        return self.nx * self.ny

    @property
    def smallest_spacing(self) -> float:
        return min(self.dx, self.dy, *((self.dz,) if self.dz > 0 else ()))

    @property
    def wedge_half_tan(self) -> float:
        """tan(wedge/2): the wedge's faces are at z = +/- x tan(wedge/2)."""
        return math.tan(math.radians(self.wedge_angle) / 2.0)

    @property
    def revolution_factor(self) -> float:
        """Volume of a whole revolution over the wedge's: pi / tan(wedge/2) (exact for flat-faced cells)."""
        return math.pi / self.wedge_half_tan

    def describe(self, kind: str) -> str:
        """The box and its cells in words, for a scene of ``kind`` (geometry.kind):
        ``0.448 x 0.116 m box, 112 x 29 = 3248 cells of 4 mm``."""
        if self.is_wedge:
            box = f"a {self.wedge_angle:g} deg wedge of {self.length:.3g} m radius x {self.height:.3g} m (axisymmetric),"
        elif self.nz > 1:
            box = f"{self.length:.3g} x {self.height:.3g} x {self.thickness:.3g} m box (half of a {kind}),"
        else:
            box = f"{self.length:.3g} x {self.height:.3g} m box" + (" (slot, wall_friction)," if kind == "slot" else ",")
        across = f" x {self.nz}" if self.nz > 1 else ""
        return f"{box} {self.nx} x {self.ny}{across} = {self.cells} cells of {self.dx * 1000:.3g} mm"


def resolved_slot(scene: Scene) -> bool:
    return scene.geometry.kind == "slot" and scene.geometry.slot_model == "resolved"


def box_length(scene: Scene) -> float:
    """The channel's length before snapping to whole cells: domain.length, or the runout estimate x runout_margin."""
    domain = scene.domain
    if domain.length != AUTO:
        return float(domain.length)
    return estimate_runout(scene.pile, scene.geometry.kind) * domain.runout_margin


def mesh_for(scene: Scene) -> Mesh:
    pile, domain, cell = scene.pile, scene.domain, scene.numerics.cell_size
    dx = pile.length / max(1, round(pile.length / cell))
    dy = pile.height / max(1, round(pile.height / cell))
    length = box_length(scene)
    height = pile.height * domain.headroom if domain.height == AUTO else float(domain.height)
    # At least one cell of air above the pile; along the channel the pile may fill it (a layer).
    nx = max(math.ceil(length / dx - 1e-9), round(pile.length / dx))
    ny = max(math.ceil(height / dy - 1e-9), round(pile.height / dy) + 1)
    if resolved_slot(scene):
        # Half the width is meshed: the flow is symmetric about the slot's middle plane.
        cells = scene.geometry.slot_cells
        return Mesh(dx=dx, dy=dy, nx=nx, ny=ny, nz=max(1, cells // 2), dz=scene.geometry.slot_width / cells)
    if scene.geometry.kind == "axisymmetric":
        return Mesh(dx=dx, dy=dy, nx=nx, ny=ny, wedge_angle=WEDGE_ANGLE)
    return Mesh(dx=dx, dy=dy, nx=nx, ny=ny)


def initial_volume(scene: Scene) -> float:
    """The pile's volume in the units of the run's record: per metre of depth for a plane scene,
    per metre of width for a slot (L H, m^2), a whole cylinder for an axisymmetric one (pi L^2 H, m^3)."""
    pile = scene.pile
    if scene.geometry.kind == "axisymmetric":
        return math.pi * pile.length**2 * pile.height
    return pile.area
