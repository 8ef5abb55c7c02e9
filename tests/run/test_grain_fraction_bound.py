"""The grain fraction's bound on a fine mesh (docs/model.md, "The grain fraction's bound").

The last pressure solve leaves a flux whose divergence goes with its tolerance, and MULES's
implicit predictor turns a flux that converges on a full cell into a grain fraction above 1. On
Case I at 1.25 mm, with GAMG as the momentum solve's preconditioner and the last pressure solve
at 1e-7 (DILU's tolerance), the grain fraction climbed to 1 + 1.0e-3 by t = 0.097 s and the run
stopped on the boundedness check; at 1e-8, the tolerance that preconditioner now resolves to,
it stays at 1 + 9e-5 (measured 2026-12-24). DILU at 1e-7 reaches 1 + 6.2e-4 by t = 0.12 s.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from foampile.openfoam import files
from support.runs import run_preset

pytestmark = pytest.mark.openfoam


def grain_fraction_peak(log: Path) -> float:
    """The largest grain fraction the solver reported after any step."""
    bounds = (files.parse_log_line(line) for line in log.read_text().splitlines())
    return max(parsed.values[1] for parsed in bounds if parsed is not None and parsed.kind == "phase_bounds")


def test_gamg_preconditioned_momentum_keeps_the_grain_fraction_bounded_at_1_25_mm(
    tmp_path: Path, library: Path
) -> None:
    case, record, _ = run_preset(
        tmp_path, library, "fine", "numerics.cell_size=0.00125", "numerics.velocity_preconditioner=GAMG",
        "numerics.stop_at=end_time", "numerics.end_time=0.11", "numerics.write_interval=0.11",
    )
    assert str(record.status) == "at_end_time", record.status
    assert grain_fraction_peak(case / "log.granularInterFoam") < 1 + 2e-4
