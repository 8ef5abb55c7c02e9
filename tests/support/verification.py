"""Small cases with exact answers, to verify the grains' viscosity library in isolation.

Each case is a real run of the scene's solver (granularInterFoam by default) with the real ``libfoampile.so``; its physics files
(``transportProperties``, ``fvSchemes``, ``fvSolution``, ``turbulenceProperties``) are rendered
from the product's templates for a scene, so the rheology keys reach the library exactly as in a
collapse. Only the geometry, the boundaries and the time control are the case's own:

- a **channel**: independent grain layers, periodic along x (cyclic patches), each on its own
  floor (no slip or Navier slip, uniform or graded cells), under either a moving lid held at a
  pressure (simple shear, no gravity) or a free surface at p = 0 (a layer on an incline).
  Several layers share one mesh and one run: their blocks touch nothing, so each is its own flow.
- a **heap**: the collapse case of a scene with its rectangle replaced by a wedge.

``tests/test_rheology_*.py`` hold the results to the exact answers of ``support.rheology``;
``docs/rheology_figures.py`` plots them; docs/rheology.md explains each. Every OpenFOAM file is
read, written and run through foampile's own OpenFOAM layer (``foampile.openfoam``).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

import numpy as np

from foampile.case import ALPHA_FIELD, read_case, render_case, write_case
from foampile.errors import FoampileError
from foampile.openfoam import files
from foampile.openfoam.files import foam_number as num
from foampile.openfoam.tools import log_tail, run_tool, stop
from foampile.scene import GRAVITY, Mesh, Scene, resolve

from .foam import foam_file, mesh_cell_centres, nonuniform_list, patch_values, set_internal_field, start_tool

# The files a verification case takes from the product's templates.
PHYSICS_FILES = (
    "constant/transportProperties",
    "constant/turbulenceProperties",
    "system/fvSchemes",
    "system/fvSolution",
)

def run_tools(case: Path, *tools: str) -> float:
    """blockMesh then the case's solver (or the tools given), each to log.<tool>; returns the wall time [s]."""
    started = time.monotonic()
    for tool in tools or ("blockMesh", files.case_application(case)):
        run_tool(case, [tool])
    return time.monotonic() - started


@functools.lru_cache(maxsize=None)
def solver_log_path(case: Path) -> Path:
    """The log of the case's solver, log.<application> (read once: the runtime tests edit
    controlDict while the solver runs, and a half-written file cannot be parsed)."""
    return case / f"log.{files.case_application(case)}"


def solution_times(case: Path) -> list[str]:
    """The times interFoam wrote (not 0), in order."""
    return [t for t in files.written_times(case) if float(t) > 0]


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


def initial_pressure(ch: Channel) -> str:
    """p_rgh at rest: each layer's top pressure throughout (hydrostatic, since hRef is the top).

    The grains' viscosity is proportional to p, so a layer that starts at p = 0 would spend its
    first steps with no yield stress, which disturbs a flow that starts in steady shear.
    """
    per_cell = ch.cells * ch.columns
    return nonuniform_list("scalar", [num(layer.top_pressure) for layer in ch.layers for _ in range(per_cell)])


def initial_velocity(ch: Channel) -> str:
    if not ch.initial_shear:
        return "uniform (0 0 0)"
    rows = []
    for layer in ch.layers:
        y = cell_centres(ch.depth, ch.cells, layer.grading)
        rows += [f"({num(layer.lid_speed * yj / ch.depth)} 0 0)" for yj in y for _ in range(ch.columns)]
    return nonuniform_list("vector", rows)


