"""Scene -> an ordinary interFoam case folder, rendered from the jinja2 templates in ``templates/``.

The case is complete on its own: ``Allrun`` runs it with plain OpenFOAM commands, ``case.foam``
lets ParaView open it, and ``scene.toml`` (plus ``scene.json``, machine-readable) records the
scene it came from so that ``run`` and ``post`` need nothing else.
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import tempfile
from pathlib import Path
from typing import Any

import jinja2

from . import __version__
from .config import GRAVITY, Scene, scene_from_dict, scene_to_dict
from .domain import mesh_for, resolve
from .errors import FoampileError
from .resources import templates_dir

PHASE_NAME = "grains"
ALPHA_FIELD = f"alpha.{PHASE_NAME}"
SCENE_FILE = "scene.json"
SCENE_TOML = "scene.toml"


def _environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir())),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=False,
        autoescape=False,
    )


def render_context(scene: Scene, library: Path) -> dict[str, Any]:
    """Every value the templates use, computed once from the scene."""
    mesh = mesh_for(scene)
    resolved = resolve(scene)
    # A first step well inside the Courant limit; the adaptive step takes over at once.
    initial_delta_t = 0.05 * min(mesh.dx, mesh.dy) / (GRAVITY * scene.pile.height) ** 0.5
    return {
        "foampile_version": __version__,
        "scene": scene,
        "walls": scene.walls,
        "mesh": mesh,
        "resolved": resolved,
        "library": str(library),
        "phase_name": PHASE_NAME,
        "alpha_field": ALPHA_FIELD,
        "gravity": GRAVITY,
        "air_kinematic_viscosity": scene.air.viscosity / scene.air.density,
        "initial_delta_t": f"{initial_delta_t:.3g}",
    }


def _template_names() -> list[str]:
    root = templates_dir()
    return sorted(
        str(p.relative_to(root)) for p in root.rglob("*") if p.is_file() and not p.name.startswith("_")
    )


def _case_file_name(template_name: str) -> str:
    # The phase field's template is named for the default phase.
    return template_name.replace("0/alpha.grains", f"0/{ALPHA_FIELD}")


def render_case(scene: Scene, library: Path) -> dict[str, str]:
    """The case's text files, {relative path: content}; pure (no file system writes)."""
    env = _environment()
    context = render_context(scene, library)
    files = {}
    for name in _template_names():
        template = env.get_template(name)
        files[_case_file_name(name)] = template.render(context, template_name=name)
    files[SCENE_FILE] = json.dumps(scene_to_dict(scene), indent=2) + "\n"
    files[SCENE_TOML] = scene_to_toml(scene)
    files["case.foam"] = ""
    return files


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    return json.dumps(str(value))  # a TOML basic string is a JSON string for our plain text


def scene_to_toml(scene: Scene) -> str:
    """The scene as a TOML file that ``foampile setup`` reads back to the same scene."""
    data = scene_to_dict(scene)
    lines = [f"# foampile {__version__}: the scene this case was rendered from", ""]
    tables = []
    for key, value in data.items():
        if isinstance(value, dict):
            tables.append((key, value))
        else:
            lines.append(f"{key} = {_toml_value(value)}")
    for key, table in tables:
        lines += ["", f"[{key}]"] + [f"{k} = {_toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def write_case(scene: Scene, case_dir: Path, library: Path, *, force: bool = False) -> Path:
    """Render the case into ``case_dir``; refuses an existing folder unless ``force``.

    The case is written to a sibling temporary folder and renamed into place, so an interrupted
    setup leaves either the old folder or a complete new one.
    """
    case_dir = Path(case_dir)
    if case_dir.exists() and not force:
        raise FoampileError(f"{case_dir} exists: choose another folder or pass --force to replace it")
    files = render_case(scene, library)
    case_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{case_dir.name}.", dir=case_dir.parent))
    try:
        for name, text in files.items():
            path = staging / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        allrun = staging / "Allrun"
        allrun.chmod(allrun.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
        if case_dir.exists():
            old = case_dir.with_name(f".{case_dir.name}.replaced")
            if old.exists():
                shutil.rmtree(old)
            os.replace(case_dir, old)
            os.replace(staging, case_dir)
            shutil.rmtree(old)
        else:
            os.replace(staging, case_dir)
    finally:
        if staging.exists():
            shutil.rmtree(staging)
    return case_dir


def written_times(case_dir: Path, field: str | None = None) -> list[str]:
    """The case's written time folders as named, in time order: those of processor0 when the case is
    decomposed (a parallel run writes there), and only those holding ``field`` if one is given."""
    case_dir = Path(case_dir)
    root = case_dir / "processor0" if (case_dir / "processor0").is_dir() else case_dir
    names = []
    for entry in root.iterdir():
        try:
            float(entry.name)
        except ValueError:
            continue
        if entry.is_dir() and (field is None or (entry / field).is_file()):
            names.append(entry.name)
    return sorted(names, key=float)


def read_case_scene(case_dir: Path) -> Scene:
    """The scene a case was rendered from."""
    path = Path(case_dir) / SCENE_FILE
    if not path.is_file():
        raise FoampileError(f"{case_dir} is not a foampile case (no {SCENE_FILE}): run `foampile setup` first")
    return scene_from_dict(json.loads(path.read_text()))
