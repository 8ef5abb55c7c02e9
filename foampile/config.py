"""The scene: what a user says about a granular collapse, read from TOML and checked.

A scene is a tree of small frozen dataclasses, one per TOML table. Each field carries its unit,
its allowed range and a line of documentation in its metadata, so that loading, overriding,
validation, error messages and the documentation of the format all come from one place.

Presets are ordinary scene files shipped in ``foampile/presets/``; ``--set KEY=VALUE`` overrides
any key after the file is read (VALUE is a TOML value: ``38.75``, ``true``, ``"auto"``; a bare
word is taken as a string).
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Mapping, get_args, get_origin, get_type_hints

from .errors import FoampileError

PRESETS_DIR = Path(__file__).resolve().parent / "presets"
AUTO = "auto"

# Names that end up inside OpenFOAM dictionaries or file names: nothing that could open a new
# entry, a path or a shell word.
SAFE_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_.-]{0,63}$")


class ConfigError(FoampileError):
    """A scene value that is missing, of the wrong type or out of range; names the key."""


def _spec(
    doc: str,
    unit: str = "",
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
) -> dict[str, Any]:
    return {"doc": doc, "unit": unit, "gt": gt, "ge": ge, "lt": lt, "le": le}


def _f(default: Any, doc: str, unit: str = "", **bounds: float) -> Any:
    return field(default=default, metadata=_spec(doc, unit, **bounds))


@dataclass(frozen=True)
class Pile:
    """The initial rectangle of grains, leaning on the back wall (x = 0) and the floor (y = 0)."""

    length: float = _f(0.20, "initial length L of the pile along the channel", "m", gt=0)
    height: float = _f(0.10, "initial height H of the pile", "m", gt=0)

    @property
    def aspect_ratio(self) -> float:
        return self.height / self.length


@dataclass(frozen=True)
class Domain:
    """The box the flow lives in. "auto" sizes it from an estimate of the runout."""

    length: float | str = _f(AUTO, 'channel length, or "auto" (runout estimate x runout_margin)', "m", gt=0)
    height: float | str = _f(AUTO, 'box height, or "auto" (pile height x headroom)', "m", gt=0)
    runout_margin: float = _f(1.4, "auto length: factor on the estimated runout", "", ge=1, le=10)
    headroom: float = _f(1.15, "auto height: factor on the pile height", "", ge=1, le=10)


@dataclass(frozen=True)
class Grains:
    density: float = _f(2600.0, "grain material density (bulk, as the paper)", "kg/m^3", gt=0)
    friction_angle: float = _f(34.0, "internal friction angle phi", "deg", gt=0, lt=90)
    diameter: float = _f(0.001, "mean grain diameter d (mu(I)'s d; sets the default slip length)", "m", gt=0)


RheologyModel = Literal["MohrCoulombVonMises", "muI"]
Regularisation = Literal["paper", "cap", "exponential"]
MuIPreset = Literal["glass_beads", "lagree2011"]

# (mu_s, mu_2, I0) of the mu(I) presets: glass beads (Jop, Forterre & Pouliquen 2006) and the
# values Lagree, Staron & Popinet (2011) fitted to their contact-dynamics columns.
MU_I_PRESETS: dict[str, tuple[float, float, float]] = {
    "glass_beads": (math.tan(math.radians(20.9)), math.tan(math.radians(32.76)), 0.279),
    "lagree2011": (0.32, 0.60, 0.4),  # their mu_s = 0.32, delta mu = 0.28
}


@dataclass(frozen=True)
class Rheology:
    """The grains' viscosity eta = mu p / gamma_dot, regularised; docs/rheology.md.

    mu is sin(phi) for MohrCoulombVonMises (the paper's law) and mu(I) for muI. The
    regularisation keeps eta finite at rest: paper, eta = alpha + mu p / sqrt(gamma_dot^2 + 4 beta)
    (its Eq. 5); cap, eta = mu p / gamma_dot bounded only by viscosity_cap; exponential,
    eta = mu p (1 - exp(-gamma_dot / strain_rate_scale)) / gamma_dot. In all, p is
    max(p, pressure_floor) and nu = eta / rho <= viscosity_cap.
    """

    model: RheologyModel = _f(
        "MohrCoulombVonMises", "viscosity law: MohrCoulombVonMises (mu = sin phi, the paper) or muI (mu(I))"
    )
    regularisation: Regularisation = _f(
        "paper", "how eta stays finite at rest: paper (alpha, beta), cap (viscosity_cap only) or exponential"
    )
    alpha: float = _f(1.0, "viscosity floor alpha (the paper's Eq. 5; regularisation paper)", "Pa s", ge=0)
    beta: float = _f(
        0.075, "strain-rate regularisation beta (the paper's Eq. 5; regularisation paper)", "1/s^2", gt=0
    )
    strain_rate_scale: float = _f(
        0.5, "gamma_0 of regularisation exponential: eta at rest is mu p / gamma_0", "1/s", gt=0
    )
    viscosity_cap: float = _f(2.0, "cap on the grains' kinematic viscosity", "m^2/s", gt=0)
    pressure_floor: float = _f(0.0, "pressure floor in the yield stress (and in mu(I)'s I)", "Pa", ge=0)
    mu_i_preset: MuIPreset = _f(
        "glass_beads", "muI parameters: glass_beads (Jop et al. 2006) or lagree2011 (Lagree et al. 2011)"
    )
    mu_s: float | str = _f(AUTO, 'muI static friction coefficient mu_s, or "auto" (from mu_i_preset)', "", ge=0)
    mu_2: float | str = _f(AUTO, 'muI limiting friction coefficient mu_2, or "auto" (from mu_i_preset)', "", gt=0)
    i0: float | str = _f(AUTO, 'muI inertial number scale I0, or "auto" (from mu_i_preset)', "", gt=0)

    def mu_i_coefficients(self) -> tuple[float, float, float]:
        """(mu_s, mu_2, I0): the preset's, with any number given in the scene taking precedence."""
        preset = MU_I_PRESETS[self.mu_i_preset]
        given = (self.mu_s, self.mu_2, self.i0)
        return tuple(p if v == AUTO else float(v) for v, p in zip(given, preset, strict=True))  # type: ignore[return-value]


@dataclass(frozen=True)
class Air:
    density: float = _f(1.0, "air density (the paper's Table 2)", "kg/m^3", gt=0)
    viscosity: float = _f(1e-5, "air dynamic viscosity (the paper's Table 2)", "Pa s", gt=0)


@dataclass(frozen=True)
class Interface:
    # The paper's 2e-5 N/m (kept in its presets) changes nothing measurable here: 0 is the default.
    surface_tension: float = _f(0.0, "grain-air surface tension (the paper's stabiliser: 2e-5)", "N/m", ge=0)
    compression: float = _f(1.0, "VOF interface compression cAlpha", "", ge=0, le=4)


WallKind = Literal["no_slip", "slip", "partial_slip"]
TopKind = Literal["open", "slip"]


@dataclass(frozen=True)
class Walls:
    """Back wall (x = 0), floor (y = 0), far wall (x = domain length) and top."""

    back: WallKind = _f("partial_slip", "back wall: no_slip, slip or partial_slip")
    floor: WallKind = _f("partial_slip", "floor: no_slip, slip or partial_slip")
    far: WallKind = _f("no_slip", "far wall: no_slip, slip or partial_slip")
    top: TopKind = _f("open", "top: open (zero gauge pressure) or slip (closed box)")
    slip_length: float | str = _f(AUTO, 'Navier slip length b, or "auto" (two grain diameters)', "m", gt=0)


@dataclass(frozen=True)
class Numerics:
    cell_size: float = _f(0.005, "target cell size (snapped so the pile spans whole cells)", "m", gt=0)
    max_courant: float = _f(0.5, "maximum Courant number (adaptive time step)", "", gt=0, le=10)
    max_alpha_courant: float = _f(0.5, "maximum interface Courant number", "", gt=0, le=10)
    max_time_step: float | str = _f(
        AUTO, 'largest time step, or "auto" (80 dx^2 / rheology.viscosity_cap, the measured stability limit)',
        "s", gt=0,
    )
    write_interval: float = _f(0.05, "simulated time between written fields", "s", gt=0)
    end_time: float = _f(2.0, "end-time cap if the grains never come to rest", "s", gt=0)
    min_cells_across_pile: int = _f(4, "fewest cells across the pile's shorter side", "", ge=2, le=1000)
    gravity_ramp: float = _f(
        0.0, "gravity rises from 0 to g over this time (the paper: 0.01 s); 0 = full from the start", "s", ge=0
    )
    max_cells: int = _f(2_000_000, "refuse a mesh larger than this (a typo in a size, not a study)", "", ge=1)
    volume_tolerance: float = _f(
        0.01, "a run whose grain volume drifts further than this fraction is stopped", "", gt=0, le=1
    )


@dataclass(frozen=True)
class Rest:
    """The grains are at rest once their peak speed stays below `speed` for `duration`."""

    speed: float | str = _f(AUTO, 'peak grain speed at rest, or "auto" (5 % of sqrt(g H))', "m/s", gt=0)
    duration: float | str = _f(AUTO, 'how long it must hold, or "auto" (0.5 sqrt(H/g))', "s", gt=0)
    check_from: float | str = _f(AUTO, 'no stop before this time, or "auto" (2 sqrt(H/g))', "s", ge=0)


@dataclass(frozen=True)
class Post:
    runout_threshold: float | str = _f(
        AUTO, 'deposit thickness that counts for runout, or "auto" (1 % of H)', "m", gt=0
    )


@dataclass(frozen=True)
class Experiment:
    """A measured deposit to compare the run with: a profile (CSV) and/or its runout and height.

    The CSV format is in docs/reports.md (columns x_m,h_m in metres, an optional
    ``# citation: ...`` line). Any measurement needs a citation, here or in the CSV.
    """

    profile: str = _f("", "CSV of the measured deposit h(x) (x_m,h_m; docs/reports.md), relative to the scene file")
    citation: str = _f("", "where the measurement comes from (overrides the CSV's # citation line)")
    runout: float | str = _f(AUTO, 'measured runout l_inf, or "auto" (from the profile, if one is given)', "m", gt=0)
    final_height: float | str = _f(
        AUTO, 'measured final height h_inf, or "auto" (from the profile, if one is given)', "m", gt=0
    )


@dataclass(frozen=True)
class Scene:
    name: str = _f("scene", "a short name (letters, digits, _ . -)")
    description: str = _f("", "free text, kept in the case")
    pile: Pile = field(default_factory=Pile)
    domain: Domain = field(default_factory=Domain)
    grains: Grains = field(default_factory=Grains)
    rheology: Rheology = field(default_factory=Rheology)
    air: Air = field(default_factory=Air)
    interface: Interface = field(default_factory=Interface)
    walls: Walls = field(default_factory=Walls)
    numerics: Numerics = field(default_factory=Numerics)
    rest: Rest = field(default_factory=Rest)
    post: Post = field(default_factory=Post)
    experiment: Experiment = field(default_factory=Experiment)


GRAVITY = 9.81  # m/s^2


def _is_section(tp: Any) -> bool:
    return isinstance(tp, type) and dataclasses.is_dataclass(tp)


def _describe_range(meta: Mapping[str, Any]) -> str:
    parts = []
    for key, symbol in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
        if meta.get(key) is not None:
            parts.append(f"{symbol} {meta[key]:g}")
    return " and ".join(parts)


def _check_number(key: str, value: float, meta: Mapping[str, Any]) -> None:
    unit = f" {meta['unit']}" if meta.get("unit") else ""
    bad = (
        not math.isfinite(value)
        or (meta.get("gt") is not None and not value > meta["gt"])
        or (meta.get("ge") is not None and not value >= meta["ge"])
        or (meta.get("lt") is not None and not value < meta["lt"])
        or (meta.get("le") is not None and not value <= meta["le"])
    )
    if bad:
        raise ConfigError(f"{key} = {value:g}{unit} is out of range: allowed {_describe_range(meta)}{unit}")


def _coerce(key: str, value: Any, tp: Any, meta: Mapping[str, Any]) -> Any:
    """Check one leaf value against its annotated type and range; return it normalised."""
    origin = get_origin(tp)
    if origin is Literal:
        allowed = get_args(tp)
        if value not in allowed:
            raise ConfigError(f"{key} = {value!r} is not allowed: choose one of {', '.join(allowed)}")
        return value
    accepts_auto = origin is not None and str in get_args(tp)
    if accepts_auto and value == AUTO:
        return AUTO
    numeric = float if (tp is float or accepts_auto) else tp
    if numeric in (float, int):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            expected = "a number" + (' or "auto"' if accepts_auto else "")
            raise ConfigError(f"{key} = {value!r} is not {expected}")
        if numeric is int and not float(value).is_integer():
            raise ConfigError(f"{key} = {value!r} is not a whole number")
        value = numeric(value)
        _check_number(key, value, meta)
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{key} = {value!r} is not text")
        return value
    raise TypeError(f"unsupported scene type {tp!r} for {key}")  # a bug in the schema


def _build(cls: type, data: Mapping[str, Any], prefix: str) -> Any:
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = [k for k in data if k not in fields]
    if unknown:
        key = str(unknown[0])
        close = difflib.get_close_matches(key, list(fields), n=1)
        hint = f" (did you mean {prefix}{close[0]}?)" if close else f" (known: {', '.join(fields)})"
        # A key that is not a plain word is quoted, so that no newline or control character
        # reaches the one-line message.
        shown = key if key.isidentifier() else repr(key)
        raise ConfigError(f"unknown key {prefix}{shown}{hint}")
    values = {}
    for name, f in fields.items():
        if name not in data:
            continue
        key, tp = prefix + name, hints[name]
        if _is_section(tp):
            if not isinstance(data[name], Mapping):
                raise ConfigError(f"{key} must be a table ([{key}]), not {data[name]!r}")
            values[name] = _build(tp, data[name], key + ".")
        else:
            values[name] = _coerce(key, data[name], tp, f.metadata)
    return cls(**values)


def _check_rheology(rheology: Rheology) -> None:
    mu_s, mu_2, _ = rheology.mu_i_coefficients()
    if mu_2 <= mu_s:
        raise ConfigError(
            f"rheology.mu_2 = {mu_2:g} must exceed rheology.mu_s = {mu_s:g}: mu(I) grows from mu_s to mu_2"
        )


def _check_scene(scene: Scene) -> None:
    """Rules that involve more than one key."""
    if not SAFE_NAME.match(scene.name):
        raise ConfigError(
            f"name = {scene.name!r} is not allowed: 1-64 letters, digits, '_', '.' or '-', starting with a letter"
        )
    pile, domain = scene.pile, scene.domain
    # A pile as long as the channel is a layer: allowed, it is the simplest scene at rest.
    if domain.length != AUTO and float(domain.length) < pile.length:
        raise ConfigError(
            f"domain.length = {domain.length:g} m must be at least pile.length = {pile.length:g} m"
        )
    if domain.height != AUTO and float(domain.height) <= pile.height:
        raise ConfigError(
            f"domain.height = {domain.height:g} m must exceed pile.height = {pile.height:g} m"
        )
    shorter = min(pile.length, pile.height)
    cells = shorter / scene.numerics.cell_size
    needed = scene.numerics.min_cells_across_pile
    if cells < needed:
        raise ConfigError(
            f"numerics.cell_size = {scene.numerics.cell_size:g} m leaves {cells:.1f} cells across the pile's "
            f"shorter side ({shorter:g} m): allowed <= {shorter / needed:g} m "
            f"(numerics.min_cells_across_pile = {needed})"
        )
    _check_rheology(scene.rheology)


def _check_mesh_size(scene: Scene) -> None:
    from .domain import mesh_for  # domain builds on this module

    cell = scene.numerics.cell_size
    try:
        cells = mesh_for(scene).cells
    except (OverflowError, ValueError):
        cells = math.inf
    if cells > scene.numerics.max_cells:
        raise ConfigError(
            f"numerics.cell_size = {cell:g} m gives {cells:.3g} cells for this pile and domain: allowed at most"
            f" numerics.max_cells = {scene.numerics.max_cells} (raise it, or choose a larger cell size)"
        )


def scene_from_dict(data: Mapping[str, Any]) -> Scene:
    """Build and validate a scene from nested plain data (as read from TOML)."""
    scene = _build(Scene, data, "")
    _check_scene(scene)
    _check_mesh_size(scene)
    return scene


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    return dataclasses.asdict(scene)


def parse_override(assignment: str) -> tuple[list[str], Any]:
    """``"grains.friction_angle=38.75"`` -> (["grains", "friction_angle"], 38.75)."""
    key, sep, raw = assignment.partition("=")
    key = key.strip()
    if not sep or not key or not all(part.isidentifier() for part in key.split(".")):
        raise ConfigError(f"--set {assignment!r}: expected KEY=VALUE, e.g. grains.friction_angle=38.75")
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw  # a bare word such as no_slip
    return key.split("."), value


def apply_overrides(data: Mapping[str, Any], assignments: list[str]) -> dict[str, Any]:
    """A deep copy of ``data`` with each ``KEY=VALUE`` applied (validated later, by scene_from_dict)."""
    merged: dict[str, Any] = _deep_copy(data)
    for assignment in assignments:
        path, value = parse_override(assignment)
        table = merged
        for part in path[:-1]:
            child = table.setdefault(part, {})
            if not isinstance(child, dict):
                raise ConfigError(f"--set {assignment!r}: {part} is a value, not a table")
            table = child
        table[path[-1]] = value
    return merged


def _deep_copy(data: Mapping[str, Any]) -> dict[str, Any]:
    return {k: _deep_copy(v) if isinstance(v, Mapping) else v for k, v in data.items()}


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESETS_DIR.glob("*.toml"))


