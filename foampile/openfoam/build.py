"""Building foampile's C++ viscosity library (``libfoampile.so``) against Debian's OpenFOAM.

The sources keep OpenFOAM's wmake layout (``Make/files``, ``Make/options``) so that anyone with a
full OpenFOAM can still ``wmake`` them; but Debian ships no wmake, so this module reads those two
files (through ``files``) and calls g++ itself with the flags Debian's OpenFOAM was built with.

A built library lives in a cache folder named after a hash of everything that decides its bytes
(the sources, the OpenFOAM package, the flags), so it is built once per change and never rebuilt
otherwise, and two versions of the sources never overwrite each other's library.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from ..errors import FoampileError
from ..resources import openfoam_src_dir
from .install import debian_package_version
from .wmake import MakeOptions, expand_make_variables, parse_make_files, parse_make_options

HEADERS_DIRNAME = "openfoam-v1912-src"
"""The headers cache's folder below ``cache_root()``; named after the version its headers are."""

CXX = "g++"

# The flags Debian's OpenFOAM v1912 was compiled with: a library must agree with them (label
# size, precision, C++ dialect) or it loads and then crashes. OPENFOAM=1912 is what wmake
# defines for every build, and user code commonly tests it.
CXXFLAGS: tuple[str, ...] = (
    "-std=c++11",
    "-m64",
    "-pthread",
    "-DOPENFOAM=1912",
    "-DWM_ARCH_OPTION=64",
    "-DWM_DP",
    "-DWM_LABEL_SIZE=32",
    "-O3",
    "-DNoRepository",
    "-ftemplate-depth-100",
    "-fPIC",
)
# --no-as-needed keeps the DT_NEEDED entries even for libraries we reference only through
# static constructors (run-time selection tables), which is how OpenFOAM plugins work.
LDFLAGS: tuple[str, ...] = ("-shared", "-Xlinker", "--add-needed", "-Xlinker", "--no-as-needed", "-L/usr/lib")

# Include dirs (below the headers cache) and libraries that every OpenFOAM library needs, whether
# or not Make/options names them: wmake adds the first two itself, and the rest are what a
# viscosityModel is built from.
DEFAULT_INCLUDES: tuple[str, ...] = (
    "src/OpenFOAM/lnInclude",
    "src/OSspecific/POSIX/lnInclude",
    "src/finiteVolume/lnInclude",
    "src/meshTools/lnInclude",
    "src/transportModels/incompressible/lnInclude",
)
DEFAULT_LIBS: tuple[str, ...] = ("OpenFOAM", "finiteVolume", "incompressibleTransportModels")

# What wmakeLnInclude links into lnInclude, and the folders it never descends into.
_LNINCLUDE_SUFFIXES = frozenset(
    {".C", ".H", ".c", ".h", ".cc", ".hh", ".cxx", ".hxx", ".cpp", ".hpp", ".type"}
)
_LNINCLUDE_PRUNE = frozenset({"lnInclude", "Make", "config", "noLink"})

# Make variables that name the OpenFOAM source tree; they all map to the headers cache.
_TREE_VARIABLES = {"LIB_SRC": "src", "FOAM_SRC": "src", "WM_PROJECT_DIR": ".", "WM_DIR": "wmake"}

_COMPILE_JOBS = 2  # the machines this runs on have two cores
_STALE_BUILD_SECONDS = 24 * 3600

Report = Callable[[str], None]


# --------------------------------------------------------------------------------------------
# Where things are


def cache_root() -> Path:
    """foampile's cache: ``$FOAMPILE_CACHE``, else ``$XDG_CACHE_HOME/foampile``, else
    ``~/.cache/foampile``."""
    explicit = os.environ.get("FOAMPILE_CACHE")
    if explicit:
        return Path(explicit).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    # The XDG spec says a relative value is invalid and must be ignored.
    if xdg and Path(xdg).is_absolute():
        return Path(xdg) / "foampile"
    return Path.home() / ".cache" / "foampile"


def headers_dir() -> Path:
    """The OpenFOAM headers tree: ``$FOAMPILE_HEADERS`` if set, else the bootstrap's cache."""
    explicit = os.environ.get("FOAMPILE_HEADERS")
    return Path(explicit).expanduser() if explicit else cache_root() / HEADERS_DIRNAME


def headers_usable(headers: Path) -> bool:
    """Whether ``headers`` looks like a tree with lnInclude folders that g++ can compile against."""
    return all((headers / inc).is_dir() for inc in DEFAULT_INCLUDES)


def make_lninclude(lib_dir: Path, inc_dir: Path | None = None) -> Path:
    """Fill ``inc_dir`` (default ``lib_dir/lnInclude``) with relative symlinks to every source file
    below ``lib_dir``, as ``wmakeLnInclude -u`` does; returns ``inc_dir``.

    OpenFOAM code includes headers by bare name from anywhere in a library, and this flat folder
    is what makes that work. When two files share a name the first in sorted order wins, so the
    result does not depend on directory order.
    """
    inc_dir = inc_dir or lib_dir / "lnInclude"
    inc_dir.mkdir(parents=True, exist_ok=True)
    seen: set[str] = set()
    for path in _lninclude_files(lib_dir):
        if path.name in seen:
            continue
        seen.add(path.name)
        link = inc_dir / path.name
        if link.is_symlink() or link.exists():
            link.unlink()
        link.symlink_to(os.path.relpath(path, inc_dir))
    return inc_dir


