"""Plain data (as read from TOML) -> a checked ``Scene``, and back; the documentation of every key.

Every check names the key and what is allowed, in one line (``ConfigError``), because that line is
all the user sees.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
import re
import sys
import warnings
from typing import Any, Literal, Mapping, get_args, get_origin, get_type_hints

import numpy as np

from ..errors import ConfigError, FoampileWarning
from .derived import FIRST_STEP_VISCOUS_NUMBER, first_time_step, rest_check_from, rest_speed, runout_threshold
from .geometry import mesh_for, velocity_scale
from .schema import AUTO, FOAM_LARGEST, FOAM_SMALLEST, GRANULAR, Bed, Geometry, Rheology, Scene, Walls, foam_holds

# Names that end up inside OpenFOAM dictionaries or file names: nothing that could open a new
# entry, a path or a shell word.
SAFE_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_.-]{0,63}$")


def _is_section(tp: Any) -> bool:
    return isinstance(tp, type) and dataclasses.is_dataclass(tp)


def _describe_range(meta: Mapping[str, Any]) -> str:
    parts = []
    for key, symbol in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
        if meta.get(key) is not None:
            parts.append(f"{symbol} {meta[key]:g}")
    return " and ".join(parts)


# The largest magnitude a scene's number may have: what a float holds (the templates write floats,
# case.json is read back as floats). A whole number beyond it is refused, not overflowed.
LARGEST_NUMBER = sys.float_info.max
# How much of a number too long to show is quoted back: its first digits and its length.
SHOWN_DIGITS = 12


def plain(value: Any) -> Any:
    """A numpy scalar as the Python value it stands for (np.int64 an int, np.float32 a float, np.bool_ a
    bool), so that the Python API takes numpy's numbers as it takes Python's; anything else as it is."""
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (bool, int, float)):  # Python's own (bool is an Integral too)
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    return value


def finite_number(value: Any) -> float | None:
    """``value`` as a float if it is a number (not a bool) a float holds finitely, else None: a
    401-digit integer is None here, where ``float`` would raise OverflowError."""
    value = plain(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        number = float(value)
    except OverflowError:
        return None
    return number if math.isfinite(number) else None


def shown_number(value: Any) -> str:
    """A number as an error message quotes it: ``%g`` where a float holds it, else its first digits
    and how many there are (an integer of 401 digits is no line to print whole)."""
    if isinstance(value, int) and not isinstance(value, bool):
        digits = str(abs(value))
        if len(digits) > SHOWN_DIGITS:
            return f"{'-' if value < 0 else ''}{digits[:SHOWN_DIGITS]}... (a {len(digits)}-digit number)"
    try:
        return f"{value:g}"
    except (OverflowError, TypeError, ValueError):
        return repr(value)


def shown_value(value: Any) -> str:
    """Any value as an error message quotes it: a short repr, cut where it is long."""
    text = repr(value)
    return text if len(text) <= 3 * SHOWN_DIGITS else f"{text[:SHOWN_DIGITS]}... ({type(value).__name__})"


def shown_text(text: str) -> str:
    """Text an error message quotes back (a value as typed): whole if short, else its start and its length."""
    if len(text) <= 3 * SHOWN_DIGITS:
        return repr(text)
    return f"{text[:SHOWN_DIGITS]!r}... ({len(text)} characters)"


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
    if not foam_holds(value):
        raise ConfigError(
            f"{key} = {value:g}{unit} is out of range: OpenFOAM reads a magnitude of {FOAM_SMALLEST:g} or less as 0 and"
            f" none above {FOAM_LARGEST:g}: allowed {_describe_range(meta)}{unit}, within those"
        )


def _coerce(key: str, value: Any, tp: Any, meta: Mapping[str, Any]) -> Any:
    """Check one leaf value against its annotated type and range; return it normalised."""
    value = plain(value)
    origin = get_origin(tp)
    if origin is Literal:
        allowed = get_args(tp)
        if value not in allowed:
            raise ConfigError(f"{key} = {value!r} is not allowed: choose one of {', '.join(allowed)}")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key} = {value!r} is not true or false")
        return value
    accepts_auto = origin is not None and str in get_args(tp)
    if accepts_auto and value == AUTO:
        return AUTO
    # A count that may be "auto" (int | str) is a whole number all the same: 4.5 correctors are none.
    numbers = [t for t in (get_args(tp) if accepts_auto else (tp,)) if t in (int, float)]
    numeric = float if float in numbers else (int if numbers else tp)
    if numeric in (float, int):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            expected = ("a whole number" if numeric is int else "a number") + (' or "auto"' if accepts_auto else "")
            raise ConfigError(f"{key} = {value!r} is not {expected}")
        if isinstance(value, int) and finite_number(value) is None:  # a float cannot hold it
            allowed_range = _describe_range(meta)
            unit = f" {meta['unit']}" if meta.get("unit") else ""
            raise ConfigError(
                f"{key} = {shown_number(value)} is out of range: allowed {allowed_range}{unit}"
                f" (and no number beyond {LARGEST_NUMBER:.2g})"
            )
        if numeric is int and not float(value).is_integer():
            auto = ' or "auto"' if accepts_auto else ""
            raise ConfigError(
                f"{key} = {value!r} is not a whole number: allowed a whole number"
                f" {_describe_range(meta)}{auto}".rstrip()
            )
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
    # fullmatch: re's $ also matches before a final newline, which would reach every dictionary header.
    if not SAFE_NAME.fullmatch(scene.name):
        raise ConfigError(
            f"name = {scene.name!r} is not allowed: 1-64 ASCII letters (a-z, A-Z), digits, '_', '.' or '-',"
            " starting with a letter (it names OpenFOAM files)"
        )
    pile, domain = scene.pile, scene.domain
    # A pile as long as the channel is a layer: allowed, it is the simplest scene at rest.
    if domain.length != AUTO and float(domain.length) < pile.length:
        raise ConfigError(f"domain.length = {domain.length:g} m must be at least pile.length = {pile.length:g} m")
    if domain.height != AUTO and float(domain.height) <= pile.height:
        raise ConfigError(f"domain.height = {domain.height:g} m must exceed pile.height = {pile.height:g} m")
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
    _check_geometry(scene)
    _check_physics_and_rest(scene)
    _check_solver(scene)


def _check_solver(scene: Scene) -> None:
    """The rules of the chosen solver: the tighter ranges the schema gives a key for it (``solver``),
    the keys only another solver uses (``only``: there their default is the one value allowed), and
    granularInterFoam's need of the momentum predictor. The solver's own controls refuse the same
    values (openfoam_src/solvers/granularInterFoam/couplingControls.H)."""
    numerics = scene.numerics
    solver = numerics.solver
    for f in dataclasses.fields(numerics):
        value, meta = getattr(numerics, f.name), f.metadata
        key = f"numerics.{f.name}"
        if meta.get("only") and meta["only"] != solver and value != f.default:
            raise ConfigError(
                f"{key} = {_shown(value)} is a setting of numerics.solver = {meta['only']}: {solver} does not use it"
                f" (allowed: its default, {_shown(f.default)})"
            )
        bounds = meta.get("solver", {}).get(solver)
        if bounds and value != AUTO and not isinstance(value, bool):
            unit = f" {meta['unit']}" if meta.get("unit") else ""
            if any(not _within(float(value), bound, limit) for bound, limit in bounds.items()):
                allowed = _describe_range(bounds)
                raise ConfigError(
                    f"{key} = {float(value):g}{unit} is out of range for numerics.solver = {solver}:"
                    f" allowed {allowed}{unit}" + (' or "auto"' if f.default == AUTO else "")
                )
    if numerics.velocity_solver != "PBiCGStab" and numerics.velocity_preconditioner != AUTO:
        raise ConfigError(
            f"numerics.velocity_preconditioner = {_shown(numerics.velocity_preconditioner)} preconditions"
            f" PBiCGStab: numerics.velocity_solver = {_shown(numerics.velocity_solver)} takes none"
            ' (allowed: "auto", or numerics.velocity_solver = "PBiCGStab")'
        )
    if solver == GRANULAR and not numerics.momentum_predictor:
        raise ConfigError(
            "numerics.momentum_predictor = false is allowed with numerics.solver = interFoam only:"
            " granularInterFoam's coupling is built on the implicit momentum solve"
        )


def _within(value: float, bound: str, limit: float) -> bool:
    return {"gt": value > limit, "ge": value >= limit, "lt": value < limit, "le": value <= limit}[bound]


def _shown(value: Any) -> str:
    return (
        ("true" if value else "false")
        if isinstance(value, bool)
        else (repr(value) if isinstance(value, str) else f"{value:g}")
    )


# How far from their defaults the rest and runout thresholds may go before they stop meaning what
# they say (defaults: 1 % of sqrt(g H), 5 % under the paper's regularisation; 1 % of H): grains at a
# quarter of the collapse's speed scale are not at rest, and a deposit half the pile's height thick
# is no thin front.
MAX_REST_SPEED_FRACTION = 0.25
MAX_RUNOUT_THRESHOLD_FRACTION = 0.5


def _check_physics_and_rest(scene: Scene) -> None:
    """A scene whose run would end "at rest" without meaning it: each rule one line."""
    grains, air, numerics, pile = scene.grains, scene.air, scene.numerics, scene.pile
    if grains.density <= air.density:
        raise ConfigError(
            f"grains.density = {grains.density:g} kg/m^3 must exceed air.density = {air.density:g} kg/m^3:"
            " grains lighter than the air do not collapse"
        )
    check_from, end = rest_check_from(scene), numerics.end_time
    # A run to its end time (numerics.stop_at = end_time) does not stop at rest: any check_from will do.
    if scene.rest.check_from != AUTO and check_from >= end and numerics.stop_at == "rest":
        raise ConfigError(
            f"rest.check_from = {check_from:g} s must be before numerics.end_time = {end:g} s: the rest is"
            " checked from then on, so the run could never come to rest"
        )
    if numerics.gravity_ramp > 0 and numerics.gravity_ramp >= min(check_from, end):
        raise ConfigError(
            f"numerics.gravity_ramp = {numerics.gravity_ramp:g} s must end before the rest is checked"
            f" (rest.check_from = {check_from:.3g} s) and before numerics.end_time = {end:g} s:"
            " grains under part of gravity are not at rest"
        )
    speed_bound = MAX_REST_SPEED_FRACTION * velocity_scale(pile)
    if scene.rest.speed != AUTO and rest_speed(scene) >= speed_bound:
        raise ConfigError(
            f"rest.speed = {rest_speed(scene):g} m/s is out of range for this pile: allowed < {speed_bound:.3g} m/s"
            f" ({MAX_REST_SPEED_FRACTION:g} sqrt(g H); the default is 5 %)"
        )
    height_bound = MAX_RUNOUT_THRESHOLD_FRACTION * pile.height
    if scene.post.runout_threshold != AUTO and runout_threshold(scene) >= height_bound:
        raise ConfigError(
            f"post.runout_threshold = {runout_threshold(scene):g} m is out of range for this pile: allowed"
            f" < {height_bound:.3g} m ({MAX_RUNOUT_THRESHOLD_FRACTION:g} pile.height; the default is 1 %)"
        )


# The keys that mean something for a slot only: given for another kind they would be silently
# ignored, so they are refused instead. Within a slot, each model's own keys (slot_cells for the
# resolved one, wall_friction and wall_friction_speed for the other) are accepted for both, so
# that one study can run the same slot with either model.
_SLOT_KEYS = ("slot_width", "slot_model", "slot_cells", "wall_friction", "wall_friction_speed")


def _given(section: Geometry | Walls | Bed, name: str) -> bool:
    """Whether a key holds another value than its default (a default cannot be told from a key left out)."""
    default = next(f.default for f in dataclasses.fields(section) if f.name == name)
    return getattr(section, name) != default


def _check_geometry(scene: Scene) -> None:
    geometry, walls = scene.geometry, scene.walls
    kind = geometry.kind
    if kind != "slot":
        for name in _SLOT_KEYS:
            if _given(geometry, name):
                raise ConfigError(
                    f"geometry.{name} applies to geometry.kind = slot only (this scene is {kind}): remove it"
                )
        if _given(walls, "side"):
            raise ConfigError(f"walls.side applies to geometry.kind = slot only (this scene is {kind}): remove it")
    if kind == "axisymmetric" and _given(walls, "back"):
        raise ConfigError(
            f"walls.back = {walls.back!r}: an axisymmetric scene has no back wall (x = 0 is its axis): remove it"
        )
    _check_slope_and_bed(scene)
    if kind != "slot":
        return
    # The box as meshed (snapped to whole cells), the length setup prints.
    width, length = geometry.slot_width, mesh_for(scene).length
    if not 0 < width < length:
        raise ConfigError(
            f"geometry.slot_width = {width:g} m is out of range for a slot: allowed > 0 and < the domain's length"
            f" ({length:.3g} m)"
        )
    if geometry.slot_cells % 2:
        raise ConfigError(
            f"geometry.slot_cells = {geometry.slot_cells} is not allowed: give an even number (half the slot's width"
            " is meshed, with a symmetry plane at its middle)"
        )


def _check_slope_and_bed(scene: Scene) -> None:
    """Slopes, erodible beds and periodic layers (docs/kinds.md, "Slopes"): each rule one line."""
    geometry, kind, bed = scene.geometry, scene.geometry.kind, scene.bed
    if kind == "axisymmetric" and _given(geometry, "slope"):
        raise ConfigError(
            f"geometry.slope = {geometry.slope:g} deg applies to geometry.kind = plane or slot only: an axisymmetric"
            " column stands on a level floor (its axis is vertical): remove it"
        )
    if kind == "axisymmetric" and _given(bed, "thickness"):
        raise ConfigError(
            "bed.thickness applies to geometry.kind = plane or slot only (this scene is axisymmetric): remove it"
        )
    if bed.thickness >= scene.pile.height:
        raise ConfigError(
            f"bed.thickness = {bed.thickness:g} m is out of range: allowed < pile.height = {scene.pile.height:g} m"
        )
    if scene.rest.stop == "steady" and not geometry.periodic:
        raise ConfigError(
            'rest.stop = "steady" applies to a periodic layer only (geometry.periodic = true): a collapse ends at rest'
        )
    if not geometry.periodic:
        return
    refused = [
        (kind != "plane", f"geometry.kind = {kind!r}: a periodic layer is a plane scene"),
        (
            scene.domain.length != AUTO or scene.domain.height != AUTO,
            "domain.length and domain.height: a periodic layer fills its box (pile.length x pile.height)",
        ),
        (bed.thickness > 0, "bed.thickness: a periodic layer is its own bed"),
        (
            any(_given(scene.walls, name) for name in ("back", "far", "top")),
            "walls.back, walls.far and walls.top: a periodic layer has cyclic ends and a free surface on top",
        ),
        (
            scene.interface.semi_implicit,
            "interface.semi_implicit = true: a box full of grains needs explicit MULES (set it to false)",
        ),
    ]
    for wrong, why in refused:
        if wrong:
            raise ConfigError(f"geometry.periodic = true does not allow {why}")


def warn_ignored(scene: Scene) -> None:
    """Say so when a scene gives keys its model ignores (accepted, so that one study can run a slot
    with either model from the same --set): the wall-friction keys of a resolved slot."""
    geometry = scene.geometry
    if geometry.kind == "slot" and geometry.slot_model == "resolved":
        for name in ("wall_friction", "wall_friction_speed"):
            if _given(geometry, name):
                warnings.warn(
                    f"geometry.{name} = {getattr(geometry, name)!r} applies to geometry.slot_model = wall_friction:"
                    " this resolved slot meshes its side walls and ignores it",
                    FoampileWarning,
                    stacklevel=3,
                )


def _check_mesh_size(scene: Scene) -> None:
    cell = scene.numerics.cell_size
    try:
        mesh = mesh_for(scene)
        # As floats, whose product overflows to inf: the int count of a tiny cell size is too large to format.
        cells = float(mesh.nx) * float(mesh.ny) * float(mesh.nz)
    except (OverflowError, ValueError, ZeroDivisionError):
        cells = math.inf
    if cells > scene.numerics.max_cells:
        count = f"{cells:.3g}" if math.isfinite(cells) else "more than 1e308"
        raise ConfigError(
            f"numerics.cell_size = {cell:g} m gives {count} cells for this pile and domain: allowed at most"
            f" numerics.max_cells = {scene.numerics.max_cells} (raise it, or choose a larger cell size)"
        )
    first = first_time_step(scene, mesh)
    if not foam_holds(first):
        largest = FIRST_STEP_VISCOUS_NUMBER * mesh.smallest_spacing**2 / (10 * FOAM_SMALLEST)
        raise ConfigError(
            f"rheology.viscosity_cap = {scene.rheology.viscosity_cap:g} m^2/s gives a first time step of {first:.3g} s"
            f" (80 dx^2 / the cap) at numerics.cell_size = {cell:g} m, which OpenFOAM reads as 0 (below"
            f" {FOAM_SMALLEST:g}): allowed <= {largest:.3g} m^2/s at this cell size"
        )
    if scene.numerics.end_time < first:
        raise ConfigError(
            f"numerics.end_time = {scene.numerics.end_time:g} s is shorter than the first time step"
            f" ({first:.3g} s): allowed >= {first:.3g} s"
        )


def scene_from_dict(data: Mapping[str, Any], *, check_mesh: bool = True) -> Scene:
    """Build and validate a scene from nested plain data (as read from TOML).

    ``check_mesh=False`` skips the mesh-size guard, for a scene read back from a case whose mesh
    was already made (and recorded) at setup.
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f"a scene is a table of keys (a dict, as TOML reads a scene file), not {shown_value(data)}")
    scene = _build(Scene, data, "")
    _check_scene(scene)
    if check_mesh:
        _check_mesh_size(scene)
    return scene


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    return dataclasses.asdict(scene)


