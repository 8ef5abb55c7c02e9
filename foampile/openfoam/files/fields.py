"""Cell fields, read through fluidfoam: serial and decomposed cases alike, some fifty times faster
than PyFoam on field values."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from ...errors import FoampileError
from .dictionaries import read_header
from .layout import data_root


def _fluidfoam(what: str, path: Path, read: Callable[[], Any]) -> np.ndarray:
    """Run one fluidfoam reader; any failure becomes a FoampileError naming the file.

    fluidfoam trusts its input: a damaged file gives an IndexError, a ValueError from numpy, or a
    message on stdout and ``sys.exit(1)``. What it prints is kept off the user's screen and
    quoted in the error instead.
    """
    printed = io.StringIO()
    try:
        with contextlib.redirect_stdout(printed):
            return np.asarray(read(), dtype=float)
    except (Exception, SystemExit) as error:
        said = " ".join(printed.getvalue().split()) if isinstance(error, SystemExit) else ""
        # Some of fluidfoam's messages are tuples of strings: ValueError("No ", path, " directory in ", ...).
        args = error.args if error.args and all(isinstance(a, str) for a in error.args) else (str(error),)
        detail = re.sub(r"\x1b\[[0-9;]*m", "", said) or " ".join("".join(args).split()) or type(error).__name__
        raise FoampileError(f"{path} is not a readable OpenFOAM {what} ({detail[:200]})") from None


def read_scalar(case: Path, time_name: str, name: str) -> np.ndarray:
    from fluidfoam import readscalar  # imported here: it prints on import and is slow to load

    return _fluidfoam(f"scalar field at t = {time_name}", data_root(case) / time_name / name,
                      lambda: readscalar(str(case), time_name, name, verbose=False))


def read_vector(case: Path, time_name: str, name: str) -> np.ndarray:
    """A vector field as (cells, 3)."""
    from fluidfoam import readvector

    return _fluidfoam(f"vector field at t = {time_name}", data_root(case) / time_name / name,
                      lambda: readvector(str(case), time_name, name, verbose=False)).T


def field_classes(time_dir: Path) -> dict[str, str]:
    """{field name: volScalarField | volVectorField} for the cell fields written in one time folder."""
    found = {}
    for path in sorted(time_dir.iterdir()):
        if path.is_file() and not path.name.startswith("."):
            cls = str(read_header(path).get("class", ""))
            if cls in ("volScalarField", "volVectorField"):
                found[path.name] = cls
    return found


def read_cell_fields(
    case: Path, time_name: str, cells: int, names: Sequence[str] | None = None
) -> dict[str, np.ndarray]:
    """The cell fields of one time (all, or ``names``): scalars as (cells,), vectors as (cells, 3).

    A uniform field is expanded to every cell; a field of any other size than the mesh's is refused,
    naming its file.
    """
    classes = field_classes(data_root(case) / time_name)
    missing = [n for n in names or () if n not in classes]
    if missing:
        raise FoampileError(f"{case}: time {time_name} has no field {', '.join(missing)}")
    fields = {}
    for name, cls in classes.items():
        if names is not None and name not in names:
            continue
        scalar = cls == "volScalarField"
        values = read_scalar(case, time_name, name) if scalar else read_vector(case, time_name, name)
        count = values.size if scalar else values.size // 3
        if count not in (1, cells):
            raise FoampileError(
                f"{data_root(case) / time_name / name} holds {count} values for a mesh of {cells} cells"
            )
        fields[name] = np.broadcast_to(values, (cells,) if scalar else (cells, 3)).copy()
    return fields
