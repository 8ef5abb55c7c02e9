"""``foampile bootstrap`` and ``foampile doctor``: getting a Debian 12 machine ready to run.

Three things are needed besides Python packages: Debian's ``openfoam`` package (the solver), a
small extract of OpenFOAM's matching source tree (headers, since the package ships none), and the
viscosity library compiled against both. Every step first checks whether its result is already
there, so running the bootstrap again costs a few file checks, and a step that was interrupted
leaves nothing that looks finished.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import tarfile
import tempfile
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from ..errors import FoampileError
from . import build
from . import install as openfoam

Report = Callable[[str], None]

DEBIAN_SUITE = "bookworm"
"""The Debian release whose ``openfoam`` (v1912) foampile is written for."""

ORIG_TARBALL = "openfoam_1912.200626.orig.tar.bz2"
"""The upstream tarball of Debian's openfoam source package, which the headers come from."""

DEB_SRC_FILE = Path("/etc/apt/sources.list.d/foampile-deb-src.sources")
DEB_SRC_ENTRY = f"""\
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: {DEBIAN_SUITE}
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
"""
APT_SOURCES = Path("/etc/apt")

# The parts of the source tree foampile's library (a viscosity model, function objects) and its
# solver (granularInterFoam: interFoam's own sources, its VoF files and the turbulence models'
# headers) compile against, and wmake's scripts (kept so that wmakeLnInclude or wmake itself can
# be used on the tree by hand).
HEADER_PARTS: tuple[str, ...] = (
    "src/OpenFOAM",
    "src/OSspecific/POSIX",
    "src/finiteVolume",
    "src/meshTools",
    "src/transportModels",
    "src/functionObjects",
    "src/TurbulenceModels",
    "applications/solvers/multiphase/VoF",
    "applications/solvers/multiphase/interFoam",
    "wmake",
)
HEADERS_STAMP = ".foampile-complete"
"""Written last into the headers cache, listing the parts extracted: a tree without it is an
interrupted extraction, and one whose list lacks a part is from an older foampile."""

TOOLS: tuple[str, ...] = ("interFoam", "blockMesh", "setFields")
PYTHON_DEPS: dict[str, str] = {
    # import name -> the name pip knows it by
    "jinja2": "jinja2",
    "numpy": "numpy",
    "matplotlib": "matplotlib",
    "fluidfoam": "fluidfoam",
    "PyFoam": "PyFoam",
    "meshio": "meshio",
    "contourpy": "contourpy",
    "PIL": "Pillow",
}
BOOTSTRAP_FIX = "foampile bootstrap"
_STALE_TMP_SECONDS = 3600


def _say(report: Report, message: str) -> None:
    report(message)


def _is_root() -> bool:
    return os.geteuid() == 0


# --------------------------------------------------------------------------------------------
# Running apt


def _apt_failure(output: str) -> str:
    """The line of apt's output that says what went wrong (apt prefixes errors with ``E:``)."""
    lines = [line.strip() for line in output.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("E:")]
    return (errors or lines or ["no output"])[0]


def _apt(args: list[str], cwd: Path | None = None) -> None:
    """Run an apt command without prompts; raises ``FoampileError`` with apt's error line."""
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    result = subprocess.run(
        args, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=False
    )
    if result.returncode != 0:
        raise FoampileError(f"`{' '.join(args)}` failed: {_apt_failure(result.stdout)}")


def _require_root(what: str, commands: str) -> None:
    if not _is_root():
        raise FoampileError(f"{what} needs root: run `sudo foampile bootstrap`, or as root: {commands}")


# --------------------------------------------------------------------------------------------
# Step 1: the solver


def ensure_openfoam(report: Report = print) -> openfoam.OpenFOAMInstall:
    """Install Debian's ``openfoam`` package unless OpenFOAM is already there."""
    install = openfoam.find_openfoam()
    if install is None:
        _require_root(
            "installing OpenFOAM", "apt-get update && apt-get install -y --no-install-recommends openfoam"
        )
        _say(report, "installing Debian package openfoam ...")
        _apt(["apt-get", "update"])
        # Recommends would pull in openfoam-examples (tutorials), which foampile does not use.
        _apt(["apt-get", "install", "-y", "--no-install-recommends", openfoam.DEBIAN_PACKAGE])
        install = openfoam.require_openfoam()
        _say(report, f"OpenFOAM {install.version}: installed")
    else:
        _say(report, f"OpenFOAM {install.version}: present")
    return install


