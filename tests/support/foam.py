"""OpenFOAM files as the tests write and inspect them: the text forms of a hand-made case, a
patch's values, a field replaced. The product reads and writes through ``foampile.openfoam.files``;
these build on it where they can."""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from foampile.errors import FoampileError
from foampile.openfoam import files
from foampile.openfoam.tools import die_with_parent, tool_env

_HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    object      {obj};
}}
"""


def foam_file(cls: str, obj: str, body: str) -> str:
    """A whole OpenFOAM file: the FoamFile header, then ``body``."""
    return _HEADER.format(cls=cls, obj=obj) + "\n" + body.strip("\n") + "\n"


def nonuniform_list(kind: str, values: Sequence[str]) -> str:
    """A ``nonuniform List<kind>`` laid out as OpenFOAM writes it (fluidfoam's reader expects that)."""
    return f"nonuniform List<{kind}> \n{len(values)}\n(\n" + "\n".join(values) + "\n)\n"


def parse_dictionary_text(text: str) -> dict[str, Any]:
    """The entries of a dictionary given as text (a rendered file, say), as ``files.read_dictionary`` gives them."""
    with tempfile.TemporaryDirectory(prefix="foampile-dict-") as folder:
        path = Path(folder) / "dictionary"
        path.write_text(text)
        return files.read_dictionary(path)


def patch_values(case: Path, time_name: str, field: str, patch: str) -> np.ndarray:
    """The ``value`` entry of one patch of a written field: shape (n,) or (n, 3), one row if uniform.

    Read through PyFoam (``whole_lists``): fluidfoam returns nothing for the short inline form
    OpenFOAM writes for small patches, ``value nonuniform List<vector> 2((1 0 0) (1 0 0));``.
    """
    path = Path(case) / time_name / field
    boundary = files.read_dictionary(path, whole_lists=True)["boundaryField"]
    if patch not in boundary:
        raise FoampileError(f"{path} has no patch {patch}")
    if "value" not in boundary[patch]:
        raise FoampileError(f"patch {patch} of {path} has no value")
    value = boundary[patch]["value"]
    data = value.val if hasattr(value, "val") else value  # a PyFoam Field: uniform or a list
    items = data if isinstance(data, list) else [data]
    # PyFoam's Vector holds its three components in .vals; a scalar is a float.
    return np.array([list(v.vals) if hasattr(v, "vals") else float(v) for v in items], dtype=float)


def set_internal_field(path: Path, kind: str, values: Sequence[Any]) -> None:
    """Replace a field file's ``internalField`` with non-uniform ``values`` (kind: scalar or vector),
    laid out as OpenFOAM writes it: fluidfoam reads only OpenFOAM's layout."""
    if kind == "vector":
        items = ["(" + " ".join(files.foam_number(c) for c in v) + ")" for v in values]
    else:
        items = [files.foam_number(v) for v in values]
    files.set_entries(Path(path), {"internalField": nonuniform_list(kind, items).rstrip("\n")})


def mesh_cell_centres(case: Path) -> np.ndarray:
    """The mesh's cell centres as (cells, 3), read from constant/polyMesh."""
    return files.cell_centres(case)


def start_tool(case_dir: Path, args: list[str], log_name: str | None = None) -> subprocess.Popen[bytes]:
    """A tool in the background, its output to ``log.<tool>``: for a test that watches the case
    while the tool runs (and stops it with ``foampile.openfoam.tools.stop``)."""
    case_dir = Path(case_dir)
    with open(case_dir / (log_name or f"log.{args[0]}"), "w") as log:
        return subprocess.Popen(
            args, cwd=case_dir, env=tool_env(case_dir), stdout=log, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL, start_new_session=True, preexec_fn=die_with_parent,
        )
