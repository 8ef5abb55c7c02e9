"""What a run is compared with: the published laws of 2D column collapse, and measured deposits.

Two kinds of reference:

- **Built-in laws** (``LAWS``), the ones in the project's reference notes, each with its citation,
  how firm it is ("abstract": the paper's own abstract; "secondary": quoted by others) and its
  uncertainty. They relate the normalised runout (l_inf - L)/L and the height ratio H/h_inf to
  the aspect ratio a = H/L. Balmforth & Kerswell (2005) published exponents only: their
  prefactors depend on the material and are not available here, so a report can only compare
  slopes with them (``fit_prefactor``).
- **A measured deposit** attached to a scene (``[experiment]``): a CSV of x and h in metres with
  a citation, and/or the measured runout and final height. The format is in docs/reports.md.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from .config import AUTO, ConfigError, Scene
from .errors import FoampileError

Quantity = Literal["runout", "height"]

BALMFORTH_KERSWELL = "Balmforth & Kerswell 2005, J. Fluid Mech. 538, 399-428"
LAJEUNESSE_LUBE = (
    "Lajeunesse, Monnier & Homsy 2005, Phys. Fluids 17, 103302; Lube et al. 2005, Phys. Rev. E 72, 041301"
)
LAJEUNESSE = "Lajeunesse, Monnier & Homsy 2005, Phys. Fluids 17, 103302"


@dataclass(frozen=True)
class PowerLaw:
    """A law y = prefactor * a**exponent for a in ``a_range``.

    y is (l_inf - L)/L for ``quantity == "runout"`` and H/h_inf for ``"height"``.
    ``prefactor`` is None when only the exponent was published.
    """

    key: str
    label: str
    quantity: Quantity
    exponent: float
    exponent_uncertainty: float  # +/- on the exponent (0: none stated)
    prefactor: float | None
    prefactor_uncertainty: float  # relative +/- on the prefactor (0: none stated)
    a_range: tuple[float, float]
    citation: str
    firmness: Literal["abstract", "secondary"]
    note: str = ""

    def __call__(self, a: np.ndarray | float) -> np.ndarray:
        if self.prefactor is None:
            raise ValueError(f"{self.key}: only the exponent is published; use fit_prefactor")
        return self.prefactor * np.asarray(a, dtype=float) ** self.exponent

    def applies(self, a: float) -> bool:
        return self.a_range[0] <= a <= self.a_range[1]

    def range_text(self) -> str:
        """Where the law applies, e.g. 'for a <= 3' ('' when everywhere)."""
        low, high = self.a_range
        if low > 0 and math.isfinite(high):
            return f"for {low:g} <= a <= {high:g}"
        if low > 0:
            return f"for a >= {low:g}"
        return f"for a <= {high:g}" if math.isfinite(high) else ""

    def describe(self) -> str:
        """The law as one line, e.g. '(l_inf - L)/L = 1.2 a^1 (+/- 20 %)'."""
        y = "(l_inf - L)/L" if self.quantity == "runout" else "H/h_inf"
        exponent = f"{self.exponent:.3g}"
        if self.exponent_uncertainty:
            exponent = f"({exponent} +/- {self.exponent_uncertainty:.2g})"
        if self.prefactor is None:
            return f"{y} ~ a^{exponent} (prefactor not published)"
        spread = f" (+/- {100 * self.prefactor_uncertainty:.0f} %)" if self.prefactor_uncertainty else ""
        return f"{y} = {self.prefactor:g} a^{exponent}{spread}"


LAWS: tuple[PowerLaw, ...] = (
    PowerLaw(
        "lajeunesse_lube_small_a", "glass beads, small a", "runout", 1.0, 0.0, 1.2, 0.20, (0.0, 3.0),
        LAJEUNESSE_LUBE, "secondary", "below a of about 2-3; treat as +/- 20 %",
    ),
    PowerLaw(
        "lajeunesse_lube_large_a", "glass beads, large a", "runout", 2.0 / 3.0, 0.0, 1.9, 0.20, (3.0, math.inf),
        LAJEUNESSE_LUBE, "secondary", "above a of about 2-3; treat as +/- 20 %",
    ),
    PowerLaw(
        "balmforth_kerswell_wide_runout", "B&K wide channel", "runout", 0.9, 0.1, None, 0.0, (0.0, math.inf),
        BALMFORTH_KERSWELL, "abstract", "four granular media, grit among them",
    ),
    PowerLaw(
        "balmforth_kerswell_narrow_runout", "B&K narrow slot", "runout", 0.65, 0.05, None, 0.0, (0.0, math.inf),
        BALMFORTH_KERSWELL, "abstract", "slots about 10 grain diameters wide",
    ),
    PowerLaw(
        "balmforth_kerswell_wide_height", "B&K wide channel", "height", 0.6, 0.0, None, 0.0, (0.0, math.inf),
        BALMFORTH_KERSWELL, "abstract", "no uncertainty stated for this exponent",
    ),
    PowerLaw(
        "balmforth_kerswell_narrow_height", "B&K narrow slot", "height", 0.5, 0.0, None, 0.0, (0.0, math.inf),
        BALMFORTH_KERSWELL, "abstract", "no uncertainty stated for this exponent",
    ),
    PowerLaw(
        "lajeunesse_truncated", "truncated deposit", "height", 0.0, 0.0, 1.0, 0.0, (0.0, 0.7),
        LAJEUNESSE, "secondary", "for a below about 0.7 the top of the pile is untouched: h_inf = H",
    ),
)


def law(key: str) -> PowerLaw:
    for candidate in LAWS:
        if candidate.key == key:
            return candidate
    raise KeyError(key)


def glass_bead_runout(a: np.ndarray | float) -> np.ndarray:
    """(l_inf - L)/L from the two glass-bead branches, the smaller of the two (they cross at a = 3.97)."""
    return np.minimum(law("lajeunesse_lube_small_a")(a), law("lajeunesse_lube_large_a")(a))


def fit_prefactor(exponent: float, a: np.ndarray, y: np.ndarray) -> float:
    """The prefactor c of y = c a^exponent that fits (a, y) best in log space (a published slope, our level)."""
    a, y = np.asarray(a, dtype=float), np.asarray(y, dtype=float)
    return float(np.exp(np.mean(np.log(y) - exponent * np.log(a))))


def fit_power_law(a: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """(prefactor, exponent) of the least-squares line through (log a, log y)."""
    exponent, log_prefactor = np.polyfit(np.log(np.asarray(a, dtype=float)), np.log(np.asarray(y, dtype=float)), 1)
    return float(np.exp(log_prefactor)), float(exponent)


# ---------------------------------------------------------------------------------------------
# A measured deposit


@dataclass(frozen=True)
class MeasuredProfile:
    """A measured deposit h(x), x from the back wall, both in metres."""

    x: np.ndarray
    h: np.ndarray
    citation: str  # from the CSV's "# citation:" line; "" if it has none
    path: Path


CITATION_PREFIX = "citation:"
REQUIRED_COLUMNS = ("x_m", "h_m")


def read_profile_csv(path: Path) -> MeasuredProfile:
    """Read a measured deposit; the format is in docs/reports.md. Raises FoampileError naming the line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FoampileError(f"experiment profile {path} does not exist") from None
    except (OSError, UnicodeDecodeError) as error:
        raise FoampileError(f"experiment profile {path} cannot be read: {error}") from None

    citation = ""
    rows: list[tuple[int, list[str]]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            comment = stripped.lstrip("#").strip()
            if comment.lower().startswith(CITATION_PREFIX):
                citation = comment[len(CITATION_PREFIX):].strip()
            continue
        rows.append((number, next(csv.reader([stripped]))))
    if not rows:
        raise FoampileError(f"experiment profile {path}: no header line (expected {','.join(REQUIRED_COLUMNS)})")
    header_line, header = rows[0]
    header = [name.strip() for name in header]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise FoampileError(
            f"experiment profile {path}, line {header_line}: the header must name the columns"
            f" {', '.join(REQUIRED_COLUMNS)} (metres); it has {', '.join(header)}"
        )
    ix, ih = header.index("x_m"), header.index("h_m")
    x, h = [], []
    for number, cells in rows[1:]:
        try:
            xv, hv = float(cells[ix]), float(cells[ih])
        except (IndexError, ValueError):
            raise FoampileError(f"experiment profile {path}, line {number}: expected numbers in x_m and h_m") from None
        if not (math.isfinite(xv) and math.isfinite(hv)) or xv < 0 or hv < 0:
            raise FoampileError(f"experiment profile {path}, line {number}: x_m and h_m must be finite and >= 0")
        if x and xv <= x[-1]:
            raise FoampileError(f"experiment profile {path}, line {number}: x_m must increase from line to line")
        x.append(xv)
        h.append(hv)
    if len(x) < 2:
        raise FoampileError(f"experiment profile {path}: needs at least two rows of data")
    return MeasuredProfile(np.array(x), np.array(h), citation, path)


@dataclass(frozen=True)
class Measurement:
    """What a scene's ``[experiment]`` says, made concrete: the values a report compares with."""

    citation: str
    profile: MeasuredProfile | None
    runout_m: float | None
    final_height_m: float | None
    runout_from: Literal["given", "profile", "none"]
    final_height_from: Literal["given", "profile", "none"]


def measurement_for(scene: Scene) -> Measurement | None:
    """The scene's measurement, or None if it has none; reads the profile CSV if one is given.

    A runout or height left "auto" is taken from the profile with the simulation's own definitions
    (the runout threshold ``post.runout_threshold``, the largest h), so both sides are measured alike.
    """
    spec = scene.experiment
    if not spec.profile and spec.runout == AUTO and spec.final_height == AUTO:
        return None  # before the imports below: every scene load comes through here
    from .domain import resolve  # the runout threshold of the scene
    from .post import runout  # the same runout definition as the simulation's

    profile = read_profile_csv(Path(spec.profile)) if spec.profile else None
    if spec.runout != AUTO:
        runout_m, runout_from = float(spec.runout), "given"
    elif profile is not None:
        runout_m, runout_from = runout(profile.x, profile.h, resolve(scene).runout_threshold), "profile"
    else:
        runout_m, runout_from = None, "none"
    if spec.final_height != AUTO:
        height_m, height_from = float(spec.final_height), "given"
    elif profile is not None:
        height_m, height_from = float(profile.h.max()), "profile"
    else:
        height_m, height_from = None, "none"
    citation = spec.citation or (profile.citation if profile else "")
    return Measurement(citation, profile, runout_m, height_m, runout_from, height_from)  # type: ignore[arg-type]


def check_experiment(scene: Scene) -> None:
    """Refuse, as a scene error, a measurement that cannot be read or has no citation."""
    try:
        measurement = measurement_for(scene)
    except FoampileError as error:
        raise ConfigError(f"experiment.profile: {error}") from None
    if measurement is not None and not measurement.citation:
        raise ConfigError(
            "experiment: a measurement needs a citation: set experiment.citation, or put a"
            " '# citation: ...' line in the profile CSV"
        )
