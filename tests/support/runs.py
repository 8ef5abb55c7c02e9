"""A scene's case written, run with the real solver and post-processed, as the solver tests need it."""

from __future__ import annotations

from pathlib import Path

from foampile.case import write_case
from foampile.results import Summary, post_process
from foampile.run import RunRecord, run_case
from foampile.scene import Scene, load_scene

# OpenFOAM-muI's tutorial column made 2D (issue 11's comparison; benchmark 8).
PEER_SCENE = Path(__file__).resolve().parents[2] / "benchmarks" / "scenes" / "peer-2d.toml"


def run_preset(root: Path, library: Path, name: str, *overrides: str, preset: str = "case-i"
               ) -> tuple[Path, RunRecord, Summary]:
    """``root/name``, the preset with ``overrides``, run to its end and post-processed."""
    return _run(root / name, library, load_scene(preset=preset, overrides=list(overrides)))


def run_scene_file(root: Path, library: Path, name: str, scene_file: Path, *overrides: str
                   ) -> tuple[Path, RunRecord, Summary]:
    """``root/name``, the scene file with ``overrides``, run to its end and post-processed."""
    return _run(root / name, library, load_scene(scene_file, overrides=list(overrides)))


def _run(case: Path, library: Path, scene: Scene) -> tuple[Path, RunRecord, Summary]:
    write_case(scene, case, library)
    record = run_case(case, report=lambda m: None)
    return case, record, post_process(case, report=lambda m: None)
