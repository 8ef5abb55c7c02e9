"""Benchmark 4: the solver settings that matter, each timed to rest with its answer.

    python benchmarks/solver_settings.py [--preset case-i] [--repeats 3]

From the preset's defaults, one setting is changed at a time (velocity solver, pressure solver,
pressure correctors, momentum predictor, write interval); each variant runs to rest --repeats
times. Printed: median wall time, runout and final height against the defaults; appended to
results/solver_settings.csv. The defaults in templates/system/fvSolution are the first row.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
from pathlib import Path

from _common import render, set_entries, append

from foampile.post import post_process
from foampile.runner import RunFailed, run_case

GAMG = "{ solver GAMG; smoother DIC; tolerance 1e-07; relTol 0.05; }"
GAMG_FINAL = "{ solver GAMG; smoother DIC; tolerance 1e-07; relTol 0; }"
# foamDictionary cannot address the regex key "U.*": that one is edited as text.
KRYLOV_U = "solver          PBiCGStab;\n        preconditioner  DILU;"
GAUSS_SEIDEL_U = "solver          smoothSolver;\n        smoother        symGaussSeidel;"

Edits = dict[str, dict[str, str]]
VARIANTS: dict[str, tuple[Edits, dict[str, tuple[str, str]], list[str]]] = {
    "defaults (U PBiCGStab+DILU, p_rgh PCG+DIC, 3 correctors, predictor on, write 0.05 s)": ({}, {}, []),
    "U smoothSolver symGaussSeidel": ({}, {"system/fvSolution": (KRYLOV_U, GAUSS_SEIDEL_U)}, []),
    "p_rgh GAMG": ({"system/fvSolution": {"solvers.p_rgh": GAMG, "solvers.p_rghFinal": GAMG_FINAL}}, {}, []),
    "2 pressure correctors": ({"system/fvSolution": {"PIMPLE.nCorrectors": "2"}}, {}, []),
    "momentum predictor off": ({"system/fvSolution": {"PIMPLE.momentumPredictor": "no"}}, {}, []),
    "write every 0.01 s": ({}, {}, ["numerics.write_interval=0.01"]),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="case-i")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp, open(os.devnull, "w") as quiet:
        for n, (label, (edits, replacements, overrides)) in enumerate(VARIANTS.items()):
            walls, summary, status = [], None, "at_rest"
            for repeat in range(args.repeats):
                case = render(Path(tmp) / f"v{n}-{repeat}", args.preset, overrides)
                for dictionary, entries in edits.items():
                    set_entries(case, dictionary, entries)
                for dictionary, (old, new) in replacements.items():
                    path = case / dictionary
                    text = path.read_text()
                    assert old in text, f"{dictionary} no longer holds {old!r}"
                    path.write_text(text.replace(old, new))
                try:
                    record = run_case(case, report=lambda m: None, progress_stream=quiet)
                    walls.append(record.wall_time_s)
                    summary = post_process(case, report=lambda m: None)
                except RunFailed as failed:
                    status = failed.record.status
                    walls.append(failed.record.wall_time_s)
            row = {"preset": args.preset, "variant": label, "status": status,
                   "median_wall_s": round(statistics.median(walls), 2),
                   "runout_m": round(summary["runout_m"], 4) if summary else "",
                   "final_height_m": round(summary["final_height_m"], 4) if summary else "",
                   "t_rest_s": summary["t_final_s"] if summary else ""}
            rows.append(row)
            print(row, flush=True)
    base = rows[0]
    for row in rows[1:]:
        if row["runout_m"] != "":
            print(f"{row['variant']}: wall x{row['median_wall_s'] / base['median_wall_s']:.2f},"
                  f" runout {100 * (row['runout_m'] / base['runout_m'] - 1):+.1f} %,"
                  f" final height {100 * (row['final_height_m'] / base['final_height_m'] - 1):+.1f} %")
    print("appended to", append("solver_settings", rows))


if __name__ == "__main__":
    main()
