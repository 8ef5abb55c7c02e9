"""Where the package's non-Python files are: the jinja2 templates and the C++ sources.

In a source checkout (or an editable install) they sit at the top of the repository; a wheel
carries them inside the package under ``_data/`` (see ``pyproject.toml``).
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent


def _data_dir(name: str) -> Path:
    for candidate in (_PACKAGE_DIR / "_data" / name, _PACKAGE_DIR.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"foampile installation is incomplete: no '{name}' folder beside the package")


def templates_dir() -> Path:
    """The folder of jinja2 templates that make an interFoam case."""
    return _data_dir("templates")


def openfoam_src_dir() -> Path:
    """The folder of the C++ viscosity library (OpenFOAM layout, with Make/files and Make/options)."""
    return _data_dir("openfoam_src")
