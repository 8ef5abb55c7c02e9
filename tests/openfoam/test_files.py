"""The OpenFOAM I/O module on committed fixtures (written by OpenFOAM v1912), without OpenFOAM.

``fixtures/restarted`` is a real case (Case I at 10 mm cells) whose run was killed while it wrote
t = 0.06 s and then continued from its last complete time, 0.04 s: grainsAtRest left one segment
from t = 0 with records up to 0.056 s and another from 0.04 s, whose records from 0.044 s on
supersede the first segment's.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from foampile.errors import FoampileError
from foampile.openfoam import files
from support.foam import foam_file, patch_values

FIXTURES = Path(__file__).resolve().parent / "fixtures"
RESTARTED = FIXTURES / "restarted"


def test_every_restart_segment_is_read_in_order_without_duplicates() -> None:
    history = files.read_grains_at_rest(RESTARTED)
    t = history["time_s"]
    assert np.all(np.diff(t) > 0), "times increase, with no step twice"
    first = np.loadtxt(RESTARTED / "postProcessing/grainsAtRest/0/grainsAtRest.dat", comments="#")
    second = np.loadtxt(RESTARTED / "postProcessing/grainsAtRest/0.04/grainsAtRest.dat", comments="#")
    assert t[-1] == second[-1, 0] == pytest.approx(0.06)
    assert t[0] == first[0, 0]
    # Up to the restart the first segment's records, after it the second's (they differ in the
    # last digits: the restart recomputed those steps).
    kept = first[first[:, 0] <= 0.04 + 1e-12]
    np.testing.assert_array_equal(t, np.concatenate([kept[:, 0], second[:, 0]]))
    after = t > 0.04
    np.testing.assert_array_equal(history["kinetic_energy_J_per_m"][after], second[:, 1])
    assert set(history) == {"time_s", "kinetic_energy_J_per_m", "grain_volume_m2", "peak_speed_m_per_s",
                            "front_m", "at_rest"}


def test_a_record_cut_short_by_a_kill_is_dropped(tmp_path: Path) -> None:
    case = tmp_path / "c"
    shutil.copytree(RESTARTED, case)
    table = case / "postProcessing/grainsAtRest/0.04/grainsAtRest.dat"
    table.write_text(table.read_text() + "0.064\t5.1e-01\t1.99")  # a last line written in part
    assert files.read_grains_at_rest(case)["time_s"][-1] == pytest.approx(0.06)


def test_a_rerun_from_the_same_time_supersedes_the_killed_runs_table(tmp_path: Path) -> None:
    # A run killed before its first write, then run again from 0: OpenFOAM keeps the killed run's
    # grainsAtRest.dat and writes the rerun's beside it as grainsAtRest_0.dat.
    case = tmp_path / "c"
    shutil.copytree(RESTARTED, case)
    folder = case / "postProcessing/grainsAtRest/0"
    shutil.rmtree(case / "postProcessing/grainsAtRest/0.04")
    full = folder / "grainsAtRest.dat"
    killed = [line for line in full.read_text().splitlines(keepends=True) if not line[:1].isdigit()]
    killed += [line for line in full.read_text().splitlines(keepends=True) if line[:1].isdigit()][:3]
    os.replace(full, folder / "grainsAtRest_0.dat")
    full = folder / "grainsAtRest_0.dat"
    (folder / "grainsAtRest.dat").write_text("".join(killed))
    os.utime(folder / "grainsAtRest.dat", ns=(full.stat().st_mtime_ns - 10**9,) * 2)  # written first
    history = files.read_grains_at_rest(case)
    expected = np.loadtxt(full, comments="#")
    np.testing.assert_array_equal(history["time_s"], expected[:, 0])
    assert [p.name for _, p in files.grains_at_rest_segments(case)] == ["grainsAtRest.dat", "grainsAtRest_0.dat"]


def test_no_record_is_an_empty_history(tmp_path: Path) -> None:
    assert files.read_grains_at_rest(tmp_path) == {}


def test_the_solver_lines_foampile_reads() -> None:
    assert files.parse_log_line("Time = 0.266") == files.LogLine("time", (0.266,))
    assert files.parse_log_line("Courant Number mean: 0.01 max: 0.43").values == (0.43,)
    assert files.parse_log_line("deltaT = nan").kind == "delta_t"
    record = files.parse_log_line(
        "grainsAtRest grainsAtRest: kineticEnergy 0.5 grainVolume 0.02 peakSpeed 0.29 front 0.3 atRest 0")
    assert record == files.LogLine(files.GRAINS_AT_REST, (0.5, 0.02, 0.29, 0.3, 0.0))
    assert files.parse_log_line(
        'regIOobject::readIfModified() :     Re-reading object transportProperties from file "c/constant/tp"'
    ) == files.LogLine("re_read", name="transportProperties")
    assert files.parse_log_line("Solving for Ux, Initial residual = 1") is None


def test_a_granular_log_says_what_each_step_did() -> None:
    """``fixtures/logs/log.granularInterFoam``: three steps of Case I at 5 mm, from the middle of a run
    (the lines before the first ``Time =`` belong to a step whose start is not in the file)."""
    steps = files.step_work(FIXTURES / "logs" / "log.granularInterFoam")
    assert [step.time for step in steps] == [0.138665, 0.139696]
    first = steps[0]
    assert first.count("p_rgh") == 2 and first.solves["p_rgh"] == [1, 4] and first.solves["Ux"] == [2, 4]
    assert first.count("alpha.grains") == 1 and first.count("nothing") == 0
    assert first.residuals["p_rgh"] == [0.00010406975, 5.2188104e-05], "each corrector's start, in order"
    assert first.final_residuals["Ux"] == [1.0013502e-05, 1.5661631e-07], "and where each solve stopped"
    # The mean iterations per solve over the whole log (benchmarks/coupling.py's columns): Ux took 2 and 4
    # in each of the three steps the file shows, the one cut off at its start included.
    iterations = files.solver_iterations(FIXTURES / "logs" / "log.granularInterFoam")
    assert iterations["Ux"] == 3.0 and iterations["p_rgh"] > 1
    assert first.profile == {"alpha": 0.002668701, "viscosity": 0.000490859, "momentum": 0.004361814,
                             "pressure": 0.00278001, "pressureSolve": 0.002601514, "other": 8.7323e-05}
    # The grains' Courant number is the one the step and foampile's checks go by, not the air's.
    assert files.parse_log_line("Courant Number of all cells max: 0.2660181") is None
    # The largest grain fraction any step reported (the bound's margin used; docs/model.md).
    assert files.grain_fraction_peak(FIXTURES / "logs" / "log.granularInterFoam") == 1.0000033


def test_times_folders_and_completeness(tmp_path: Path) -> None:
    case = tmp_path / "c"
    shutil.copytree(RESTARTED, case)
    for name in ("0", "1e-05", "0.06.incomplete", "nan", "notes"):
        (case / name).mkdir()
    assert files.written_times(case) == ["0", "1e-05", "0.04"]
    assert files.written_times(case, "U") == ["0.04"]
    assert files.time_folder_complete(case / "0.04", ["U", "alpha.grains"])
    assert not files.time_folder_complete(case / "0.04", ["U", "p_rgh"])  # a field is missing
    u = case / "0.04" / "U"
    u.write_text(u.read_text()[:3000])  # cut short, as a kill while writing leaves it
    assert not files.time_folder_complete(case / "0.04", ["U"])


def test_headers_classes_and_the_cell_count() -> None:
    assert files.cell_count(RESTARTED) == 540
    assert files.read_header(RESTARTED / "0.04" / "U")["class"] == "volVectorField"
    assert files.field_classes(RESTARTED / "0.04") == {"U": "volVectorField", "alpha.grains": "volScalarField"}


def test_fields_and_patch_values() -> None:
    u = files.read_vector(RESTARTED, "0.04", "U")
    assert u.shape == (540, 3) and np.abs(u).max() > 0.1
    floor = patch_values(RESTARTED, "0.04", "U", "floor")  # navierSlip writes its value
    assert floor.shape == (45, 3) and np.abs(floor[:, 1]).max() == 0.0
    with pytest.raises(FoampileError, match="has no patch sideways"):
        patch_values(RESTARTED, "0.04", "U", "sideways")
    alpha = files.read_scalar(RESTARTED, "0.04", "alpha.grains")
    assert alpha.sum() * 0.01 * 0.01 == pytest.approx(0.02, rel=1e-3)  # the pile's L x H


def test_the_inline_form_of_small_patches_is_read(tmp_path: Path) -> None:
    # OpenFOAM writes patches of a few faces on one line; fluidfoam returns nothing for them.
    (tmp_path / "0").mkdir()
    (tmp_path / "0" / "U").write_text(foam_file("volVectorField", "U", """
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{
    lid { type fixedValue; value nonuniform List<vector> 2((1 0 0) (1.5 0 0)); }
    top { type fixedValue; value uniform (2 0 0); }
}
"""))
    np.testing.assert_array_equal(patch_values(tmp_path, "0", "U", "lid"), [[1, 0, 0], [1.5, 0, 0]])
    np.testing.assert_array_equal(patch_values(tmp_path, "0", "U", "top"), [[2, 0, 0]])


def test_entries_are_set_and_read_back(tmp_path: Path) -> None:
    path = tmp_path / "decomposeParDict"
    path.write_text(foam_file("dictionary", "decomposeParDict", """