def control_dict(library: Path, end_time: float, delta_t: float, write_interval: float,
                 solver: str = "granularInterFoam") -> str:
    return foam_file(
        "dictionary",
        "controlDict",
        f"""
application     {solver};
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


def write_channel(case: Path, scene: Scene, library: Path, ch: Channel) -> Path:
    """A channel case in ``case`` (created; must not exist): the scene's physics, the channel's geometry."""
    case = Path(case)
    case.mkdir(parents=True)
    # With alpha = 1 everywhere the implicit MULES predictor's residual has a vanishing
    # normalisation and its solver spins for 1000 sweeps a step; explicit MULES keeps alpha = 1.
    scene = dataclasses.replace(scene, interface=dataclasses.replace(scene.interface, semi_implicit=False))
    rendered = render_case(resolve(scene), library)
    texts = {name: rendered[name] for name in PHYSICS_FILES}
    texts.update(channel_fields(ch))
    texts["system/blockMeshDict"] = channel_block_mesh(ch)
    # The scene's solver, which the rendered fvSolution is for.
    texts["system/controlDict"] = control_dict(library, ch.end_time, ch.delta_t, ch.write_interval,
                                               scene.numerics.solver)
    gx, gy, gz = ch.gravity
    texts["constant/g"] = foam_file(
        "uniformDimensionedVectorField", "g", f"dimensions [0 1 -2 0 0 0 0];\nvalue ({num(gx)} {num(gy)} {num(gz)});"
    )
    texts["constant/hRef"] = foam_file(
        "uniformDimensionedScalarField", "hRef", f"dimensions [0 1 0 0 0 0 0];\nvalue {num(ch.depth)};"
    )
    if ch.top == "surface" and ch.slope:
        # The downslope part of gravity as the product's periodic layer has it (the bagnold preset).
        tilted = dataclasses.replace(scene, geometry=dataclasses.replace(scene.geometry, slope=ch.slope, periodic=True))
        texts["constant/fvOptions"] = render_case(resolve(tilted), library)["constant/fvOptions"]
    texts["case.foam"] = ""
    for name, text in texts.items():
        files.write_text(case / name, text)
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


def read_layer_profiles(case: Path, ch: Channel, time_name: str) -> list[Profile]:
    """Each layer's profile at ``time_name``."""
    y = mesh_cell_centres(case)[:, 1]
    u = files.read_vector(case, time_name, "U")[:, 0]
    p = files.read_scalar(case, time_name, "p")
    nu = files.read_scalar(case, time_name, "nu1")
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


def start_solver(case: Path) -> subprocess.Popen[bytes]:
    """The case's solver in the background, its output to its log (blockMesh must have run)."""
    return start_tool(case, [files.case_application(case)])


def solver_log(case: Path) -> list[files.LogLine]:
    """The lines of the solver's log that foampile reads, so far."""
    log = solver_log_path(case)
    text = log.read_text(errors="replace") if log.exists() else ""
    return [line for line in map(files.parse_log_line, text.splitlines()) if line is not None]


def latest_time(case: Path) -> float:
    """The solver's latest time step, from its log."""
    return max((line.values[0] for line in solver_log(case) if line.kind == "time"), default=0.0)


def wait_for_log(
    case: Path, what: str, seen: Callable[[files.LogLine], bool], process: subprocess.Popen[bytes],
    timeout: float = 60.0,
) -> None:
    """Poll the solver's log until a line ``seen`` accepts appears; fail if the solver ends or time runs out."""
    deadline = time.monotonic() + timeout
    while not any(seen(line) for line in solver_log(case)):
        if process.poll() is not None:
            raise FoampileError(f"the solver ended (exit {process.returncode}) before {what}:\n{log_tail(solver_log_path(case))}")
        if time.monotonic() > deadline:
            raise FoampileError(f"no {what} in {solver_log_path(case)} after {timeout:g} s")
        time.sleep(0.05)


def stop_run(case: Path, process: subprocess.Popen[bytes], timeout: float = 60.0) -> None:
    """Ask interFoam to write and end (stopAt writeNow, read at the next step) and wait for it."""
    files.set_entries(case / "system" / "controlDict", {"stopAt": "writeNow"})
    try:
        code = process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        stop(process)
        raise FoampileError(f"interFoam in {case} did not stop within {timeout:g} s") from None
    if code != 0:
        raise FoampileError(f"the solver failed in {case} (exit {code}):\n{log_tail(solver_log_path(case))}")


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


def heap_alpha(heap: Heap, mesh: Mesh, samples: int = 16) -> np.ndarray:
    """The grain fraction of each cell of the mesh below the heap's surface (the fraction of
    ``samples`` x ``samples`` points per cell, so the initial volume is right to about 1/samples^2)."""
    sub = (np.arange(samples) + 0.5) / samples
    xs = (np.arange(mesh.nx)[:, None] + sub[None, :]).ravel() * mesh.dx
    ys = (np.arange(mesh.ny)[:, None] + sub[None, :]).ravel() * mesh.dy
    inside = ys[:, None] < heap.surface(xs)[None, :]
    return inside.reshape(mesh.ny, samples, mesh.nx, samples).mean(axis=(1, 3)).ravel()


@dataclass(frozen=True)
class HeapMotion:
    """How a heap moved, by the heap tests' criteria: "holds" when, after the initial transient
    2 sqrt(H/g), the peak grain speed stays below 5 % of sqrt(g H) and the top drops by less than a
    fifth of the height; "fails" when the peak speed exceeds three times that and the top drops more."""

    height: float  # [m]
    peak_after: float  # [m/s] after the transient (NaN if the run ended before it)
    peak: float  # [m/s] over the whole run
    drop: float  # [m] of the top, first written profile to last

    @property
    def rest_speed(self) -> float:
        return 0.05 * math.sqrt(GRAVITY * self.height)

    @property
    def holds(self) -> bool:
        return self.peak_after < self.rest_speed and self.drop < self.height / 5

    @property
    def fails(self) -> bool:
        return self.peak > 3 * self.rest_speed and self.drop > self.height / 5


def heap_motion(history: dict[str, np.ndarray], heights: np.ndarray, height: float) -> HeapMotion:
    """A heap's motion from its run's history (read_history) and profiles' heights (read_profiles)."""
    speed = history["peak_speed_m_per_s"]
    after = history["time_s"] > 2.0 * math.sqrt(height / GRAVITY)
    return HeapMotion(
        height=height,
        peak_after=float(speed[after].max()) if after.any() else math.nan,
        peak=float(speed.max()),
        drop=float(heights[0].max() - heights[-1].max()),
    )


def write_heap(case: Path, scene: Scene, library: Path, heap: Heap) -> Path:
    """The scene's collapse case with the heap in place of the rectangle (run it without setFields)."""
    case = Path(case)
    write_case(scene, case, library)
    set_internal_field(case / "0" / ALPHA_FIELD, "scalar", heap_alpha(heap, read_case(case).mesh))
    return case