def _lninclude_files(lib_dir: Path) -> list[Path]:
    found: list[Path] = []
    for root, dirs, files in os.walk(lib_dir):
        dirs[:] = sorted(d for d in dirs if d not in _LNINCLUDE_PRUNE)
        found.extend(Path(root, f) for f in sorted(files) if Path(f).suffix in _LNINCLUDE_SUFFIXES)
    return found


def resolve_include(raw: str, source_dir: Path, headers: Path) -> Path:
    """Map an EXE_INC path to a real folder: ``$(LIB_SRC)`` to the headers cache, relative paths
    to the source folder (wmake compiles from there)."""
    variables = {name: str(headers / sub) for name, sub in _TREE_VARIABLES.items()}
    path = Path(expand_make_variables(raw, variables))
    return path if path.is_absolute() else source_dir / path


# --------------------------------------------------------------------------------------------
# The cache key


def _source_files(source_dir: Path) -> list[Path]:
    """Every file that can influence the build, in a stable order.

    Hidden files and lnInclude/__pycache__ folders are skipped: editors, wmake and Python leave
    them behind, and they must not make a fresh checkout hash differently from a used one.
    """
    skip_dirs = {"lnInclude", "__pycache__"}
    files: list[Path] = []
    for root, dirs, names in os.walk(source_dir):
        dirs[:] = [d for d in dirs if d not in skip_dirs and not d.startswith(".")]
        files.extend(Path(root, n) for n in names if not n.startswith("."))
    return sorted(files, key=lambda p: p.relative_to(source_dir).as_posix())


def source_key(source_dir: Path | None = None, package_version: str | None = None) -> str:
    """The 16-hex-digit name of the library built from ``source_dir`` (default: the package's
    ``openfoam_src``) against the installed OpenFOAM package with foampile's flags."""
    source_dir = source_dir or openfoam_src_dir()
    if package_version is None:
        package_version = debian_package_version() or ""
    digest = hashlib.sha256(b"foampile-native-1\0")
    for path in _source_files(source_dir):
        data = path.read_bytes()
        # Length prefixes keep (name, content) pairs from running into each other.
        name = path.relative_to(source_dir).as_posix().encode()
        digest.update(len(name).to_bytes(8, "little") + name + len(data).to_bytes(8, "little") + data)
    for part in (package_version, CXX, *CXXFLAGS, *LDFLAGS, *DEFAULT_INCLUDES, *DEFAULT_LIBS):
        digest.update(part.encode() + b"\0")
    return digest.hexdigest()[:16]


def expected_library_path(source_dir: Path | None = None) -> Path:
    """Where the library for the current sources is (or would be) cached; builds nothing."""
    source_dir = source_dir or openfoam_src_dir()
    name = parse_make_files(source_dir / "Make" / "files").library
    return cache_root() / "lib" / source_key(source_dir) / f"{name}.so"


# --------------------------------------------------------------------------------------------
# Building


@dataclass(frozen=True)
class BuildPlan:
    """The g++ invocations for one library, independent of where the objects go."""

    sources: tuple[Path, ...]
    compile_flags: tuple[str, ...]
    link_libs: tuple[str, ...]
    library: str


def plan_build(source_dir: Path, headers: Path, lninclude: Path) -> BuildPlan:
    """Turn Make/files and Make/options into compiler arguments.

    ``lninclude`` is the sources' own flat include folder (wmake's ``-IlnInclude``), made in the
    build folder so the source tree stays untouched.
    """
    files = parse_make_files(source_dir / "Make" / "files")
    options_path = source_dir / "Make" / "options"
    options = parse_make_options(options_path) if options_path.is_file() else MakeOptions((), (), ())
    includes = [resolve_include(raw, source_dir, headers) for raw in options.includes]
    includes += [lninclude, source_dir] + [headers / inc for inc in DEFAULT_INCLUDES]
    includes = list(dict.fromkeys(includes))
    _check_includes(includes, headers)
    return BuildPlan(
        sources=tuple(source_dir / s for s in files.sources),
        compile_flags=(*CXXFLAGS, *options.flags, *(f"-I{inc}" for inc in includes)),
        link_libs=tuple(dict.fromkeys((*DEFAULT_LIBS, *options.libs))),
        library=files.library,
    )


def _check_includes(includes: Sequence[Path], headers: Path) -> None:
    # g++ ignores a missing -I folder and then fails on some header with no hint why; the usual
    # cause is a library the headers cache does not extract, so say that instead.
    for inc in includes:
        if not inc.is_dir() and inc.is_relative_to(headers):
            raise FoampileError(
                f"the OpenFOAM headers cache has no {inc.relative_to(headers)} (Make/options needs it); "
                f"foampile's bootstrap extracts only the libraries it uses"
            )


