"""The VTK export of `post`: the fields and free surface as ParaView reads them, checked with meshio."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from foampile.case import read_case, write_case
from foampile.results import post_process, written_times
from foampile.results.vtk import free_surface, mesh_points_and_quads
from foampile.run import RunFailed, run_case
from foampile.scene import BULK_ALPHA, Mesh, load_scene

TINY = ["numerics.cell_size=0.01", "numerics.end_time=0.1"]  # a 0.1 s run, about 1 s, ended before the rest check


def test_the_quads_are_numbered_like_blockmesh_cells() -> None:
    mesh = Mesh(dx=0.1, dy=0.2, nx=3, ny=2)
    points, quads = mesh_points_and_quads(mesh)
    assert points.shape == (12, 3) and quads.shape == (6, 4)
    centres = points[quads].mean(axis=1)
    # cell k = j * nx + i sits at ((i + 1/2) dx, (j + 1/2) dy): x fastest.
    k = np.arange(6)
    np.testing.assert_allclose(centres[:, 0], (k % 3 + 0.5) * 0.1)
    np.testing.assert_allclose(centres[:, 1], (k // 3 + 0.5) * 0.2)


def test_the_free_surface_of_a_layer_is_flat_at_its_top_and_meets_both_walls() -> None:
    mesh = Mesh(dx=0.01, dy=0.01, nx=20, ny=10)
    alpha = np.zeros((10, 20))
    alpha[:4] = 1.0
    alpha[4] = 0.6  # the interface cell: the 0.5 contour lies between its centre and the next one's
    (line,) = free_surface(alpha.ravel(), mesh, BULK_ALPHA)
    assert line[:, 0].min() == 0.0 and line[:, 0].max() == pytest.approx(0.2)
    np.testing.assert_allclose(line[:, 1], 0.045 + 0.01 * 0.1 / 0.6)


@pytest.mark.openfoam
def test_post_writes_every_time_with_its_fields_and_surface(tmp_path: Path, library: Path) -> None:
    import meshio
    from fluidfoam import readscalar, readvector

    scene = load_scene(preset="case-i", overrides=TINY)
    case = tmp_path / "c"
    write_case(scene, case, library)
    with pytest.raises(RunFailed, match="creeping"):  # a 0.1 s run ends before rest, as meant
        run_case(case, report=lambda m: None)
    post_process(case, report=lambda m: None)
    vtk = case / "post" / "vtk"
    times = written_times(case)
    pvd = (vtk / "fields.pvd").read_text()
    assert [float(t) for t in re.findall(r'timestep="([^"]+)"', pvd)] == [float(t) for t in times]
    mesh = read_case(case).mesh
    for k, name in enumerate(times):
        fields = meshio.read(vtk / f"fields_{k:04d}.vtu")
        assert len(fields.cells_dict["quad"]) == mesh.cells
        alpha = fields.cell_data["alpha.grains"][0]
        np.testing.assert_allclose(alpha, readscalar(str(case), name, "alpha.grains", verbose=False), atol=1e-6)
        if name != "0":
            u = readvector(str(case), name, "U", verbose=False).T
            np.testing.assert_allclose(fields.cell_data["U"][0], u, rtol=1e-6, atol=1e-7)
        # The grain volume from the exported cells is the pile's (float32 values, to 1e-5).
        assert float(np.sum(alpha.astype(float)) * mesh.dx * mesh.dy) == pytest.approx(0.02, rel=1e-3)
        surface = meshio.read(vtk / f"surface_{k:04d}.vtu")
        assert len(surface.cells_dict["line"]) > 10
    # At t = 0 the free surface is the initial rectangle: the top at H, the side at L.
    start = meshio.read(vtk / "surface_0000.vtu").points
    top = start[start[:, 0] < 0.15]
    side = start[(start[:, 1] > 0.02) & (start[:, 1] < 0.08)]
    np.testing.assert_allclose(top[:, 1], 0.10, atol=0.5 * mesh.dy)
    np.testing.assert_allclose(side[:, 0], 0.20, atol=0.5 * mesh.dx)
