"""Measures of a deposit, as pure functions of numbers: the thickness profile h(x) and the runout.

The runout counts only a deposit thicker than a threshold (``post.runout_threshold``, by default
1 % of the pile height): a continuum model grows a thin film of grains that creeps ahead of the
real front (in it there is no pressure, hence no yield stress), and that film must not count. A
measured profile is measured with the same function (``experiment``), so both sides agree.
"""

from __future__ import annotations

import numpy as np

from ..errors import FoampileError
from ..scene import Mesh


def column_heights(alpha: np.ndarray, mesh: Mesh) -> np.ndarray:
    """h(x_i) = sum_j alpha_ij dy for a blockMesh box (cells numbered x fastest); across a resolved
    slot, the average over the width of each row of columns (``heights_across``)."""
    return heights_across(alpha, mesh).mean(axis=0)


def heights_across(alpha: np.ndarray, mesh: Mesh) -> np.ndarray:
    """h(z_k, x_i) = sum_j alpha_kji dy, shape (nz, nx): one row per layer of cells across a
    resolved slot (a single row for the other kinds)."""
    if alpha.size != mesh.cells:
        raise FoampileError(
            f"the phase field has {alpha.size} values but the case's mesh has {mesh.cells} cells:"
            " the case was changed after setup"
        )
    return alpha.reshape(mesh.nz, mesh.ny, mesh.nx).sum(axis=1) * mesh.dy


def plane_average(values: np.ndarray, mesh: Mesh) -> np.ndarray:
    """A cell field ((cells,) or (cells, 3)) averaged across a resolved slot's width into its (x, y)
    plane, (ny nx,) or (ny nx, 3) numbered x fastest; the field itself for the other kinds."""
    if mesh.nz == 1:
        return values
    shape = (mesh.nz, mesh.plane_cells) + values.shape[1:]
    return values.reshape(shape).mean(axis=0)


def deposit_volume(x: np.ndarray, h: np.ndarray, mesh: Mesh) -> float:
    """The grains' volume of a profile h(x) in the run's units: per metre of depth (or of width) of a
    plane mesh, sum h dx [m^2]; of a whole revolution of a wedge, sum h 2 pi r dr [m^3], exact for its
    flat-faced cells (docs/model.md)."""
    if mesh.is_wedge:
        return float(np.sum(h * 2.0 * np.pi * x) * mesh.dx)
    return float(np.sum(h) * mesh.dx)


def tail_fraction(x: np.ndarray, h: np.ndarray, runout_m: float, mesh: Mesh) -> float:
    """The share of a profile's grains beyond its runout: the film thinner than the threshold that a
    continuum model can leave running on ahead of the deposit (docs/model.md, "The interface, and the
    thin tail"). 0 for an empty profile."""
    total = deposit_volume(x, h, mesh)
    if total <= 0.0:
        return 0.0
    beyond = x > runout_m
    return deposit_volume(x[beyond], h[beyond], mesh) / total


def column_centres(mesh: Mesh) -> np.ndarray:
    """x of the centre of each column of cells [m]."""
    return (np.arange(mesh.nx) + 0.5) * mesh.dx


def runout(x: np.ndarray, h: np.ndarray, threshold: float) -> float:
    """The farthest x where h(x) >= threshold, interpolated linearly between column centres.

    Measured from the back wall (x = 0). Columns beyond the first gap below the threshold are
    ignored, so that detached film or spray ahead of the deposit does not count.
    """
    above = h >= threshold
    if not above.any():
        return 0.0
    first_gap = np.flatnonzero(~above[np.argmax(above) :])
    last = (np.argmax(above) + first_gap[0] - 1) if first_gap.size else len(h) - 1
    if last + 1 >= len(h):
        return float(x[last])
    h0, h1 = h[last], h[last + 1]
    return float(x[last] + (x[last + 1] - x[last]) * (h0 - threshold) / (h0 - h1))


def normalised_runout(runout_m: float, length: float) -> float:
    """(l_inf - L)/L."""
    return (runout_m - length) / length


def height_ratio(final_height_m: float, height: float) -> float:
    """H/h_inf."""
    return height / final_height_m
