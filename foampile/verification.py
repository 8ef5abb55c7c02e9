"""Small interFoam cases with exact answers, to verify the grains' viscosity library in isolation.

Each case is a real interFoam run with the real ``libfoampile.so``; its physics files
(``transportProperties``, ``fvSchemes``, ``fvSolution``, ``turbulenceProperties``) are rendered
from the product's templates for a scene, so the rheology keys reach the library exactly as in a
collapse. Only the geometry, the boundaries and the time control are the case's own:

- a **channel**: independent grain layers, periodic along x (cyclic patches), each on its own
  floor (no slip or Navier slip, uniform or graded cells), under either a moving lid held at a
  pressure (simple shear, no gravity) or a free surface at p = 0 (a layer on an incline).
  Several layers share one mesh and one run: their blocks touch nothing, so each is its own flow.
- a **heap**: the collapse case of a scene with its rectangle replaced by a wedge.

``tests/test_rheology_*.py`` hold the results to the exact answers of ``foampile.rheology``;
``docs/rheology_figures.py`` plots them; docs/rheology.md explains each.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

import numpy as np

from .case import ALPHA_FIELD, render_case, write_case
from .config import GRAVITY, Scene
from .domain import mesh_for
from .errors import FoampileError
from .openfoam import openfoam_env

# The files a verification case takes from the product's templates.
PHYSICS_FILES = (
    "constant/transportProperties",
    "constant/turbulenceProperties",
    "system/fvSchemes",
    "system/fvSolution",
)

_HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    object      {obj};
}}
"""


def num(value: float) -> str:
    """A number as OpenFOAM reads it, exactly (numpy 2's repr of its scalars would not do)."""
    return repr(float(value))


def foam_file(cls: str, obj: str, body: str) -> str:
    return _HEADER.format(cls=cls, obj=obj) + "\n" + body.strip("\n") + "\n"


def _env(case: Path) -> dict[str, str]:
    # OpenFOAM prints a warning at every frame of a stack trace when PWD is not the working directory.
    return {**openfoam_env(), "PWD": str(Path(case).resolve())}


def run_tool(case: Path, *args: str) -> None:
    """Run one OpenFOAM tool in ``case``, its output to ``log.<tool>``; raise with the log's end."""
    log = case / f"log.{args[0]}"
    with open(log, "w") as stream:
        code = subprocess.run(
            list(args), cwd=case, env=_env(case), stdout=stream, stderr=subprocess.STDOUT, check=False
        ).returncode
    if code != 0:
        raise FoampileError(f"{args[0]} failed in {case} (exit {code}):\n{log_tail(log)}")


def log_tail(log: Path, lines: int = 20) -> str:
    return "".join(log.read_text(errors="replace").splitlines(keepends=True)[-lines:])


def run_case(case: Path, *tools: str) -> float:
    """blockMesh then interFoam (or the tools given); returns the wall time [s]."""
    started = time.monotonic()
    for tool in tools or ("blockMesh", "interFoam"):
        run_tool(case, tool)
    return time.monotonic() - started


def written_times(case: Path) -> list[str]:
    """The times interFoam wrote (not 0), in order."""
    names = [e.name for e in case.iterdir() if e.is_dir() and re.fullmatch(r"[0-9.eE+-]+", e.name)]
    return sorted((n for n in names if float(n) > 0), key=float)


# --------------------------------------------------------------------------------------------
# The channel


@dataclass(frozen=True)
class Layer:
    """One grain layer of a channel, with its own top, floor and cell grading."""

    lid_speed: float = 0.0  # [m/s], top = "lid" only
    top_pressure: float = 0.0  # p at the top [Pa]
    slip_length: float | None = None  # None: noSlip floor; else navierSlip with this b [m]
    grading: float = 1.0  # height of the top cell over that of the floor cell (simpleGrading)


