"""Axisymmetric columns with the real solver on coarse wedge meshes.

- A cone of grains on the axis, 5 cm high, its slope at 20 deg, below the paper's friction angle
  (34 deg), holds; at 50 deg it fails (the axisymmetric twin of test_rheology_heap.py, with its
  criteria). "Holds": after the initial transient, 2 sqrt(H/g), the peak grain speed stays below the
  product's rest speed (5 % of sqrt(g H)) and the top drops by less than a fifth of the height
  (measured: 8 mm in 0.5 s under the paper's creeping law; the apex of a cone has nothing to lean on);
  "fails": the peak speed of its collapse exceeds three times the rest speed and the top drops by
  more. (That peak was taken after the transient too, where the paper's creeping law kept the
  failing cone moving; a law that stops ends most of the collapse by 2 sqrt(H/g), its speed there
  0.10-0.11 m/s against the 0.105 m/s bound: issue 23.) The grain volume of the whole revolution,
  pi r^2 H / 3 for the cone, stays what it was.
- The preset lube2004-sand (a = 1, r_0 = 9.7 cm, 7 mm cells) through the command line: it comes to
  rest, conserves the cylinder's volume pi r_0^2 H to 1 % (the record is per whole revolution, so a
  per-metre or per-wedge volume would be off by orders of magnitude), and its runout radius falls
  in the band of Lube et al. 2004 at a = 1: (r_inf - r_0)/r_0 = 1.24 a, +/- 20 % (the spread of the
  laboratories' prefactors; Warnett et al. 2014 find them to depend on r_0/d), i.e. 0.99 to 1.49.
  Measured: 1.25 at 7 mm cells, 1.12 at 5 mm, 1.03 at 2.5 mm (docs/studies/axisymmetric): inside
  at each. Its summit is lowered (a > 0.74): h_inf < H. The report of it names the axisymmetric laws.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from foampile.case import read_case
from foampile.results import read_history, read_profiles
from foampile.scene import load_scene
from support.verification import Heap, heap_motion, run_tools, write_heap

pytestmark = pytest.mark.openfoam

CONE = 0.05  # [m] the cone's height
CONE_SCENE = [
    "geometry.kind=axisymmetric", f"pile.height={CONE}", "pile.length=0.05", "domain.length=0.2",
    "domain.height=0.065", "numerics.end_time=0.5", "numerics.write_interval=0.25",
    "rest.check_from=0.49",  # checked for the last 0.01 s only, less than rest.duration: the whole 0.5 s is recorded
]


def foampile(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "foampile", *args], capture_output=True, text=True, timeout=900)


@pytest.fixture(scope="module")
def column(tmp_path_factory: pytest.TempPathFactory, library: Path) -> Path:
    case = tmp_path_factory.mktemp("axisymmetric") / "lube"
    for args in (["setup", "--preset", "lube2004-sand", "--set", "numerics.cell_size=0.007", str(case)],
                 ["run", str(case)], ["post", str(case)], ["report", str(case), "-o", str(case / "report")]):
        result = foampile(*args)
        assert result.returncode == 0, f"foampile {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}"
    return case


# The shipped law at its default cap, the cap's top (10^4 m^2/s) with the shipped law and with mu(I),
# and issue 17's two crashes on the 50 deg cone (a floating-point exception in the momentum solve at
# t = 0.19 s: bi_viscous with the bulk interface at cap 100, and the paper's law at cap 100, which
# its viscosity, at most g H sin(phi) / (2 sqrt(beta)), about 0.5 m^2/s, never reaches);
# docs/studies/cones.py maps both laws over caps 2-10^4, Courant 0.25-1 and 5-2.5 mm cells (issue 23).
LAWS = {
    "shipped": [],
    "shipped-cap-1e4": ["rheology.viscosity_cap=10000"],
    "muI-cap-1e4": ["rheology.model=muI", "rheology.regularisation=cap", "rheology.viscosity_cap=10000"],
    "shipped-bulk-cap-100": ["rheology.interface_stress=bulk", "rheology.viscosity_cap=100"],
    "paper-cap-100": ["rheology.regularisation=paper", "rheology.viscosity_cap=100"],
}


@pytest.mark.parametrize("law", list(LAWS))
@pytest.mark.parametrize(("slope", "holds"), [(20.0, True), (50.0, False)])
def test_a_cone_holds_below_the_friction_angle_and_fails_above(tmp_path: Path, library: Path, slope: float,
                                                                holds: bool, law: str) -> None:
    scene = load_scene(preset="case-i", overrides=[*CONE_SCENE, *LAWS[law]])
    assert (slope < scene.grains.friction_angle) == holds
    case = write_heap(tmp_path / "cone", scene, library, Heap(height=CONE, slope=slope))
    run_tools(case)  # blockMesh, interFoam: the cone is in 0/alpha.grains
    history, heights = read_history(case), read_profiles(case, read_case(case)).heights
    motion = heap_motion(history, heights, CONE)
    assert (motion.holds if holds else motion.fails), motion
    volume = history["grain_volume_m2"]  # per whole revolution here: m^3
    cone = math.pi * (CONE / math.tan(math.radians(slope))) ** 2 * CONE / 3
    assert volume[0] == pytest.approx(cone, rel=0.03)  # the cells' fractions sample the cone's surface
    assert abs(volume[-1] / volume[0] - 1) < 0.01


def test_a_collapsing_column_conserves_the_cylinder_and_runs_out_as_lube_et_al(column: Path) -> None:
    s = json.loads((column / "post" / "summary.json").read_text())
    assert s["at_rest"] is True and s["status"] == "at_rest"
    assert abs(s["grain_volume_error"]) < 0.01
    history = np.loadtxt(column / "post" / "history.csv", delimiter=",", skiprows=1)
    assert history[0, 2] == pytest.approx(math.pi * 0.097**2 * 0.097, rel=1e-5)  # m^3: the whole cylinder
    r0, height = 0.097, 0.097
    normalised = (s["runout_m"] - r0) / r0
    assert 1.24 * 0.8 <= normalised <= 1.24 * 1.2
    assert s["final_height_m"] < height
    assert s["scene"]["geometry"]["kind"] == "axisymmetric"


def test_the_report_of_a_column_names_the_axisymmetric_laws(column: Path) -> None:
    html = (column / "report" / "index.html").read_text()
    assert "Lube, Huppert, Sparks &amp; Hallworth 2004" in html
    assert "Lajeunesse, Mangeney-Castelnau &amp; Vilotte 2004" in html
    assert "Balmforth" not in html  # the channel laws are not this scene's
