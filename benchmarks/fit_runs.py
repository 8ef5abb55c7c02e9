"""Benchmark 6: how many runs a fit needs, against a plain sweep of the same accuracy.

    python benchmarks/fit_runs.py [--work DIR] [--jobs 1]

On Case I at 10 mm cells (written every 0.2 s), with the runout of a run at phi = 37 deg as the
target (the known answer):

1. `foampile fit --target runout_m=R --vary grains.friction_angle=28:42` at its defaults (tolerance
   0.25 deg, budget 12): its runs and its error |phi - 37|;
2. a plain sweep of the same bounds whose best point is as sure to be as close: a grid can only
   promise half its spacing, so 0.25 deg needs a spacing of 0.5 deg, 28 runs (the middles of 28
   equal parts of the bounds); the sweep is run and its best point (least misfit) and error measured;
3. two keys, phi and alpha, on that run's deposit with 2 % noise (tolerances 1 deg and 0.3 Pa s):
   the fit's runs, against the grid of spacing twice each tolerance (counted, not run);
4. without OpenFOAM: the two-key searches on model misfits shaped like a deposit's (a noise floor
   plus a rounded cone, 20 random minima, two correlations, two sets of tolerances), both from the
   same five first points: median runs to the tolerance, and how often the best value after 12
   runs is within 2 tolerances, for Nelder-Mead and COBYQA.

Prints the figures and appends them to results/fit_runs.csv.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
from _common import append
from scipy.optimize import minimize

SCENE = ["--preset", "case-i", "--set", "numerics.cell_size=0.01", "--set", "numerics.write_interval=0.2"]
PHI, TRUE_PHI, LOW, HIGH, TOLERANCE = "grains.friction_angle", 37.0, 28.0, 42.0, 0.25


def foampile(*args: str) -> float:
    """Run one foampile command; its wall time [s]."""
    started = time.monotonic()
    subprocess.run([sys.executable, "-m", "foampile", *args], check=True, capture_output=True, text=True)
    return time.monotonic() - started


def summary(case: Path) -> dict:
    return json.loads((case / "post" / "summary.json").read_text())


def one_key(work: Path, jobs: str) -> list[dict]:
    reference = work / "phi37"
    foampile("setup", *SCENE, "--set", f"{PHI}={TRUE_PHI}", str(reference))
    foampile("run", str(reference))
    foampile("post", str(reference))
    runout = summary(reference)["runout_m"]
    fit = work / "fit"
    foampile("fit", *SCENE, "--target", f"runout_m={runout!r}", "--vary", f"{PHI}={LOW:g}:{HIGH:g}", "--jobs", jobs, str(fit))
    record = json.loads((fit / "fit.json").read_text())
    fit_error = float(abs(record["best"][PHI] - TRUE_PHI))
    # The middles of equal parts of the bounds, as the fit's coarse sweep places its points: none
    # falls on the answer by luck, and none is nearer a bound than half the spacing.
    spacing = 2 * TOLERANCE
    count = round((HIGH - LOW) / spacing)
    values = [round(LOW + (i + 0.5) * spacing, 6) for i in range(count)]
    sweep = work / "sweep"
    sweep_wall = foampile("sweep", *SCENE, "--vary", f"{PHI}=" + ",".join(f"{v:g}" for v in values), "--jobs", jobs,
                          str(sweep))
    misfits = {v: abs(summary(sweep / f"friction_angle={v:g}")["runout_m"] / runout - 1) for v in values}
    sweep_best = min(misfits, key=misfits.get)  # type: ignore[arg-type]
    return [
        {"method": "fit, one key (target runout)", "runs": record["runs"], "tolerance": TOLERANCE,
         "best": record["best"][PHI], "error": round(fit_error, 4), "stopped": record["stopped"],
         "wall_s": round(record["wall_time_s"], 1)},
        {"method": f"plain sweep, spacing {spacing:g} deg", "runs": len(values), "tolerance": spacing / 2,
         "best": float(sweep_best), "error": round(abs(sweep_best - TRUE_PHI), 4), "stopped": "",
         "wall_s": round(sweep_wall, 1)},
    ]


def two_keys(work: Path, jobs: str) -> list[dict]:
    from foampile.results import read_final_profile

    x, h = read_final_profile(work / "phi37")
    noisy = h * (1 + 0.02 * np.random.default_rng(18).standard_normal(h.size))
    deposit = work / "deposit.csv"
    deposit.write_text("# citation: foampile, Case I at 10 mm, phi = 37 deg, 2 % noise (benchmarks/fit_runs.py)\n"
                       "x_m,h_m\n" + "".join(f"{float(a)!r},{max(float(b), 0.0)!r}\n" for a, b in zip(x, noisy)))
    fit = work / "fit2"
    tolerances = {PHI: 1.0, "rheology.alpha": 0.3}
    spans = {PHI: HIGH - LOW, "rheology.alpha": 4.8}
    foampile("fit", *SCENE, "--experiment", str(deposit), "--vary", f"{PHI}={LOW:g}:{HIGH:g}",
             "--vary", "rheology.alpha=0.2:5", *(w for k, t in tolerances.items() for w in ("--tolerance", f"{k}={t:g}")),
             "--max-runs", "30", "--jobs", jobs, str(fit))
    record = json.loads((fit / "fit.json").read_text())
    grid = math.prod(math.ceil(spans[k] / (2 * t)) + 1 for k, t in tolerances.items())
    inside = all(record["interval"][k][0] <= v <= record["interval"][k][1] for k, v in ((PHI, TRUE_PHI), ("rheology.alpha", 1.0)))
    return [
        {"method": "fit, two keys (phi, alpha; noisy profile)", "runs": record["runs"], "tolerance": "1 deg, 0.3 Pa s",
         "best": " ".join(f"{record['best'][k]:g}" for k in tolerances), "error": f"truth in the intervals: {inside}",
         "stopped": record["stopped"], "wall_s": round(record["wall_time_s"], 1)},
        {"method": "plain grid, spacing 2 tolerances per key (counted)", "runs": grid, "tolerance": "1 deg, 0.3 Pa s",
         "best": "", "error": "", "stopped": "", "wall_s": ""},
    ]


def model_searches() -> list[dict]:
    """The two-key methods on model misfits: no runs, only how many evaluations each needs."""
    warnings.filterwarnings("ignore")
    low, high = np.array([28.0, 0.2]), np.array([42.0, 5.0])
    rows = []
    for scale, correlation in itertools.product((np.array([1.0, 0.3]), np.array([0.25, 0.1])), (0.0, 0.5)):
        rng = np.random.default_rng(1)
        truths = [np.array([rng.uniform(31, 39), rng.uniform(0.5, 4)]) for _ in range(20)]
        for method in ("Nelder-Mead", "COBYQA"):
            runs, close = [], 0
            for truth in truths:
                def misfit(x: np.ndarray) -> float:
                    d = (x - truth) / (high - low)
                    return 0.014 + math.sqrt(1e-5 + (0.15 * (d[0] + correlation * d[1])) ** 2 + (0.12 * d[1]) ** 2)

                seen: dict[tuple, float] = {}

                def f(u: np.ndarray) -> float:
                    key = tuple(np.round((low + u * scale) / (scale / 10)).astype(int))
                    if key not in seen:
                        seen[key] = misfit(np.array(key) * scale / 10)
                    return seen[key]

                upper = (high - low) / scale
                centre, radius = upper / 2, upper.min() / 4
                if method == "COBYQA":
                    minimize(f, centre, method="COBYQA", bounds=list(zip([0, 0], upper)),
                             options={"initial_tr_radius": radius, "final_tr_radius": 1.0, "maxfev": 500})
                else:  # from the same five points: the best and its two neighbours as the simplex
                    start = [centre] + [centre + s * radius * np.eye(2)[i] for i in range(2) for s in (1, -1)]
                    values = [f(p) for p in start]
                    best = int(np.argmin(values))
                    others = sorted((i for i in range(5) if i != best), key=lambda i: values[i])[:2]
                    simplex = np.array([start[best], start[others[0]], start[others[1]]])
                    minimize(f, simplex[0], method="Nelder-Mead", bounds=list(zip([0, 0], upper)),
                             options={"initial_simplex": simplex, "xatol": 1.0, "fatol": math.inf, "maxfev": 500})
                runs.append(len(seen))
                first = list(seen.items())[:12]
                best12 = np.array(min(first, key=lambda item: item[1])[0]) * scale / 10
                close += bool(np.all(np.abs(best12 - truth) <= 2 * scale))
            rows.append({"method": f"model misfit, {method}, correlation {correlation:g}", "runs": statistics.median(runs),
                         "tolerance": f"{scale[0]:g} deg, {scale[1]:g} Pa s", "best": "", "error": f"within 2 tolerances after 12 runs: {close}/20",
                         "stopped": "", "wall_s": ""})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--work", type=Path, default=None, help="keep the runs in this folder (default: a temporary one)")
    parser.add_argument("--jobs", default="1", help="cases at a time (the machine is shared: 1 or 2)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        rows = model_searches()
        for row in rows:
            print(row, flush=True)
        for part in (one_key, two_keys):
            for row in part(work, args.jobs):
                rows.append(row)
                print(row, flush=True)
    print("appended to", append("fit_runs", rows))


if __name__ == "__main__":
    main()
