"""Fields and the free surface of every written time as VTK files for ParaView, through meshio.

``post/vtk/`` gets, for each written time k:

- ``fields_KKKK.vtu``: the 2D mesh (one quad per cell, in the plane z = 0, cells in OpenFOAM's
  order, x fastest) with every volScalarField and volVectorField of that time as cell data;
- ``surface_KKKK.vtu``: the free surface, the alpha = 0.5 contour of the grain fraction, as line
  segments (it can fold over during the collapse, which the deposit thickness h(x) cannot show);

and ``fields.pvd``, ``surface.pvd``, the ParaView collections that give each file its time.
OpenFOAM's own foamToVTK writes the one-cell-thick 3D mesh into folders named by time index;
this export is 2D, small (float32) and readable by meshio as well as ParaView.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Sequence
from xml.sax.saxutils import quoteattr

import numpy as np

from .case import ALPHA_FIELD
from .config import Scene
from .domain import Mesh, mesh_for
from .errors import FoampileError

VTK_DIR = "vtk"
FREE_SURFACE_ALPHA = 0.5
_CLASS = re.compile(rb"^\s*class\s+(vol(?:Scalar|Vector)Field)\s*;", re.MULTILINE)


def mesh_points_and_quads(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """Points of the box's cell corners and one quad per cell, numbered like blockMesh (x fastest)."""
    xs = np.arange(mesh.nx + 1) * mesh.dx
    ys = np.arange(mesh.ny + 1) * mesh.dy
    px, py = np.meshgrid(xs, ys)  # [j, i]: row j of points at y_j
    points = np.column_stack([px.ravel(), py.ravel(), np.zeros(px.size)])
    i, j = np.meshgrid(np.arange(mesh.nx), np.arange(mesh.ny))
    corner = (j * (mesh.nx + 1) + i).ravel()
    quads = np.column_stack([corner, corner + 1, corner + mesh.nx + 2, corner + mesh.nx + 1])
    return points, quads


def field_classes(time_dir: Path) -> dict[str, str]:
    """{field name: volScalarField | volVectorField} for the cell fields written in one time folder."""
    found = {}
    for path in sorted(time_dir.iterdir()):
        if not path.is_file():
            continue
        with open(path, "rb") as stream:
            head = stream.read(2048)  # the FoamFile header is at the top
        if m := _CLASS.search(head):
            found[path.name] = m.group(1).decode()
    return found


def read_cell_fields(
    case_dir: Path, time_name: str, mesh: Mesh, names: Sequence[str] | None = None
) -> dict[str, np.ndarray]:
    """The cell fields of one time (all, or ``names``): scalars as (cells,), vectors as (cells, 3).

    Uniform fields are expanded to every cell. fluidfoam reads serial and decomposed cases alike.
    """
    from fluidfoam import readscalar, readvector

    root = case_dir / "processor0" if (case_dir / "processor0").is_dir() else case_dir
    classes = field_classes(root / time_name)
    missing = [n for n in names or () if n not in classes]
    if missing:
        raise FoampileError(f"{case_dir}: time {time_name} has no field {', '.join(missing)}")
    fields = {}
    for name, cls in classes.items():
        if names is not None and name not in names:
            continue
        if cls == "volScalarField":
            values = np.asarray(readscalar(str(case_dir), time_name, name, verbose=False), dtype=float)
            fields[name] = np.broadcast_to(values, (mesh.cells,)).copy()
        else:
            values = np.asarray(readvector(str(case_dir), time_name, name, verbose=False), dtype=float)
            fields[name] = np.broadcast_to(values.T, (mesh.cells, 3)).copy()
    return fields


def free_surface(alpha: np.ndarray, mesh: Mesh, level: float = FREE_SURFACE_ALPHA) -> list[np.ndarray]:
    """The alpha = level contour as polylines of (x, y) points [m].

    Cell-centre values are extended to the walls (x = 0, x = length, y = 0, y = height) by their
    nearest cell, so that the surface meets the walls instead of stopping half a cell short.
    """
    import contourpy

    grid = alpha.reshape(mesh.ny, mesh.nx)
    padded = np.pad(grid, 1, mode="edge")
    x = np.concatenate([[0.0], (np.arange(mesh.nx) + 0.5) * mesh.dx, [mesh.length]])
    y = np.concatenate([[0.0], (np.arange(mesh.ny) + 0.5) * mesh.dy, [mesh.height]])
    lines = contourpy.contour_generator(x, y, padded).lines(level)
    return [np.asarray(line) for line in lines if len(line) >= 2]


def _segments(lines: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Polylines as one point array and two-point line cells (meshio's "line" type)."""
    points, cells, offset = [], [], 0
    for line in lines:
        points.append(line)
        index = np.arange(offset, offset + len(line))
        cells.append(np.column_stack([index[:-1], index[1:]]))
        offset += len(line)
    if not points:
        return np.zeros((0, 3)), np.zeros((0, 2), dtype=int)
    xy = np.concatenate(points)
    return np.column_stack([xy, np.zeros(len(xy))]), np.concatenate(cells)


def write_pvd(path: Path, entries: list[tuple[float, str]]) -> None:
    """A ParaView collection: each file with its time."""
    rows = "\n".join(
        f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(name)}/>' for t, name in entries
    )
    path.write_text(
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
        f"{rows}\n  </Collection>\n</VTKFile>\n"
    )


def export_vtk(case_dir: Path, scene: Scene, time_names: list[str], out_dir: Path) -> Path:
    """Write the fields and free surface of each written time into ``out_dir``; returns it."""
    import meshio

    mesh = mesh_for(scene)
    out_dir.mkdir(parents=True, exist_ok=True)
    for stale in out_dir.glob("*.vtu"):  # a rerun of post may have fewer times than the last one
        stale.unlink()
    points, quads = mesh_points_and_quads(mesh)
    field_entries, surface_entries = [], []
    for k, time_name in enumerate(time_names):
        fields = read_cell_fields(case_dir, time_name, mesh)
        fields_file, surface_file = f"fields_{k:04d}.vtu", f"surface_{k:04d}.vtu"
        meshio.write_points_cells(
            out_dir / fields_file, points, [("quad", quads)],
            cell_data={name: [values.astype(np.float32)] for name, values in fields.items()},
        )
        surface_points, segments = _segments(free_surface(fields[ALPHA_FIELD], mesh))
        meshio.write_points_cells(out_dir / surface_file, surface_points, [("line", segments)])
        field_entries.append((float(time_name), fields_file))
        surface_entries.append((float(time_name), surface_file))
    write_pvd(out_dir / "fields.pvd", field_entries)
    write_pvd(out_dir / "surface.pvd", surface_entries)
    return out_dir