@dataclass(frozen=True)
class Channel:
    """Grain layers of depth ``depth``, periodic in x, each ``cells`` cells deep.

    top = "lid": a wall moving at each layer's lid_speed, p fixed at its top_pressure (simple shear:
    no gravity). top = "surface": a free-slip surface at p = 0, the layer driven by gravity tilted
    by ``slope``: its normal part is constant/g, its downslope part rho g sin(theta) a momentum
    source (interFoam's p_rgh = p - rho g.x cannot be periodic along a direction in which g has a
    component, so tilting constant/g would lose the downslope force).
    """

    depth: float
    cells: int
    top: str = "lid"  # "lid" or "surface"
    layers: tuple[Layer, ...] = (Layer(),)
    slope: float = 0.0  # theta [deg], "surface" only
    end_time: float = 0.1
    delta_t: float = 1e-4
    write_interval: float = 0.05
    width: float = 1e-3  # x extent of each layer [m]
    columns: int = 2  # cells along x (one cell would be its own cyclic neighbour)
    # Start from steady simple shear, u = U y / H, rather than from rest: a rheometer imposes the
    # shear rate. The Mohr-Coulomb law without a rate-dependent regularisation carries the same
    # stress at any shear rate, so from rest its steady profile is not unique, and mu(I) at I ~ 1
    # is so weakly rate-dependent that it takes seconds to get there.
    initial_shear: bool = False

    @property
    def gravity(self) -> tuple[float, float, float]:
        if self.top == "lid":
            return (0.0, 0.0, 0.0)
        return (0.0, -GRAVITY * math.cos(math.radians(self.slope)), 0.0)


def _faces(faces: Iterable[tuple[int, ...]]) -> str:
    return " ".join("(" + " ".join(map(str, f)) + ")" for f in faces)


def channel_block_mesh(ch: Channel) -> str:
    vertices: list[tuple[float, float, float]] = []
    blocks: list[str] = []
    boundary: list[str] = []
    empty: list[tuple[int, ...]] = []
    top_type = "wall" if ch.top == "lid" else "patch"
    w, h = ch.width, ch.depth
    for k, layer in enumerate(ch.layers):
        x0 = 2.0 * k * w  # a gap of one width: the blocks share no vertex, hence no face
        b = len(vertices)
        vertices += [(x0, 0, 0), (x0 + w, 0, 0), (x0 + w, h, 0), (x0, h, 0)]
        vertices += [(x0, 0, w), (x0 + w, 0, w), (x0 + w, h, w), (x0, h, w)]
        ids = " ".join(str(b + i) for i in range(8))
        blocks.append(f"hex ({ids}) ({ch.columns} {ch.cells} 1) simpleGrading (1 {layer.grading:.12g} 1)")
        boundary += [
            f"floor{k} {{ type wall; faces ({_faces([(b, b + 1, b + 5, b + 4)])}); }}",
            f"top{k} {{ type {top_type}; faces ({_faces([(b + 3, b + 7, b + 6, b + 2)])}); }}",
            f"left{k} {{ type cyclic; neighbourPatch right{k}; faces ({_faces([(b, b + 4, b + 7, b + 3)])}); }}",
            f"right{k} {{ type cyclic; neighbourPatch left{k}; faces ({_faces([(b + 1, b + 2, b + 6, b + 5)])}); }}",
        ]
        empty += [(b, b + 3, b + 2, b + 1), (b + 4, b + 5, b + 6, b + 7)]
    boundary.append(f"frontAndBack {{ type empty; faces ({_faces(empty)}); }}")
    verts = "\n".join(f"    ({x:.12g} {y:.12g} {z:.12g})" for x, y, z in vertices)
    body = (
        f"scale 1;\n\nvertices\n(\n{verts}\n);\n\nblocks\n(\n    " + "\n    ".join(blocks) + "\n);\n\n"
        "boundary\n(\n    " + "\n    ".join(boundary) + "\n);\n"
    )
    return foam_file("dictionary", "blockMeshDict", body)


def cell_centres(depth: float, cells: int, grading: float) -> np.ndarray:
    """y of the cell centres of a block graded as blockMesh does: sizes in geometric progression,
    the last over the first equal to ``grading``."""
    ratio = grading ** (1.0 / (cells - 1)) if cells > 1 else 1.0
    sizes = ratio ** np.arange(cells)
    faces = np.concatenate(([0.0], np.cumsum(sizes))) * depth / sizes.sum()
    return 0.5 * (faces[1:] + faces[:-1])


def _field(cls: str, name: str, dims: str, internal: str, patches: list[str]) -> str:
    constraint = '    "(left|right).*" { type cyclic; }\n    frontAndBack { type empty; }\n'
    body = f"dimensions {dims};\n\ninternalField {internal};\n\nboundaryField\n{{\n"
    body += "".join(f"    {p}\n" for p in patches) + constraint + "}\n"
    return foam_file(cls, name, body)


