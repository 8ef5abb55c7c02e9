"""Domain sizing, mesh layout and the resolved "auto" values: pure Python."""

from __future__ import annotations

import math

import pytest

from foampile.scene import ResolvedScene, estimate_runout, load_scene, mesh_for, resolve


def test_runout_estimate_follows_the_glass_bead_laws() -> None:
    case_i = load_scene(preset="case-i")
    # a = 0.5: (l - L)/L = 1.2 a
    assert estimate_runout(case_i.pile) == pytest.approx(0.20 * (1 + 0.6))
    case_ii = load_scene(preset="case-ii")
    # a = 12.5: (l - L)/L = 1.9 a^(2/3)
    assert estimate_runout(case_ii.pile) == pytest.approx(0.02 * (1 + 1.9 * 12.5 ** (2 / 3)))


@pytest.mark.parametrize("preset", ["case-i", "case-ii"])
def test_mesh_faces_fall_on_the_pile_edges(preset: str) -> None:
    scene = load_scene(preset=preset)
    mesh = mesh_for(scene)
    assert scene.pile.length / mesh.dx == pytest.approx(round(scene.pile.length / mesh.dx))
    assert scene.pile.height / mesh.dy == pytest.approx(round(scene.pile.height / mesh.dy))
    assert mesh.length >= estimate_runout(scene.pile) * scene.domain.runout_margin - mesh.dx
    assert mesh.height > scene.pile.height
    assert max(mesh.dx, mesh.dy) <= scene.numerics.cell_size * 1.25


def test_explicit_domain_is_kept() -> None:
    scene = load_scene(preset="case-i", overrides=["domain.length=0.6", "domain.height=0.2"])
    mesh = mesh_for(scene)
    assert mesh.length == pytest.approx(0.6)
    assert mesh.height == pytest.approx(0.2)


def test_auto_values() -> None:
    scene = load_scene(preset="case-i", overrides=['walls.slip_length="auto"'])
    resolved = resolve(scene)
    assert resolved.slip_length == pytest.approx(2 * scene.grains.diameter)
    # 1 % of sqrt(g H) where the law stops (the presets' bi_viscous), 5 % where it creeps (paper)
    assert resolved.rest_speed == pytest.approx(0.01 * math.sqrt(9.81 * 0.1))
    paper = resolve(load_scene(preset="case-i", overrides=["rheology.regularisation=paper"]))
    assert paper.rest_speed == pytest.approx(0.05 * math.sqrt(9.81 * 0.1))
    assert resolved.runout_threshold == pytest.approx(0.001)
    # granularInterFoam's Courant number 0.5, to 4 digits
    assert resolved.max_courant == resolved.max_alpha_courant == 0.5
    dx = mesh_for(scene).smallest_spacing  # the preset's 4 mm, snapped to the pile's edges
    assert resolved.max_time_step == pytest.approx(0.5 * dx / (0.5 * math.sqrt(9.81 * 0.1)), rel=1e-3)
    assert resolved.pressure_correctors == 2 and resolved.pressure_solver == "GAMG"


def test_mu_i_takes_a_smaller_courant_number() -> None:
    """docs/model.md, "The time step and the law": mu(I) at granularInterFoam's 0.5 was not converged
    in the step (Case I's runout -1.2 % on halving it), nor at 0.25 on the peer scene (its height
    +1.21 %); at 0.177 it is."""
    def courant(*overrides: str) -> tuple[float, float]:
        resolved = resolve(load_scene(preset="case-i", overrides=list(overrides)))
        return resolved.max_courant, resolved.max_alpha_courant

    assert courant("rheology.model=muI") == (0.177, 0.177)
    # every cell's bound follows (twice the grains'), and the correctors stay granularInterFoam's 2
    mu_i = resolve(load_scene(preset="case-i", overrides=["rheology.model=muI"]))
    assert (mu_i.max_courant_all_cells, mu_i.pressure_correctors) == (0.354, 2)
    assert courant("rheology.model=muI", "numerics.max_courant=0.5") == (0.5, 0.5)
    assert courant("rheology.model=muI", "numerics.solver=interFoam") == (0.25, 0.25)
    assert courant() == (0.5, 0.5)
    assert resolve(load_scene(preset="mui-slot")).max_courant == 0.177
    # a steady layer does not accelerate: converged in time at the solver's 0.5 (docs/kinds.md)
    assert resolve(load_scene(preset="bagnold")).max_courant == 0.5
    assert resolve(load_scene(preset="bagnold", overrides=["rest.stop=rest"])).max_courant == 0.177


