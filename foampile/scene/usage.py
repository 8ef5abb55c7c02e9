"""Which keys a scene uses: a key its law, regularisation, walls or kind never read changes nothing in
its run, so a fit of it would answer with confidence from identical runs (issue 26, F3).

The rules follow what the case is rendered from (templates/): each regularisation reads its own
coefficients only, each law its own, the slip length only a partial-slip wall, the grain diameter
only mu(I) and the default slip length.
"""

from __future__ import annotations

from .derived import interface_stress
from .schema import AUTO, Scene


def _walls(scene: Scene) -> list[str]:
    walls: list[str] = [scene.walls.back, scene.walls.floor, scene.walls.far]
    if scene.geometry.kind == "slot":
        walls.append(scene.walls.floor if scene.walls.side == AUTO else scene.walls.side)
    return walls


def unused_because(scene: Scene, key: str) -> str | None:
    """Why ``scene`` does not use ``key`` (the scene's setting that makes it unused), or None if it does."""
    rheology, name = scene.rheology, key.rsplit(".", 1)[-1]
    if key == "rheology.beta" and rheology.regularisation != "paper":
        return f"rheology.regularisation = {rheology.regularisation}: {name} is the paper regularisation's"
    if key == "rheology.alpha" and rheology.regularisation not in ("paper", "bi_viscous"):
        return (
            f"rheology.regularisation = {rheology.regularisation}: {name} is the paper and bi_viscous regularisations'"
        )
    if key == "rheology.viscosity_cap" and rheology.regularisation == "exponential":
        return None  # the exponential law's viscosity at rest is its own, but the cap still bounds it
    if key == "rheology.interface_alpha_min" and interface_stress(scene) != "bulk":
        given = rheology.interface_stress
        said = given if given != AUTO else f"{given} ({interface_stress(scene)} for {rheology.model})"
        return f"rheology.interface_stress = {said}: {name} is the bulk interface's"
    if key == "rheology.strain_rate_scale" and rheology.regularisation != "exponential":
        return f"rheology.regularisation = {rheology.regularisation}: {name} is the exponential regularisation's"
    if key in ("rheology.mu_s", "rheology.mu_2", "rheology.i0", "rheology.mu_i_preset") and rheology.model != "muI":
        return f"rheology.model = {rheology.model}: {name} is the muI law's"
    if key == "grains.friction_angle" and rheology.model != "MohrCoulombVonMises":
        return (
            f"rheology.model = {rheology.model}: the friction angle is the MohrCoulombVonMises law's (muI: mu_s, mu_2)"
        )
    partial_slip = "partial_slip" in _walls(scene)
    if key == "walls.slip_length" and not partial_slip:
        return "no wall is partial_slip: the slip length is a partial-slip wall's"
    if key == "grains.diameter" and rheology.model != "muI" and (scene.walls.slip_length != AUTO or not partial_slip):
        return (
            "rheology.model = MohrCoulombVonMises and the slip length is not derived from it: the diameter is the"
            " muI law's and the default slip length's"
        )
    if key in ("geometry.wall_friction", "geometry.wall_friction_speed") and not (
        scene.geometry.kind == "slot" and scene.geometry.slot_model == "wall_friction"
    ):
        return f"{name} is a wall_friction slot's (geometry.kind = slot, geometry.slot_model = wall_friction)"
    return None
