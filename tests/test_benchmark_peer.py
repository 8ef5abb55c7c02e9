"""benchmarks/peer.py's judgement, on made-up rows: each code's cheapest time-converged setting,
and issue 16's goal-3 verdict from the ratios (the runs themselves are the benchmark's)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import peer  # noqa: E402


def row(code: str, run: str, cpu: float, runout: float, height: float, **meta) -> dict:
    return {"code": code, "run": run, "cpu_median_s": cpu, "wall_median_s": 2 * cpu, "runout_m": runout,
            "height_m": height, "status": "at_rest" if code == "foampile" else "ok", **meta}


def peer_rows() -> list[dict]:
    return [row("OpenFOAM-muI", "peer default", 10, 0.49, 0.070, max_delta_t_s=None),
            row("OpenFOAM-muI", "peer 1e-3", 30, 0.465, 0.0765, max_delta_t_s=1e-3),
            row("OpenFOAM-muI", "peer 5e-4", 50, 0.464, 0.0785, max_delta_t_s=5e-4),
            row("OpenFOAM-muI", "peer 2.5e-4", 90, 0.464, 0.0790, max_delta_t_s=2.5e-4)]


def foampile_rows(cap: float, cpu: float, finer_height: float) -> list[dict]:
    return [row("foampile", f"fp {cap:g}", cpu, 0.451, 0.0740, viscosity_cap=cap, max_courant=0.5),
            row("foampile", f"fp {cap:g} x0.5", 2 * cpu, 0.451, finer_height, viscosity_cap=cap, max_courant=0.25)]


def test_each_code_is_judged_against_its_own_smallest_step() -> None:
    rows = peer_rows()
    cheapest, finest = peer.time_ladder(rows, lambda r: r["max_delta_t_s"] or float("inf"))
    assert finest["run"] == "peer 2.5e-4"
    assert cheapest["run"] == "peer 5e-4"  # 1e-3's height is 3.2 % off; the default's 11 %
    assert [r["time_converged"] for r in rows] == [False, False, True, True]
    assert peer.convergence(rows[3]) == "finest" and peer.convergence(rows[0]) == "no"


def test_the_goal_needs_a_shown_convergence_and_both_ratios(monkeypatch: pytest.MonkeyPatch) -> None:
    cheap_converged = foampile_rows(2, 8, 0.0745)  # 0.8x the default, 0.16x the peer's 5e-4
    too_dear = foampile_rows(100, 12, 0.0742)  # converged, but 1.2x the default
    unshown = foampile_rows(1000, 4, 0.0800)  # only the finest is "converged": not shown
    rows = peer_rows() + cheap_converged + too_dear + unshown
    monkeypatch.setattr(peer, "GOAL_CAPS", (2.0, 100.0, 1000.0))
    verdicts = peer.compare(rows, 0.005)
    assert [v.split(":")[1].split("(")[0].strip() for v in verdicts] == ["met", "NOT met", "NOT met"]
    assert "not shown converged" in verdicts[2]
    assert cheap_converged[0]["cpu_vs_peer_default"] == pytest.approx(0.8)
    assert cheap_converged[0]["cpu_vs_peer_converged"] == pytest.approx(0.16)
    assert cheap_converged[0]["peer_converged_setting"] == "peer 5e-4"


def test_an_option_is_given_once_or_once_per_case() -> None:
    assert peer.per_case(["1e-3,5e-4"], 2, "--peer-steps") == [[1e-3, 5e-4], [1e-3, 5e-4]]
    assert peer.per_case(["1", "1,0.5"], 2, "--courant") == [[1.0], [1.0, 0.5]]
    with pytest.raises(ValueError, match="once per --peer-case"):
        peer.per_case(["1", "2", "3"], 2, "--caps")
