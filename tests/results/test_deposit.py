"""The deposit's measures as pure functions: the share of the grains in the film beyond the runout."""

from __future__ import annotations

import numpy as np
import pytest

from foampile.results.deposit import column_centres, runout, tail_fraction
from foampile.scene import load_scene, mesh_for


def test_the_tail_is_the_share_of_the_grains_beyond_the_runout() -> None:
    mesh = mesh_for(load_scene(preset="case-i", overrides=["numerics.cell_size=0.01"]))
    x = column_centres(mesh)
    h = np.where(x < 0.2, 0.05, 0.0)
    assert tail_fraction(x, h, runout(x, h, 0.001), mesh) == 0.0  # a deposit that ends at its front
    film = np.where((x > 0.25) & (x < 0.3), 0.0005, 0.0)  # thinner than the 1 mm threshold
    h_film = h + film
    front = runout(x, h_film, 0.001)
    assert front < 0.21  # the film does not count in the runout ...
    assert tail_fraction(x, h_film, front, mesh) == pytest.approx(film.sum() / h_film.sum())  # ... but is told
    assert tail_fraction(x, np.zeros_like(x), 0.0, mesh) == 0.0