def test_pressure_correctors_grow_like_one_over_dx_with_interfoam_only() -> None:
    def resolved(cell: float, solver: str) -> ResolvedScene:
        return resolve(load_scene(preset="case-i", overrides=[f"numerics.cell_size={cell}", f"numerics.solver={solver}"]))

    cells = (0.01, 0.005, 0.0025, 0.00125)
    assert [resolved(c, "interFoam").pressure_correctors for c in cells] == [5, 5, 10, 20]
    assert [resolved(c, "granularInterFoam").pressure_correctors for c in cells] == [2, 2, 2, 2]
    reference = resolved(0.005, "interFoam")
    assert (reference.max_courant, reference.max_alpha_courant, reference.pressure_solver) == (0.25, 0.25, "PCG")
    assert resolve(load_scene(preset="case-i", overrides=["numerics.pressure_correctors=8"])).pressure_correctors == 8


def test_granular_correctors_double_above_the_default_cap_or_courant_number() -> None:
    """Issue 23's stability maps: above a cap of 1000 m^2/s two correctors lost the grain fraction's
    bounds on Case I at 2.5 mm (cap 10^4, Courant 0.5); four rest (tests/run/test_stiff_grains.py)."""
    def correctors(*overrides: str) -> int:
        return resolve(load_scene(preset="case-i", overrides=list(overrides))).pressure_correctors

    assert correctors("rheology.viscosity_cap=1000") == 2
    assert correctors("rheology.viscosity_cap=1001") == correctors("rheology.viscosity_cap=10000") == 4
    assert correctors("rheology.viscosity_cap=10000", "numerics.pressure_correctors=2") == 2  # as asked
    # and above the default Courant number (mu(I) at Courant 1 crashed or lost its bounds with two)
    assert correctors("numerics.max_courant=0.5") == 2 and correctors("numerics.max_courant=1") == 4
    # interFoam's own rule (0.025 m / dx) does not depend on the cap
    assert correctors("rheology.viscosity_cap=10000", "numerics.solver=interFoam") == correctors(
        "rheology.viscosity_cap=2", "numerics.solver=interFoam")


def test_mu_i_takes_the_grains_whole_stress_at_the_interface_and_the_shipped_law_the_mixture() -> None:
    """mu(I)'s film ran on ahead of its deposit with the mixture (1.3 % of the grains beyond runout +
    2 cm on the peer scene) and its deposit moved with the step at a floor of 0.01; with the bulk, a
    grains' Courant number of 1 crashed unless every cell's was held at 0.5. The shipped law leaves
    no tail (tests/results/test_thin_tail.py; docs/model.md)."""
    def interface(*overrides: str) -> tuple[str, float, float | None]:
        resolved = resolve(load_scene(preset="case-i", overrides=list(overrides)))
        return resolved.interface_stress, resolved.interface_alpha_min, resolved.max_courant_all_cells

    assert interface() == ("mixture", 0.01, 1.0)
    assert interface("rheology.model=muI") == ("bulk", 0.1, 0.354)
    assert interface("rheology.model=muI", "numerics.max_courant=1") == ("bulk", 0.1, 0.5)
    assert interface("rheology.model=muI", "numerics.max_courant=0.125") == ("bulk", 0.1, 0.25)
    assert interface("rheology.interface_stress=bulk") == ("bulk", 0.01, 1.0)  # the slopes', as measured
    assert interface("rheology.model=muI", "rheology.interface_stress=mixture") == ("mixture", 0.1, 0.354)
    assert interface("rheology.model=muI", "rheology.interface_alpha_min=0.01")[:2] == ("bulk", 0.01)  # as asked
    assert resolve(load_scene(preset="mui-slot")).interface_stress == "bulk"


def test_first_step_is_viscously_safe_for_a_large_cap() -> None:
    # With stock interFoam the grains start at rest with their viscosity at the cap: a first step at
    # the Courant guess (1.1e-4 s here, nu_max dt/dx^2 = 1700) diverged; 80 dx^2 / nu_max is the
    # measured-safe start. granularInterFoam's coupling starts at the Courant guess (issue 23).
    capped = ["numerics.cell_size=0.0025", 'rheology.model="muI"', 'rheology.regularisation="cap"',
              "rheology.viscosity_cap=100.0"]
    first = resolve(load_scene(preset="case-i", overrides=[*capped, "numerics.solver=interFoam"])).initial_time_step
    assert first == pytest.approx(80 * 0.0025**2 / 100.0, rel=0.05)
    granular = resolve(load_scene(preset="case-i", overrides=capped)).initial_time_step
    assert granular == pytest.approx(0.05 * 0.0025 / math.sqrt(9.81 * 0.1), rel=1e-2)
    # With the paper's cap of 2 m^2/s the Courant guess is the smaller one, as before.
    paper = resolve(load_scene(preset="case-i", overrides=["numerics.cell_size=0.005", "rheology.regularisation=paper"]))
    assert paper.initial_time_step == pytest.approx(0.05 * 0.005 / math.sqrt(9.81 * 0.1), rel=1e-2)  # 3 digits
