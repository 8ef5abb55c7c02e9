"""mu(I)'s front stops with its deposit (issue 23, goal 3; docs/model.md, "The interface, and the thin
tail"). OpenFOAM-muI's column made 2D (benchmarks/scenes/peer-2d.toml) at 10 mm cells, with the real
solver: the fraction of the grains lying more than 2 cm beyond the runout once the deposit is at rest.

With interFoam's mixing (rheology.interface_stress = mixture, mu(I)'s default before) a cell the
interface crosses carries alpha times the grains' stress, and a film thinner than a cell slides on
ahead of the deposit: 2.4 % of the grains at 10 mm (1.3 % at 5 mm, where it reached the far wall at
a smaller step). mu(I)'s "auto" interface, the grains' whole stress above a grain fraction of 0.1
(bulk), stops it: 0.6 % at 10 mm (0.2-0.3 % at 5 mm), measured 2026-12-24 at mu(I)'s Courant
number then, 0.25 (at its 0.177 since, at 10 mm: the bulk's 0.68 %, the mixture's 2.42 %).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from foampile.case import ALPHA_FIELD
from foampile.openfoam import files
from foampile.results import Summary
from foampile.run import Status
from support.runs import PEER_SCENE, run_scene_file

pytestmark = pytest.mark.openfoam

BEYOND = 0.02  # [m] how far past the runout a grain counts as the tail's


def share_2cm_beyond_runout(case: Path, summary: Summary) -> float:
    """The share of the grains (a plane, uniform mesh: of the summed grain fraction) beyond runout + 2 cm."""
    alpha = files.read_scalar(case, files.written_times(case)[-1], ALPHA_FIELD)
    x = files.cell_centres(case)[:, 0]
    return float(alpha[x > summary.runout_m + BEYOND].sum() / alpha.sum())


def run_peer(root: Path, library: Path, name: str, *overrides: str) -> tuple[Path, Summary]:
    case, record, summary = run_scene_file(root, library, name, PEER_SCENE, "numerics.cell_size=0.01", *overrides)
    assert record.status == Status.AT_REST
    return case, summary


def test_mu_i_leaves_no_thin_tail_and_the_mixture_did(tmp_path: Path, library: Path) -> None:
    case, default = run_peer(tmp_path, library, "default")
    assert share_2cm_beyond_runout(case, default) < 0.01  # measured 0.68 % (0.61 % at Courant 0.25)
    case, mixture = run_peer(tmp_path, library, "mixture", "rheology.interface_stress=mixture")
    assert share_2cm_beyond_runout(case, mixture) > 0.015  # measured 2.42 % (2.39 %)
    assert mixture.runout_m > default.runout_m  # the film drags the runout on: 48.0 against 44.4 cm
    # post's own measure, the share beyond the runout itself, tells the two apart as well
    assert mixture.tail_fraction is not None and default.tail_fraction is not None
    assert mixture.tail_fraction > 2 * default.tail_fraction
    assert np.isclose(mixture.final_height_m, default.final_height_m, rtol=0.03)  # the pile's top is the law's
