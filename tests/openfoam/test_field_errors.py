"""fluidfoam trusts its input: a damaged field gives an IndexError, a numpy ValueError or even
``sys.exit``. Every failure of a field or mesh read is one FoampileError naming the file and time."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from foampile.errors import FoampileError
from foampile.openfoam import files
from support.foam import foam_file, nonuniform_list

ALPHA = "alpha.grains"


def field(case: Path, text_of_internal_field: str, name: str = ALPHA) -> Path:
    body = f"dimensions [0 0 0 0 0 0 0];\ninternalField {text_of_internal_field};\nboundaryField\n{{\n}}\n"
    path = case / "0.1" / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(foam_file("volScalarField", name, body))
    return path


def test_a_good_field_is_read(tmp_path: Path) -> None:
    field(tmp_path, nonuniform_list("scalar", ["0", "1", "0.5"]))
    np.testing.assert_array_equal(files.read_scalar(tmp_path, "0.1", ALPHA), [0, 1, 0.5])


@pytest.mark.parametrize("internal", [
    "hello world",  # text where the values should be
    "nonuniform List<scalar> \n3\n(\n(1 2)\n(a b c)\n)\n",
    "nonuniform List<scalar> \nfive\n(\n1\n)\n",
])
def test_a_field_holding_text_is_one_line_naming_file_and_time(tmp_path: Path, internal: str) -> None:
    path = field(tmp_path, internal)
    with pytest.raises(FoampileError) as error:
        files.read_scalar(tmp_path, "0.1", ALPHA)
    message = str(error.value)
    assert "\n" not in message
    assert message.startswith(f"{path} is not a readable OpenFOAM scalar field at t = 0.1 (")


@pytest.mark.parametrize("content", ["", "\x00\x01\x02"])
def test_an_empty_or_binary_field_is_one_line(tmp_path: Path, content: str) -> None:
    path = tmp_path / "0.1" / "U"
    path.parent.mkdir(parents=True)
    path.write_text(content)
    with pytest.raises(FoampileError, match=f"^{path} is not a readable OpenFOAM vector field at t = 0.1"):
        files.read_vector(tmp_path, "0.1", "U")


def test_fluidfoams_sys_exit_becomes_an_error_with_what_it_printed(tmp_path: Path,
                                                                    monkeypatch: pytest.MonkeyPatch,
                                                                    capsys: pytest.CaptureFixture[str]) -> None:
    import fluidfoam

    def exits(*args: object, **kwargs: object) -> None:
        print("\033[31mError : No boundary/patch b'floor'\033[0m")
        sys.exit(1)

    monkeypatch.setattr(fluidfoam, "readscalar", exits)
    with pytest.raises(FoampileError) as error:
        files.read_scalar(tmp_path, "0.1", ALPHA)
    assert str(error.value) == (
        f"{tmp_path / '0.1' / ALPHA} is not a readable OpenFOAM scalar field at t = 0.1"
        " (Error : No boundary/patch b'floor')"
    )
    assert capsys.readouterr().out == ""
