"""Setting up a case never destroys what the user owns: --force replaces only a foampile case.

Pure Python (nothing runs): the cases are rendered, not run.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from foampile.case import read_case, write_case
from foampile.errors import FoampileError
from foampile.scene import load_scene

LIBRARY = Path("/cache/lib/libfoampile.so")


def scene():
    return load_scene(preset="case-i")


def test_force_refuses_a_folder_that_is_not_a_case_and_keeps_its_contents(tmp_path: Path) -> None:
    thesis = tmp_path / "thesis"
    (thesis / "chapters").mkdir(parents=True)
    (thesis / "chapters" / "one.tex").write_text("years of work")
    with pytest.raises(FoampileError, match="is not a foampile case .*--force replaces only a case"):
        write_case(scene(), thesis, LIBRARY, force=True)
    assert (thesis / "chapters" / "one.tex").read_text() == "years of work"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["thesis"], "nothing left beside it"


def test_force_replaces_a_case_only_once_the_new_one_is_complete(tmp_path: Path) -> None:
    case = tmp_path / "c"
    write_case(scene(), case, LIBRARY)
    (case / "result").write_text("old run")
    write_case(load_scene(preset="case-ii"), case, LIBRARY, force=True)
    assert read_case(case).name == "case-ii" and not (case / "result").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c"]


def test_a_stale_replaced_folder_from_an_interrupted_replace_does_not_block(tmp_path: Path) -> None:
    case = tmp_path / "c"
    write_case(scene(), case, LIBRARY)
    (tmp_path / ".c.replaced").mkdir()  # what an older foampile left when killed mid-replace
    (tmp_path / ".c.replaced" / "keep").write_text("x")
    write_case(scene(), case, LIBRARY, force=True)
    write_case(scene(), case, LIBRARY, force=True)
    assert (tmp_path / ".c.replaced" / "keep").read_text() == "x", "not foampile's to delete"


@pytest.mark.parametrize("kind", ["symlink to a case", "dangling symlink", "file"])
def test_force_onto_a_link_or_a_file_is_one_clear_line(tmp_path: Path, kind: str) -> None:
    target = tmp_path / "c"
    if kind == "symlink to a case":
        real = tmp_path / "real"
        write_case(scene(), real, LIBRARY)
        target.symlink_to(real)
    elif kind == "dangling symlink":
        target.symlink_to(tmp_path / "nowhere")
    else:
        target.write_text("notes")
    for attempt in range(2):  # and nothing is left behind that would make the next attempt fail otherwise
        with pytest.raises(FoampileError) as error:
            write_case(scene(), target, LIBRARY, force=True)
        assert "\n" not in str(error.value)
        assert ("symbolic link" if "symlink" in kind else "is a file") in str(error.value)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_an_empty_folder_is_used_without_force(tmp_path: Path) -> None:
    (tmp_path / "c").mkdir()
    resolved = write_case(scene(), tmp_path / "c", LIBRARY)
    assert read_case(tmp_path / "c") == resolved and resolved.name == "case-i"


def test_the_case_follows_the_users_umask(tmp_path: Path) -> None:
    previous = os.umask(0o022)
    try:
        case = tmp_path / "c"
        write_case(scene(), case, LIBRARY)
    finally:
        os.umask(previous)
    assert stat.S_IMODE(case.stat().st_mode) == 0o755
    assert stat.S_IMODE((case / "Allrun").stat().st_mode) == 0o755
    assert stat.S_IMODE((case / "system" / "controlDict").stat().st_mode) == 0o644


@pytest.mark.parametrize("name", ["my case", "tab\tcase", 'quote"d'])
def test_a_path_openfoam_refuses_is_refused_at_setup(tmp_path: Path, name: str) -> None:
    with pytest.raises(FoampileError) as error:
        write_case(scene(), tmp_path / name / "c", LIBRARY)
    message = str(error.value)
    assert "\n" not in message and "which OpenFOAM's tools refuse in a file name" in message
    assert not (tmp_path / name).exists()
