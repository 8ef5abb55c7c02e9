"""A preset's case written, run with the real solver and post-processed, as the solver tests need it."""

from __future__ import annotations

from pathlib import Path

from foampile.case import write_case
from foampile.results import Summary, post_process
from foampile.run import RunRecord, run_case
from foampile.scene import load_scene


def run_preset(root: Path, library: Path, name: str, *overrides: str, preset: str = "case-i"
               ) -> tuple[Path, RunRecord, Summary]:
    """``root/name``, the preset with ``overrides``, run to its end and post-processed."""
    case = root / name
    write_case(load_scene(preset=preset, overrides=list(overrides)), case, library)
    record = run_case(case, report=lambda m: None)
    return case, record, post_process(case, report=lambda m: None)
