"""Runout, final height and wall time of a preset at several cell sizes (serial, this machine).

    python benchmarks/resolution.py case-i 0.005 0.0035 0.0025 [--set KEY=VALUE ...]

Prints a table and appends one row per run to benchmarks/results/resolution.csv, with the date and
host, so that figures quoted in the docs can be traced to a run. A benchmark, not a test: nothing
here asserts a time.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import platform
import tempfile
from pathlib import Path

from foampile.case import write_case
from foampile.config import load_scene
from foampile.native import library_path
from foampile.post import post_process
from foampile.runner import run_case

RESULTS = Path(__file__).resolve().parent / "results" / "resolution.csv"
COLUMNS = ["date", "host", "preset", "overrides", "cell_size_m", "cells", "steps", "wall_time_s",
           "t_final_s", "at_rest", "runout_m", "final_height_m", "grain_volume_error"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("preset")
    parser.add_argument("cell_sizes", nargs="+", type=float)
    parser.add_argument("--set", action="append", default=[])
    args = parser.parse_args()
    library = library_path(report=lambda m: None)
    RESULTS.parent.mkdir(exist_ok=True)
    new = not RESULTS.exists()
    with open(RESULTS, "a", newline="") as stream, tempfile.TemporaryDirectory() as tmp:
        writer = csv.DictWriter(stream, COLUMNS)
        if new:
            writer.writeheader()
        print(f"{'cell [mm]':>9} {'cells':>7} {'steps':>6} {'wall [s]':>8} {'t [s]':>6} {'rest':>5}"
              f" {'runout [cm]':>11} {'h_inf [cm]':>10} {'dV/V':>9}")
        for cell in args.cell_sizes:
            scene = load_scene(preset=args.preset, overrides=[*args.set, f"numerics.cell_size={cell}"])
            case = write_case(scene, Path(tmp) / f"c{cell}", library)
            record = run_case(case, report=lambda m: None, progress_stream=open("/dev/null", "w"))
            s = post_process(case, report=lambda m: None)
            row = {
                "date": datetime.date.today().isoformat(), "host": platform.node(), "preset": args.preset,
                "overrides": " ".join(args.set), "cell_size_m": cell, "cells": s["cells"],
                "steps": record.steps, "wall_time_s": round(record.wall_time_s, 2), "t_final_s": s["t_final_s"],
                "at_rest": s["at_rest"], "runout_m": round(s["runout_m"], 5),
                "final_height_m": round(s["final_height_m"], 5), "grain_volume_error": f"{s['grain_volume_error']:.2e}",
            }
            writer.writerow(row)
            stream.flush()
            print(f"{cell * 1000:9.2f} {s['cells']:7d} {record.steps:6d} {record.wall_time_s:8.1f} {s['t_final_s']:6.3f}"
                  f" {str(s['at_rest']):>5} {s['runout_m'] * 100:11.2f} {s['final_height_m'] * 100:10.2f}"
                  f" {s['grain_volume_error']:9.1e}", flush=True)


if __name__ == "__main__":
    main()