def _run(cmd: Sequence[str]) -> tuple[int, str]:
    result = subprocess.run(
        list(cmd), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=False
    )
    return result.returncode, f"$ {' '.join(cmd)}\n{result.stdout}"


def _first_error(output: str) -> str:
    for line in output.splitlines():
        # ld's own complaints ("cannot find -lX") come before collect2's uninformative "error:".
        if any(mark in line for mark in ("error:", "undefined reference", "cannot find -l")):
            return line.strip()[:400]
    return "the compiler failed without an 'error:' line"


def _compile_and_link(plan: BuildPlan, obj_dir: Path, out: Path) -> tuple[bool, str]:
    """Compile every source (two at a time) and link ``out``; returns (success, full output)."""
    objects = [obj_dir / (s.name + f".{i}.o") for i, s in enumerate(plan.sources)]
    commands = [
        [CXX, *plan.compile_flags, "-c", str(s), "-o", str(o)]
        for s, o in zip(plan.sources, objects, strict=True)
    ]
    with ThreadPoolExecutor(max_workers=min(_COMPILE_JOBS, len(commands))) as pool:
        results = list(pool.map(_run, commands))
    log = "".join(text for _, text in results)
    if any(code != 0 for code, _ in results):
        return False, log
    link = [
        CXX,
        *CXXFLAGS,
        *LDFLAGS,
        *map(str, objects),
        *(f"-l{lib}" for lib in plan.link_libs),
        "-o",
        str(out),
    ]
    code, text = _run(link)
    return code == 0, log + text


def _remove_stale_builds(lib_root: Path) -> None:
    # A killed build leaves its temporary folder; old ones are certainly dead.
    cutoff = time.time() - _STALE_BUILD_SECONDS
    for tmp in lib_root.glob(".build-*"):
        try:
            if tmp.stat().st_mtime < cutoff:
                shutil.rmtree(tmp, ignore_errors=True)
        except OSError:
            pass


def build_library(source_dir: Path, headers: Path, dest: Path, log_path: Path, report: Report) -> Path:
    """Build ``source_dir`` into ``dest`` (``<lib_root>/<key>/libX.so``), atomically.

    Everything happens in a temporary sibling folder, and the finished ``<key>`` folder is renamed
    into place in one step: a crash or Ctrl-C never leaves a half-written library where
    ``library_path`` would find it, and a concurrent build of the same key just loses the race.
    """
    lib_root = dest.parent.parent
    lib_root.mkdir(parents=True, exist_ok=True)
    _remove_stale_builds(lib_root)
    tmp = Path(tempfile.mkdtemp(prefix=f".build-{dest.parent.name}-", dir=lib_root))
    try:
        plan = plan_build(source_dir, headers, make_lninclude(source_dir, tmp / "lnInclude"))
        stage = tmp / dest.parent.name
        (tmp / "obj").mkdir()
        stage.mkdir()
        count = f"{len(plan.sources)} source file" + ("s" if len(plan.sources) != 1 else "")
        report(f"compiling {plan.library}.so ({count}) ...")
        start = time.monotonic()
        ok, log = _compile_and_link(plan, tmp / "obj", stage / dest.name)
        log_path.write_text(log)
        if not ok:
            raise FoampileError(
                f"building {plan.library}.so failed: {_first_error(log)} (full log: {log_path})"
            )
        _move_into_place(stage, dest.parent)
        report(f"built {dest} in {time.monotonic() - start:.1f} s")
        return dest
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _move_into_place(stage: Path, final: Path) -> None:
    if final.is_dir() and not any(final.iterdir()):
        final.rmdir()
    try:
        os.rename(stage, final)
    except OSError:
        # Another process renamed its identical build first (the key names the content).
        if not final.is_dir() or not any(final.iterdir()):
            raise


def library_path(
    build: bool = True,
    report: Report = print,
    *,
    source_dir: Path | None = None,
    headers: Path | None = None,
) -> Path:
    """The cached library for the current sources, built first if missing (and ``build``).

    An existing library is returned as it is: its folder name is the hash of all its inputs, so
    it cannot be stale.
    """
    source_dir = source_dir or openfoam_src_dir()
    dest = expected_library_path(source_dir)
    if dest.is_file():
        return dest
    if not build:
        raise FoampileError(
            "the viscosity library is not built for the current sources: run `foampile bootstrap`"
        )
    headers = headers or headers_dir()
    if not headers_usable(headers):
        raise FoampileError(f"OpenFOAM headers not found in {headers}: run `foampile bootstrap`")
    if shutil.which(CXX) is None:
        raise FoampileError(f"{CXX} not found: run `foampile bootstrap` (or apt-get install g++)")
    log_path = dest.parent.parent / f"{dest.parent.name}.build.log"
    return build_library(source_dir, headers, dest, log_path, report)
