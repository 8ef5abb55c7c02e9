"""The grain fraction's bound on a fine mesh (docs/model.md, "The grain fraction's bound").

The last pressure solve leaves a flux whose divergence goes with its tolerance, and MULES's
implicit predictor turns a flux that converges on a full cell into a grain fraction above 1. On
Case I at 1.25 mm, with GAMG as the momentum solve's preconditioner and the last pressure solve
at 1e-7 (DILU's tolerance), the grain fraction climbed to 1 + 1.0e-3 by t = 0.097 s and the run
stopped on the boundedness check; at 1e-8, the tolerance that preconditioner now resolves to,
it stays at 1 + 9e-5 (measured 2026-12-24). DILU at 1e-7 reaches 1 + 6.2e-4 by t = 0.12 s.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from foampile.openfoam import files
from foampile.run import RunFailed
from support.runs import run_preset

pytestmark = pytest.mark.openfoam


def test_gamg_preconditioned_momentum_keeps_the_grain_fraction_bounded_at_1_25_mm(
    tmp_path: Path, library: Path
) -> None:
    case, record, _ = run_preset(
        tmp_path, library, "fine", "numerics.cell_size=0.00125", "numerics.velocity_preconditioner=GAMG",
        "numerics.stop_at=end_time", "numerics.end_time=0.11", "numerics.write_interval=0.11",
    )
    assert str(record.status) == "at_end_time", record.status
    assert files.grain_fraction_peak(case / "log.granularInterFoam") < 1 + 2e-4


def test_the_overshoot_control_keeps_a_loose_last_pressure_solve_bounded(tmp_path: Path, library: Path) -> None:
    """numerics.max_step_overshoot: the last pressure solve goes on, ten times tighter, in the steps
    whose flux would take a full cell's grain fraction above 1 by more than the bound. Case I at
    2.5 mm with that solve at 1e-6 and nothing else passes the bound within 20 steps (measured
    2026-12-25: 1 + 1.75e-3 at t = 0.023 s); from the same 1e-6, with the bound 1e-5, it rises by
    less than a tenth of the bound's margin (1e-3) through the first 0.06 s, where the rise forms
    (1 + 4.8e-5 over its whole run to rest, against the default's 1 + 2.5e-4)."""
    first_steps = ["numerics.cell_size=0.0025", "numerics.stop_at=end_time", "numerics.end_time=0.06",
                   "numerics.write_interval=0.06"]
    with pytest.raises(RunFailed) as failed:
        run_preset(tmp_path, library, "loose", *first_steps, "numerics.final_pressure_tolerance=1e-6")
    assert str(failed.value.record.status) == "diverged", failed.value.record.reason

    case, record, _ = run_preset(tmp_path, library, "controlled", *first_steps, "numerics.max_step_overshoot=1e-5")
    assert str(record.status) == "at_end_time", record.status
    log = case / "log.granularInterFoam"
    assert files.grain_fraction_peak(log) < 1 + 1e-4
    reported = re.findall(r"^Step overshoot: \S+ \(last pressure solve to (\S+)\)", log.read_text(), re.M)
    tolerances = {float(tolerance) for tolerance in reported}
    assert min(tolerances) < 1e-6  # it tightened where it had to