# --------------------------------------------------------------------------------------------
# Step 2: the headers


def _sources_files(apt_dir: Path) -> list[Path]:
    parts = apt_dir / "sources.list.d"
    found = [apt_dir / "sources.list"] if (apt_dir / "sources.list").is_file() else []
    if parts.is_dir():
        found += sorted(p for p in parts.iterdir() if p.suffix in (".list", ".sources"))
    return found


def _one_line_has_deb_src(text: str, suite: str) -> bool:
    for line in text.splitlines():
        fields = re.sub(r"\[[^\]]*\]", " ", line.split("#", 1)[0]).split()
        if len(fields) >= 3 and fields[0] == "deb-src" and fields[2] == suite:
            return True
    return False


def _deb822_has_deb_src(text: str, suite: str) -> bool:
    for stanza in re.split(r"\n\s*\n", text):
        fields: dict[str, str] = {}
        for line in stanza.splitlines():
            if line.startswith("#") or ":" not in line or line[:1].isspace():
                continue
            key, _, value = line.partition(":")
            fields[key.strip().lower()] = value.strip()
        if (
            "deb-src" in fields.get("types", "").split()
            and suite in fields.get("suites", "").split()
            and fields.get("enabled", "yes").lower() != "no"
        ):
            return True
    return False


def deb_src_configured(sources: Iterable[Path], suite: str = DEBIAN_SUITE) -> bool:
    """Whether any apt sources file (one-line ``.list`` or deb822 ``.sources``) has deb-src for ``suite``."""
    for path in sources:
        try:
            text = path.read_text(errors="replace")
        except OSError:
            continue
        check = _deb822_has_deb_src if path.suffix == ".sources" else _one_line_has_deb_src
        if check(text, suite):
            return True
    return False


def _add_deb_src(report: Report) -> None:
    _require_root(
        f"adding a deb-src entry for {DEBIAN_SUITE}",
        f"write {DEB_SRC_FILE} (Types: deb-src, Suites: {DEBIAN_SUITE}) and apt-get update",
    )
    _say(report, f"adding {DEB_SRC_FILE} (Debian source packages) ...")
    DEB_SRC_FILE.write_text(DEB_SRC_ENTRY)
    _apt(["apt-get", "update"])


def ensure_source_tarball(report: Report = print) -> Path:
    """The upstream tarball of Debian's openfoam source, downloaded once into ``downloads/``."""
    downloads = build.cache_root() / "downloads"
    tarball = downloads / ORIG_TARBALL
    if tarball.is_file():
        _say(report, f"OpenFOAM source tarball: present ({tarball})")
        return tarball
    updated = False
    if not deb_src_configured(_sources_files(APT_SOURCES)):
        _add_deb_src(report)
        updated = True
    downloads.mkdir(parents=True, exist_ok=True)
    _say(report, "downloading Debian source package openfoam (45 MB) ...")
    try:
        _download_source(downloads)
    except FoampileError:
        # A deb-src entry that apt has never indexed looks like "no source package"; one
        # update fixes that, and a second failure is a real one.
        if updated or not _is_root():
            raise
        _apt(["apt-get", "update"])
        _download_source(downloads)
    if not tarball.is_file():
        raise FoampileError(
            f"apt-get source did not bring {ORIG_TARBALL}; Debian's openfoam source has changed"
        )
    return tarball


def _download_source(downloads: Path) -> None:
    # Downloading into a scratch folder and moving the files afterwards means a half-finished
    # download is never mistaken for the tarball.
    with tempfile.TemporaryDirectory(prefix=".apt-source-", dir=downloads) as scratch:
        _apt(["apt-get", "source", "--download-only", openfoam.DEBIAN_PACKAGE], cwd=Path(scratch))
        for path in Path(scratch).iterdir():
            if path.is_file():
                os.replace(path, downloads / path.name)


def _wanted(name: str) -> bool:
    return any(name == part or name.startswith(part + "/") for part in HEADER_PARTS)