def channel_fields(ch: Channel) -> dict[str, str]:
    u, p, alpha = [], [], []
    for k, layer in enumerate(ch.layers):
        if layer.slip_length is None:
            u.append(f"floor{k} {{ type noSlip; }}")
        else:
            u.append(f"floor{k} {{ type navierSlip; slipLength {num(layer.slip_length)}; value uniform (0 0 0); }}")
        if ch.top == "lid":
            u.append(f"top{k} {{ type fixedValue; value uniform ({num(layer.lid_speed)} 0 0); }}")
        else:
            u.append(f"top{k} {{ type slip; }}")
        # hRef is the top, so p_rgh = p there: each layer's pressure level is its own.
        p += [
            f"floor{k} {{ type fixedFluxPressure; value uniform 0; }}",
            f"top{k} {{ type fixedValue; value uniform {num(layer.top_pressure)}; }}",
        ]
        alpha += [f"floor{k} {{ type zeroGradient; }}", f"top{k} {{ type zeroGradient; }}"]
    return {
        "0/U": _field("volVectorField", "U", "[0 1 -1 0 0 0 0]", initial_velocity(ch), u),
        "0/p_rgh": _field("volScalarField", "p_rgh", "[1 -1 -2 0 0 0 0]", initial_pressure(ch), p),
        f"0/{ALPHA_FIELD}": _field("volScalarField", ALPHA_FIELD, "[0 0 0 0 0 0 0]", "uniform 1", alpha),
    }


def _nonuniform(kind: str, values: list[str]) -> str:
    # Laid out as OpenFOAM writes it (a space after the type, ")" and ";" on lines of their own),
    # which fluidfoam's reader expects.
    return f"nonuniform List<{kind}> \n{len(values)}\n(\n" + "\n".join(values) + "\n)\n"


def initial_pressure(ch: Channel) -> str:
    """p_rgh at rest: each layer's top pressure throughout (hydrostatic, since hRef is the top).

    The grains' viscosity is proportional to p, so a layer that starts at p = 0 would spend its
    first steps with no yield stress, which disturbs a flow that starts in steady shear.
    """
    per_cell = ch.cells * ch.columns
    return _nonuniform("scalar", [num(layer.top_pressure) for layer in ch.layers for _ in range(per_cell)])


def initial_velocity(ch: Channel) -> str:
    if not ch.initial_shear:
        return "uniform (0 0 0)"
    rows = []
    for layer in ch.layers:
        y = cell_centres(ch.depth, ch.cells, layer.grading)
        rows += [f"({num(layer.lid_speed * yj / ch.depth)} 0 0)" for yj in y for _ in range(ch.columns)]
    return _nonuniform("vector", rows)


def control_dict(library: Path, end_time: float, delta_t: float, write_interval: float) -> str:
    return foam_file(
        "dictionary",
        "controlDict",
        f"""
application     interFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         {num(end_time)};
deltaT          {num(delta_t)};
writeControl    adjustableRunTime;
writeInterval   {num(write_interval)};
purgeWrite      0;
writeFormat     ascii;
writePrecision  12;
writeCompression off;
timeFormat      general;
timePrecision   8;
runTimeModifiable yes;
adjustTimeStep  no;
maxCo           1;
maxAlphaCo      1;
libs            ("{library}");

// A file edited during the run is re-read at the next step (the default waits for its time
// stamp to move by 10 s, meant for clocks skewed across NFS hosts).
OptimisationSwitches
{{
    fileModificationSkew 0;
}}
""",
    )


def downslope_source(density: float, slope: float) -> str:
    force = density * GRAVITY * math.sin(math.radians(slope))
    return foam_file(
        "dictionary",
        "fvOptions",
        f"""
// The downslope part of gravity, rho g sin(theta) = {force:.6g} N/m^3, on the grains (the only
// phase present: alpha = 1 everywhere).
downslopeGravity
{{
    type            vectorSemiImplicitSource;
    selectionMode   all;
    volumeMode      specific;
    injectionRateSuSp
    {{
        U           (({num(force)} 0 0) 0);
    }}
}}
""",
    )