numberOfSubdomains 2;
method simple;
simpleCoeffs { n (2 1 1); delta 0.001; }
"""))
    files.set_entries(path, {"numberOfSubdomains": 4, "simpleCoeffs.n": "(4 1 1)"})
    data = files.read_dictionary(path)
    assert data["numberOfSubdomains"] == 4 and data["method"] == "simple"
    assert str(data["simpleCoeffs"]["n"]) == "(4 1 1)" and data["simpleCoeffs"]["delta"] == 0.001
    assert not list(tmp_path.glob(".*")), "written in one step, no partial file left"


def test_entries_whose_keys_hold_dots_are_named_by_a_tuple(tmp_path: Path) -> None:
    path = tmp_path / "fvSolution"
    path.write_text(foam_file("dictionary", "fvSolution", """
solvers { "U.*" { solver smoothSolver; relTol 0.01; } }
PIMPLE { nCorrectors 2; }
"""))
    files.set_entries(path, {("solvers", '"U.*"', "relTol"): 0, "PIMPLE.coupling": "granular"})
    data = files.read_dictionary(path)
    assert data["solvers"]["Ux"]["relTol"] == 0 and data["solvers"]["Uy"]["solver"] == "smoothSolver"
    assert data["PIMPLE"] == {"nCorrectors": 2, "coupling": "granular"}


def test_an_unreadable_dictionary_is_one_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "controlDict"
    path.write_text("FoamFile { version 2.0; }\nstopAt {{{ ;")
    with pytest.raises(FoampileError, match="is not a readable OpenFOAM dictionary"):
        files.read_dictionary(path)
    with pytest.raises(FoampileError, match="does not exist"):
        files.read_dictionary(tmp_path / "missing")


def test_dictionaries_are_read_safely_from_many_threads(tmp_path: Path) -> None:
    # PyFoam's parser (PLY) keeps its state in shared objects: two threads parsing at once gave
    # "Syntax error ... at token NONE" (issue 26, item 1: a fixture running two heaps in threads).
    from concurrent.futures import ThreadPoolExecutor

    paths = []
    for index in range(8):
        path = tmp_path / f"controlDict{index}"
        entries = "\n".join(f"sub{entry} {{ a {entry}; b ({entry} {entry} {entry}); c word{entry}; }}"
                            for entry in range(60))
        path.write_text(foam_file("dictionary", "controlDict", f"application x;\nendTime {index + 1}.5;\n{entries}"))
        paths.append(path)

    def read(path: Path) -> float:
        return float(files.read_dictionary(path)["endTime"])

    with ThreadPoolExecutor(max_workers=8) as pool:
        read_back = list(pool.map(read, paths * 20))
    assert read_back == [index + 1.5 for index in range(8)] * 20


def test_pyfoams_parser_tables_are_loaded_not_built_again(tmp_path: Path) -> None:
    # PyFoam's PLY writes its tables to PyFoam's temporary folder and imports them by a bare module
    # name: with that folder off sys.path, every parse built them again (20 ms a file; 2 ms loaded).
    import sys

    path = tmp_path / "controlDict"
    path.write_text(foam_file("dictionary", "controlDict", "application x;\nendTime 1;\n"))
    assert files.read_dictionary(path)["endTime"] == 1
    assert files.read_header(path)["object"] == "controlDict"
    assert "PlyParser_FoamFileParser_parsetab" in sys.modules


BUILDS = """
import sys
from pathlib import Path
import PyFoam.ThirdParty.ply.yacc as yacc
from foampile.openfoam import files
built = []
original = yacc.LRGeneratedTable.lr_parse_table
yacc.LRGeneratedTable.lr_parse_table = lambda self: built.append(1) or original(self)
for n in range(3):
    files.read_dictionary(Path(sys.argv[1]) / f"d{n}")  # a whole file, then its header alone, in turn
    files.read_header(Path(sys.argv[1]) / f"d{n}")
print(len(built))
"""


def test_each_grammars_tables_are_kept_apart(tmp_path: Path) -> None:
    """Issue 24: PyFoam's grammars (a whole file, a header alone, a list) shared one tables file, so
    reading a header after a file (as every `foampile run` does) built the tables again, 0.1 s of
    CPU apiece. A process that reads both in turn builds nothing once each was built once."""
    for n in range(3):
        (tmp_path / f"d{n}").write_text(foam_file("dictionary", f"d{n}", f"a {n};\n"))
    first = subprocess.run([sys.executable, "-c", BUILDS, str(tmp_path)], capture_output=True, text=True, check=True)
    assert int(first.stdout) <= 2, "at most one build per grammar, the first time on this machine"
    again = subprocess.run([sys.executable, "-c", BUILDS, str(tmp_path)], capture_output=True, text=True, check=True)
    assert int(again.stdout) == 0, "the next process builds nothing"