def extract_headers(tarball: Path, dest: Path) -> Path:
    """Extract ``HEADER_PARTS`` of ``tarball`` into ``dest`` with lnInclude folders, atomically.

    The tree is built in a temporary sibling and renamed into place after the stamp is written,
    so ``dest`` either is complete or does not exist.
    """
    dest.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_tmp(dest.parent)
    tmp = Path(tempfile.mkdtemp(prefix=".headers-", dir=dest.parent))
    try:
        _extract_members(tarball, tmp)
        missing = [part for part in HEADER_PARTS if not (tmp / part).is_dir()]
        if missing:
            raise FoampileError(f"{tarball.name} has no {missing[0]}: it is not OpenFOAM v1912's source")
        for make_dir in sorted((tmp / "src").rglob("Make")):
            if (make_dir / "files").is_file():
                build.make_lninclude(make_dir.parent)
        (tmp / HEADERS_STAMP).write_text("\n".join((tarball.name, *HEADER_PARTS)) + "\n")
        os.chmod(tmp, 0o755)  # mkdtemp made it private; the cache is an ordinary folder
        if dest.exists():
            shutil.rmtree(dest)  # an extraction from before the stamp was written
        os.rename(tmp, dest)
        return dest
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _extract_members(tarball: Path, dest: Path) -> None:
    """Stream through the tarball once, extracting only the wanted members minus the top folder.

    Streaming ("r|bz2") reads the 45 MB archive once without seeking; all of it must be
    decompressed anyway, so that is the whole cost.
    """
    # The "data" filter refuses absolute paths and links that leave dest; Python < 3.11.4 lacks it.
    has_filters = hasattr(tarfile, "data_filter")
    with tarfile.open(tarball, mode="r|bz2") as archive:
        for member in archive:
            rest = member.name.partition("/")[2]
            if not rest or not _wanted(rest):
                continue
            member.name = rest
            if member.islnk():
                member.linkname = member.linkname.partition("/")[2]
            if has_filters:
                archive.extract(member, dest, filter="data")
            else:
                archive.extract(member, dest)


def _remove_stale_tmp(parent: Path) -> None:
    cutoff = time.time() - _STALE_TMP_SECONDS
    for tmp in parent.glob(".headers-*"):
        try:
            if tmp.stat().st_mtime < cutoff:
                shutil.rmtree(tmp, ignore_errors=True)
        except OSError:
            pass


def headers_complete(headers: Path) -> bool:
    """Whether ``headers`` is a finished headers cache with every part this foampile compiles
    against (its stamp lists them)."""
    try:
        listed = set((headers / HEADERS_STAMP).read_text().splitlines())
    except OSError:
        return False
    return listed.issuperset(HEADER_PARTS)


def ensure_headers(report: Report = print) -> Path:
    """The OpenFOAM headers cache, extracted from Debian's source package if not yet complete."""
    dest = build.headers_dir()
    if headers_complete(dest):
        _say(report, f"OpenFOAM headers: present ({dest})")
        return dest
    if os.environ.get("FOAMPILE_HEADERS"):
        # A tree the user pointed us at is theirs: use it if it compiles, never overwrite it.
        if build.headers_usable(dest):
            _say(report, f"OpenFOAM headers: present ({dest}, from FOAMPILE_HEADERS)")
            return dest
        raise FoampileError(
            f"FOAMPILE_HEADERS={dest} has no lnInclude folders; unset it to let foampile make its own"
        )
    tarball = ensure_source_tarball(report)
    _say(report, f"extracting OpenFOAM headers into {dest} ...")
    start = time.monotonic()
    extract_headers(tarball, dest)
    _say(report, f"OpenFOAM headers: extracted in {time.monotonic() - start:.1f} s")
    return dest


# --------------------------------------------------------------------------------------------
# Step 3: the library


def ensure_compiler(report: Report = print) -> None:
    """Install g++ if missing: minimal Debian images lack it, and openfoam does not depend on it."""
    if shutil.which(build.CXX):
        return
    _require_root("installing g++", "apt-get update && apt-get install -y g++")
    _say(report, "installing Debian package g++ ...")
    _apt(["apt-get", "update"])
    _apt(["apt-get", "install", "-y", "--no-install-recommends", "g++"])