def write_channel(case: Path, scene: Scene, library: Path, ch: Channel) -> Path:
    """A channel case in ``case`` (created; must not exist): the scene's physics, the channel's geometry."""
    case = Path(case)
    case.mkdir(parents=True)
    rendered = render_case(scene, library)
    files = {name: rendered[name] for name in PHYSICS_FILES}
    # With alpha = 1 everywhere the implicit MULES predictor's residual has a vanishing
    # normalisation and its solver spins for 1000 sweeps a step; explicit MULES keeps alpha = 1.
    files["system/fvSolution"] = files["system/fvSolution"].replace("MULESCorr       yes;", "MULESCorr       no;")
    files.update(channel_fields(ch))
    files["system/blockMeshDict"] = channel_block_mesh(ch)
    files["system/controlDict"] = control_dict(library, ch.end_time, ch.delta_t, ch.write_interval)
    gx, gy, gz = ch.gravity
    files["constant/g"] = foam_file(
        "uniformDimensionedVectorField", "g", f"dimensions [0 1 -2 0 0 0 0];\nvalue ({num(gx)} {num(gy)} {num(gz)});"
    )
    files["constant/hRef"] = foam_file(
        "uniformDimensionedScalarField", "hRef", f"dimensions [0 1 0 0 0 0 0];\nvalue {num(ch.depth)};"
    )
    if ch.top == "surface" and ch.slope:
        files["constant/fvOptions"] = downslope_source(scene.grains.density, ch.slope)
    for name, text in files.items():
        path = case / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    (case / "case.foam").write_text("")
    return case


@dataclass(frozen=True)
class Profile:
    """One layer's written fields at one time, floor to top (cell values averaged along x)."""

    y: np.ndarray  # cell centres [m]
    u: np.ndarray  # x velocity [m/s]
    p: np.ndarray  # full pressure [Pa]
    nu: np.ndarray  # grains' viscosity nu1 [m^2/s]
    floor_u: float  # x velocity on the floor [m/s]
    top_u: float  # x velocity on the top [m/s]
    top_nu: float  # nu1 on the top [m^2/s]

    def top_stress(self, density: float, depth: float) -> float:
        """The shear stress the lid transmits, rho nu du/dy at the lid [Pa]."""
        return density * self.top_nu * (self.top_u - self.u[-1]) / (depth - self.y[-1])


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def patch_values(case: Path, time_name: str, field: str, patch: str) -> np.ndarray:
    """The ``value`` entry of one patch of a written field: shape (n,) or (n, 3), one row if uniform.

    Read here because fluidfoam returns nothing for the short inline form OpenFOAM writes for
    small patches, ``value nonuniform List<vector> 2((1 0 0) (1 0 0));``.
    """
    text = (case / time_name / field).read_text()
    block = re.search(rf"^\s*{re.escape(patch)}\s*\{{(.*?)^\s*\}}", text, re.S | re.M)
    if block is None:
        raise FoampileError(f"{case / time_name / field} has no patch {patch}")
    value = re.search(r"\bvalue\s+(uniform|nonuniform)\s+(.*?);", block.group(1), re.S)
    if value is None:
        raise FoampileError(f"patch {patch} of {case / time_name / field} has no value")
    body = value.group(2)
    if value.group(1) == "nonuniform":
        body = body[body.index("(") :]  # past "List<vector> n"
    numbers = np.array([float(x) for x in re.findall(_NUMBER, body)])
    if "vector" in text.split("class", 1)[1].split(";", 1)[0].lower():
        return numbers.reshape(-1, 3)
    return numbers


def read_profiles(case: Path, ch: Channel, time_name: str) -> list[Profile]:
    """Each layer's profile at ``time_name``."""
    from fluidfoam import readmesh, readscalar, readvector  # slow to import, and prints

    c = str(case)
    y = np.asarray(readmesh(c, verbose=False)[1])
    u = np.asarray(readvector(c, time_name, "U", verbose=False))[0]
    p = np.asarray(readscalar(c, time_name, "p", verbose=False))
    nu = np.asarray(readscalar(c, time_name, "nu1", verbose=False))
    n = ch.cells * ch.columns

    def column(values: np.ndarray, k: int) -> np.ndarray:
        # A uniform field is read as one value (nu1 is, where every cell sits at the cap).
        values = np.broadcast_to(values, (n * len(ch.layers),))
        # blockMesh numbers a block's cells x fastest: rows of `columns` cells, floor to top.
        return values[k * n : (k + 1) * n].reshape(ch.cells, ch.columns).mean(axis=1)

    def patch(name: str, field: str, component: int | None) -> float:
        values = patch_values(case, time_name, field, name)
        return float(np.mean(values if component is None else values[:, component]))

    return [
        Profile(
            y=column(y, k), u=column(u, k), p=column(p, k), nu=column(nu, k),
            # noSlip writes no value (fluidfoam would fall back to the cell's); it is zero.
            floor_u=0.0 if layer.slip_length is None else patch(f"floor{k}", "U", 0),
            # slip writes no value either: it is the top cell's tangential velocity.
            top_u=patch(f"top{k}", "U", 0) if ch.top == "lid" else float(column(u, k)[-1]),
            top_nu=patch(f"top{k}", "nu1", None),
        )
        for k, layer in enumerate(ch.layers)
    ]