def preset_path(name: str) -> Path:
    path = PRESETS_DIR / f"{name}.toml"
    if not SAFE_NAME.match(name) or not path.is_file():
        raise ConfigError(f"preset {name!r} does not exist: choose one of {', '.join(preset_names())}")
    return path


def read_toml(path: Path) -> dict[str, Any]:
    try:
        with open(path, "rb") as stream:
            return tomllib.load(stream)
    except FileNotFoundError:
        raise ConfigError(f"scene file {path} does not exist") from None
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"scene file {path} is not valid TOML: {error}") from None


def load_scene(
    path: Path | None = None, *, preset: str | None = None, overrides: list[str] | None = None
) -> Scene:
    """Read a scene file or a preset, apply ``--set`` overrides, validate.

    Relative file paths in the scene (``experiment.profile``) are made absolute: a path from the
    file against the file's folder, a path from an override against the working directory (where
    the user typed it), so that the case keeps pointing at the same file wherever it runs.
    """
    if (path is None) == (preset is None):
        raise ConfigError("give either a scene file or --preset NAME")
    source = preset_path(preset) if preset is not None else Path(path)  # type: ignore[arg-type]
    data = _absolute_paths(read_toml(source), source.resolve().parent)
    scene = scene_from_dict(_absolute_paths(apply_overrides(data, overrides or []), Path.cwd()))
    from .experiments import check_experiment  # here: experiments builds on this module

    check_experiment(scene)
    return scene


# Scene keys that hold a file path.
PATH_KEYS = (("experiment", "profile"),)


def _absolute_paths(data: dict[str, Any], base: Path) -> dict[str, Any]:
    for table, key in PATH_KEYS:
        section = data.get(table)
        if isinstance(section, dict) and isinstance(section.get(key), str) and section[key]:
            section[key] = str((base / Path(section[key]).expanduser()).resolve())
    return data


def describe_keys() -> list[tuple[str, str, str, str]]:
    """(key, default, unit and range, meaning) for every leaf key: the scene format's documentation."""
    rows: list[tuple[str, str, str, str]] = []

    def walk(cls: type, prefix: str) -> None:
        hints = get_type_hints(cls)
        for f in dataclasses.fields(cls):
            tp = hints[f.name]
            if _is_section(tp):
                walk(tp, prefix + f.name + ".")
                continue
            meta = f.metadata
            allowed = ", ".join(get_args(tp)) if get_origin(tp) is Literal else _describe_range(meta)
            unit = " ".join(x for x in (meta.get("unit", ""), f"({allowed})" if allowed else "") if x)
            rows.append((prefix + f.name, repr(f.default), unit, meta.get("doc", "")))

    walk(Scene, "")
    return rows