def ensure_native(report: Report = print) -> Path:
    """The viscosity library and the solver for the current sources, compiled if not cached yet;
    returns their folder."""
    try:
        folder = build.native_path(build=False)
        _say(report, f"viscosity library and granularInterFoam: present ({folder})")
        return folder
    except FoampileError:
        ensure_compiler(report)
        return build.native_path(build=True, report=report)


def bootstrap(report: Report = print) -> Path:
    """Make this machine ready: OpenFOAM, headers, library and solver. Returns the library's path."""
    ensure_openfoam(report)
    ensure_headers(report)
    ensure_native(report)
    return build.expected_library_path()


# --------------------------------------------------------------------------------------------
# Doctor


@dataclass(frozen=True)
class Check:
    """One line of ``foampile doctor``: what was checked, whether it is fine, and how to fix it."""

    name: str
    ok: bool
    detail: str
    fix: str | None = None


def _check_tools() -> Check:
    found = {tool: shutil.which(tool) for tool in TOOLS}
    missing = [tool for tool, path in found.items() if path is None]
    if missing:
        return Check("OpenFOAM tools", False, f"not on PATH: {', '.join(missing)}", BOOTSTRAP_FIX)
    return Check("OpenFOAM tools", True, ", ".join(TOOLS) + f" in {Path(str(found[TOOLS[0]])).parent}")


def _check_version() -> Check:
    install = openfoam.find_openfoam()
    if install is None:
        return Check("OpenFOAM version", False, "OpenFOAM is not installed", BOOTSTRAP_FIX)
    detail = install.version + (f" (Debian {install.package_version})" if install.package_version else "")
    if install.version != openfoam.OPENFOAM_VERSION:
        return Check(
            "OpenFOAM version",
            False,
            f"{detail}; foampile needs {openfoam.OPENFOAM_VERSION}",
            "use Debian 12's openfoam package",
        )
    return Check("OpenFOAM version", True, detail)


def _check_headers() -> Check:
    headers = build.headers_dir()
    if headers_complete(headers) or (os.environ.get("FOAMPILE_HEADERS") and build.headers_usable(headers)):
        return Check("OpenFOAM headers", True, str(headers))
    return Check("OpenFOAM headers", False, f"{headers}: not extracted", BOOTSTRAP_FIX)


def _check_native() -> list[Check]:
    try:
        folder = build.native_dir()
        built = [(t.make.target, folder / t.make.file_name) for t in build.targets()]
    except (FileNotFoundError, FoampileError) as error:
        return [Check("viscosity library", False, f"C++ sources unusable: {error}", "reinstall foampile")]
    checks = []
    for name, path in built:
        label = "viscosity library" if name.startswith("lib") else f"solver {name}"
        checks.append(Check(label, True, str(path)) if path.is_file() else
                      Check(label, False, f"not built for the current sources ({path})", BOOTSTRAP_FIX))
    return checks


def _check_compiler() -> Check:
    path = shutil.which(build.CXX)
    if path is None:
        return Check("C++ compiler", False, f"{build.CXX} not on PATH", BOOTSTRAP_FIX)
    return Check("C++ compiler", True, path)


def _check_python(module: str, dist: str) -> Check:
    # find_spec rather than import: importing matplotlib or PyFoam costs seconds.
    found = importlib.util.find_spec(module) is not None
    return Check(
        f"Python {module}",
        found,
        "importable" if found else "not installed",
        None if found else f"pip install {dist}",
    )


def doctor() -> list[Check]:
    """Every check ``foampile doctor`` shows, in the order a bootstrap would fix them."""
    checks = [_check_tools(), _check_version(), _check_headers(), _check_compiler(), *_check_native()]
    return checks + [_check_python(module, dist) for module, dist in PYTHON_DEPS.items()]


def format_doctor(checks: Iterable[Check]) -> str:
    """A plain-text table of ``checks``: status, name, detail, and the fix for each failure."""
    checks = list(checks)
    name_width = max((len(c.name) for c in checks), default=0)
    lines = []
    for check in checks:
        status = "ok" if check.ok else "MISSING"
        line = f"{status:<8} {check.name:<{name_width}}  {check.detail}"
        if not check.ok and check.fix:
            line += f"  -> fix: {check.fix}"
        lines.append(line)
    failed = sum(not c.ok for c in checks)
    lines.append("all checks passed" if not failed else f"{failed} check(s) failed")
    return "\n".join(lines)