# --------------------------------------------------------------------------------------------
# Runs that are changed while they run (runTimeModifiable)


def start_interfoam(case: Path) -> subprocess.Popen[bytes]:
    """interFoam in the background, its output to log.interFoam (blockMesh must have run)."""
    log = open(case / "log.interFoam", "w")
    try:
        return subprocess.Popen(
            ["interFoam"], cwd=case, env=_env(case), stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL
        )
    finally:
        log.close()  # the child has its own descriptor


def wait_for_log(case: Path, pattern: str, process: subprocess.Popen[bytes], timeout: float = 60.0) -> re.Match[str]:
    """Poll log.interFoam until ``pattern`` matches a line; fail if the solver ends or time runs out."""
    regex = re.compile(pattern, re.MULTILINE)
    log = case / "log.interFoam"
    deadline = time.monotonic() + timeout
    while True:
        text = log.read_text(errors="replace") if log.exists() else ""
        if match := regex.search(text):
            return match
        if process.poll() is not None:
            raise FoampileError(f"interFoam ended (exit {process.returncode}) before {pattern!r}:\n{log_tail(log)}")
        if time.monotonic() > deadline:
            raise FoampileError(f"no {pattern!r} in {log} after {timeout:g} s:\n{log_tail(log)}")
        time.sleep(0.05)


def replace_file(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` in one step, so that a solver polling the file never reads half of it."""
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def stop_run(case: Path, process: subprocess.Popen[bytes], timeout: float = 60.0) -> None:
    """Ask interFoam to write and end (stopAt writeNow, read at the next step) and wait for it."""
    control = case / "system" / "controlDict"
    replace_file(control, re.sub(r"^stopAt\s+\w+;", "stopAt          writeNow;", control.read_text(), flags=re.M))
    try:
        code = process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.terminate()
        process.wait()
        raise FoampileError(f"interFoam in {case} did not stop within {timeout:g} s") from None
    if code != 0:
        raise FoampileError(f"interFoam failed in {case} (exit {code}):\n{log_tail(case / 'log.interFoam')}")


# --------------------------------------------------------------------------------------------
# The heap


@dataclass(frozen=True)
class Heap:
    """A wedge of grains leaning on the back wall with its free slope at ``slope`` degrees,
    h(x) = height - x tan(slope), in the collapse case of a scene (its walls, air and numerics)."""

    height: float
    slope: float  # [deg]

    @property
    def base(self) -> float:
        return self.height / math.tan(math.radians(self.slope))

    def surface(self, x: np.ndarray) -> np.ndarray:
        return np.clip(self.height - np.asarray(x) * math.tan(math.radians(self.slope)), 0.0, None)


def heap_alpha(heap: Heap, scene: Scene, samples: int = 16) -> np.ndarray:
    """The grain fraction of each cell of the scene's mesh below the heap's surface (the fraction
    of ``samples`` x ``samples`` points per cell, so the initial volume is right to about 1/samples^2)."""
    mesh = mesh_for(scene)
    sub = (np.arange(samples) + 0.5) / samples
    xs = (np.arange(mesh.nx)[:, None] + sub[None, :]).ravel() * mesh.dx
    ys = (np.arange(mesh.ny)[:, None] + sub[None, :]).ravel() * mesh.dy
    inside = ys[:, None] < heap.surface(xs)[None, :]
    return inside.reshape(mesh.ny, samples, mesh.nx, samples).mean(axis=(1, 3)).ravel()


def write_heap(case: Path, scene: Scene, library: Path, heap: Heap) -> Path:
    """The scene's collapse case with the heap in place of the rectangle (run it without setFields)."""
    case = write_case(scene, Path(case), library)
    alpha = heap_alpha(heap, scene)
    path = case / "0" / ALPHA_FIELD
    values = _nonuniform("scalar", [f"{a:.10g}" for a in alpha])
    text = path.read_text()
    if "internalField   uniform 0;" not in text:
        raise FoampileError(f"{path} does not have the template's uniform internalField")
    path.write_text(text.replace("internalField   uniform 0;", f"internalField   {values};", 1))
    return case