@dataclasses.dataclass(frozen=True)
class KeyInfo:
    """One leaf key of the scene format: its default (as the schema holds it), unit, allowed values, meaning."""

    key: str
    default: Any
    unit: str
    allowed: str
    doc: str

    @property
    def section(self) -> str:
        """The TOML table the key is in ("" for a top-level key such as name)."""
        return self.key.rpartition(".")[0]


def key_infos() -> list[KeyInfo]:
    """Every leaf key, in the schema's order: the scene format's documentation."""
    rows: list[KeyInfo] = []

    def walk(cls: type, prefix: str) -> None:
        hints = get_type_hints(cls)
        for f in dataclasses.fields(cls):
            tp = hints[f.name]
            if _is_section(tp):
                walk(tp, prefix + f.name + ".")
                continue
            meta = f.metadata
            allowed = ", ".join(get_args(tp)) if get_origin(tp) is Literal else _describe_range(meta)
            for solver, bounds in meta.get("solver", {}).items():
                allowed += f"; {solver}: {_describe_range(bounds)}"
            if meta.get("only"):
                allowed = f"{allowed}; {meta['only']} only" if allowed else f"{meta['only']} only"
            rows.append(KeyInfo(prefix + f.name, f.default, meta.get("unit", ""), allowed, meta.get("doc", "")))

    walk(Scene, "")
    return rows


def key_type(key: str) -> str | None:
    """What a leaf key holds: "number", "whole number", "true/false", "text" or "choice" (one of a
    few words); a number that may also be "auto" is a number. None for a key that does not exist."""
    cls: Any = Scene
    *sections, leaf = key.split(".")
    for part in sections:
        tp = get_type_hints(cls).get(part)
        if not _is_section(tp):
            return None
        cls = tp
    tp = get_type_hints(cls).get(leaf)
    if tp is None or _is_section(tp):
        return None
    if get_origin(tp) is Literal:
        return "choice"
    if tp is bool:
        return "true/false"
    numbers = [t for t in (get_args(tp) or (tp,)) if t in (int, float)]
    if numbers:
        return "whole number" if numbers == [int] else "number"
    return "text"


def describe_keys() -> list[tuple[str, str, str, str]]:
    """(key, default, unit and range, meaning) for every leaf key: the scene format's documentation."""
    rows = []
    for info in key_infos():
        unit = " ".join(x for x in (info.unit, f"({info.allowed})" if info.allowed else "") if x)
        default = ("true" if info.default else "false") if isinstance(info.default, bool) else repr(info.default)
        rows.append((info.key, default, unit, info.doc))
    return rows
