"""A scene's case written, run with the real solver and post-processed, as the solver tests need it."""

from __future__ import annotations

from pathlib import Path

from foampile.case import write_case
from foampile.results import Summary, post_process
from foampile.run import RunRecord, run_case
from foampile.scene import load_scene

# OpenFOAM-muI's tutorial column made 2D (issue 11's comparison; benchmark 8).
PEER_SCENE = Path(__file__).resolve().parents[2] / "benchmarks" / "scenes" / "peer-2d.toml"


def run_preset(root: Path, library: Path, name: str, *overrides: str, preset: str = "case-i",
               scene_file: Path | None = None) -> tuple[Path, RunRecord, Summary]:
    """``root/name``, the preset (or the scene file, if given) with ``overrides``, run to its end and
    post-processed."""
    case = root / name
    scene = load_scene(scene_file, overrides=list(overrides)) if scene_file else load_scene(
        preset=preset, overrides=list(overrides))
    write_case(scene, case, library)
    record = run_case(case, report=lambda m: None)
    return case, record, post_process(case, report=lambda m: None)
