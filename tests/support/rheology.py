"""The grains' viscosity laws in Python, and the exact answers the verification cases are held to.

The laws mirror ``openfoam_src/viscosityModels`` (granularViscosity and its two models) term by
term, so that a test can evaluate in Python what the compiled library must have computed:

    eta = mu p R(gamma_dot) [+ alpha],   nu = min(eta / rho, nu_max),   p = max(p, p_min)

with mu = sin(phi) (MohrCoulombVonMises) or mu(I) (muI), R the regularised 1/gamma_dot of the
chosen regularisation, and alpha added by the paper's and the bi_viscous regularisations. With
the interface stress "bulk" the library writes nu / max(alpha1, alpha_min) (``nu_written``). The exact solutions are those of docs/rheology.md: simple shear, the
Bagnold profile of a steady layer on an incline, the creep of that layer below mu_s, and plane
Couette flow over a Navier slip wall. Everything here is numpy on plain arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from foampile.scene import GRAVITY, Scene, steady_flow
from foampile.scene.steady_flow import i_of_mu  # noqa: F401 (the tests' name for it)

ArrayLike = float | np.ndarray


@dataclass(frozen=True)
class Law:
    """One grains' viscosity law with its regularisation: everything the C++ model reads."""

    model: str  # "MohrCoulombVonMises" or "muI"
    regularisation: str  # "paper", "cap", "exponential" or "bi_viscous"
    density: float  # rho [kg/m^3]
    friction_angle: float = 34.0  # phi [deg], MohrCoulombVonMises
    mu_s: float = 0.0  # muI
    mu_2: float = 0.0  # muI
    i0: float = 1.0  # muI
    diameter: float = 0.001  # d [m], muI
    alpha: float = 1.0  # [Pa s], paper
    beta: float = 0.075  # [1/s^2], paper
    strain_rate_scale: float = 0.5  # gamma_0 [1/s], exponential
    viscosity_cap: float = 2.0  # nu_max [m^2/s]
    pressure_floor: float = 0.0  # p_min [Pa]
    interface_stress: str = "mixture"  # or "bulk"
    interface_alpha_min: float = 0.01

    @classmethod
    def from_scene(cls, scene: Scene) -> "Law":
        from foampile.scene.derived import interface_alpha_min, interface_stress, viscosity_cap

        r = scene.rheology
        mu_s, mu_2, i0 = r.mu_i_coefficients()
        return cls(
            model=r.model,
            regularisation=r.regularisation,
            density=scene.grains.density,
            friction_angle=scene.grains.friction_angle,
            mu_s=mu_s,
            mu_2=mu_2,
            i0=i0,
            diameter=scene.grains.diameter,
            alpha=r.alpha,
            beta=r.beta,
            strain_rate_scale=r.strain_rate_scale,
            viscosity_cap=viscosity_cap(scene),
            pressure_floor=r.pressure_floor,
            interface_stress=interface_stress(scene),
            interface_alpha_min=interface_alpha_min(scene),
        )

    def inertial_number(self, gamma_dot: ArrayLike, p: ArrayLike) -> ArrayLike:
        """I = gamma_dot d / sqrt(p / rho), with the pressure floor applied."""
        p = np.maximum(p, self.pressure_floor)
        return gamma_dot * self.diameter / np.sqrt(p / self.density)

    def friction(self, gamma_dot: ArrayLike, p: ArrayLike) -> ArrayLike:
        """mu: sin(phi), or mu(I) = mu_s + (mu_2 - mu_s) / (1 + I0/I)."""
        if self.model == "MohrCoulombVonMises":
            return math.sin(math.radians(self.friction_angle)) + 0.0 * np.asarray(gamma_dot)
        # As the library evaluates it: I/I0 as a ratio of I sqrt(p) and I0 sqrt(p), so that p = 0
        # at a free surface gives mu_2 rather than 0/0.
        i_sqrt_p = np.asarray(gamma_dot) * self.diameter * math.sqrt(self.density)
        i0_sqrt_p = self.i0 * np.sqrt(np.maximum(p, self.pressure_floor))
        return self.mu_s + (self.mu_2 - self.mu_s) * i_sqrt_p / (i_sqrt_p + i0_sqrt_p + 1e-300)

    def inverse_shear_rate(self, gamma_dot: ArrayLike) -> ArrayLike:
        """The regularised 1/gamma_dot: eta = mu p times this (plus alpha for the paper's form)."""
        g = np.asarray(gamma_dot, dtype=float)
        if self.regularisation == "paper":
            return 1.0 / np.sqrt(g**2 + 4.0 * self.beta)
        if self.regularisation in ("cap", "bi_viscous"):
            return 1.0 / np.maximum(g, 1e-15)
        if self.regularisation == "exponential":
            x = np.maximum(g / self.strain_rate_scale, 1e-8)
            return -np.expm1(-x) / (x * self.strain_rate_scale)
        raise ValueError(f"unknown regularisation {self.regularisation!r}")

    def eta_uncapped(self, gamma_dot: ArrayLike, p: ArrayLike) -> ArrayLike:
        """Dynamic viscosity before the cap [Pa s]."""
        p = np.maximum(p, self.pressure_floor)
        eta = self.friction(gamma_dot, p) * p * self.inverse_shear_rate(gamma_dot)
        return eta + self.alpha if self.regularisation in ("paper", "bi_viscous") else eta

    def nu(self, gamma_dot: ArrayLike, p: ArrayLike) -> ArrayLike:
        """Kinematic viscosity, as the library writes it in nu1 [m^2/s]."""
        return np.minimum(self.eta_uncapped(gamma_dot, p) / self.density, self.viscosity_cap)

    def nu_written(self, gamma_dot: ArrayLike, p: ArrayLike, alpha1: ArrayLike) -> ArrayLike:
        """nu1 as the library writes it in a cell of grain fraction alpha1: with the interface stress
        "bulk", nu / max(alpha1, alpha_min), so that interFoam's mixing alpha1 rho nu1 gives the
        grains' whole stress; with "mixture", nu."""
        nu = self.nu(gamma_dot, p)
        if self.interface_stress == "bulk":
            return nu / np.maximum(alpha1, self.interface_alpha_min)
        return nu

    def shear_stress(self, gamma_dot: ArrayLike, p: ArrayLike) -> ArrayLike:
        """|tau| = rho nu gamma_dot [Pa]: what simple shear at gamma_dot and p must transmit."""
        return self.density * self.nu(gamma_dot, p) * np.asarray(gamma_dot)


def mu_of_i(i: ArrayLike, mu_s: float, mu_2: float, i0: float) -> ArrayLike:
    """Jop, Forterre & Pouliquen (2006): mu(I) = mu_s + (mu_2 - mu_s) / (1 + I0/I)."""
    i = np.asarray(i, dtype=float)
    return mu_s + (mu_2 - mu_s) * i / (i + i0)


# --------------------------------------------------------------------------------------------
# Exact solutions


def bagnold_profile(y: ArrayLike, depth: float, angle_deg: float, law: Law, g: float = GRAVITY) -> ArrayLike:
    """Steady mu(I) flow of a layer of depth h down a slope theta, no slip at y = 0, free at y = h:
    the package's own (foampile.scene.steady_flow, which post holds the bagnold preset to)."""
    return steady_flow.bagnold_profile(y, depth, angle_deg, law.mu_s, law.mu_2, law.i0, law.diameter, g)


def steady_layer_shear_rate(
    y: ArrayLike, depth: float, angle_deg: float, law: Law, g: float = GRAVITY
) -> np.ndarray:
    """gamma_dot(y) of a steady layer of depth h on a slope theta, for any of the laws.

    A steady layer carries tau = rho g sin(theta) (h - y) on p = rho g cos(theta) (h - y); at each
    depth the shear rate is the root of shear_stress(gamma_dot, p) = tau, which grows with
    gamma_dot for every law and regularisation (bisection on log gamma_dot). Raises ValueError
    where no shear rate carries tau: the layer accelerates and has no steady state.
    """
    theta = math.radians(angle_deg)
    s = np.clip(depth - np.atleast_1d(np.asarray(y, dtype=float)), 0.0, None)
    tau = law.density * g * math.sin(theta) * s
    p = law.density * g * math.cos(theta) * s
    lo, hi = np.full(s.shape, -30.0), np.full(s.shape, 8.0)  # log10 of gamma_dot [1/s]
    if np.any(law.shear_stress(10.0**hi, p) < tau * (1 - 1e-12)):
        raise ValueError(f"no steady layer at {angle_deg:g} deg: the law cannot carry its weight")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        low = law.shear_stress(10.0**mid, p) < tau
        lo, hi = np.where(low, mid, lo), np.where(low, hi, mid)
    return np.where(s > 0, 10.0 ** (0.5 * (lo + hi)), 0.0)


def steady_layer_profile(
    y: ArrayLike, depth: float, angle_deg: float, law: Law, g: float = GRAVITY, points: int = 20001
) -> np.ndarray:
    """u(y) of the steady layer (no slip at y = 0): the integral of steady_layer_shear_rate."""
    fine = np.linspace(0.0, depth, points)
    rate = steady_layer_shear_rate(fine, depth, angle_deg, law, g)
    u = np.concatenate(([0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(fine))))
    return np.interp(np.asarray(y, dtype=float), fine, u)


def capped_creep_profile(y: ArrayLike, depth: float, angle_deg: float, nu_max: float, g: float = GRAVITY) -> ArrayLike:
    """A layer below its static friction where the cap decides: a Newtonian film of viscosity nu_max,

        u(y) = g sin(theta) / nu_max (h y - y^2/2),   u(h) = g sin(theta) h^2 / (2 nu_max).

    Exact for the cap regularisation wherever mu p / (rho gamma_dot) > nu_max, which holds at every
    depth when tan(theta) < mu_s (then gamma_dot = g sin(theta) (h - y) / nu_max is below
    mu_s g cos(theta) (h - y) / nu_max).
    """
    y = np.asarray(y, dtype=float)
    return g * math.sin(math.radians(angle_deg)) / nu_max * (depth * y - 0.5 * y**2)


def couette_with_slip(y: ArrayLike, gap: float, lid_speed: float, slip_length: float) -> ArrayLike:
    """Plane Couette flow of a Newtonian fluid, a lid at y = gap moving at U, a Navier wall at y = 0:

        u(0) = b du/dy  ->  u(y) = U (y + b) / (gap + b),   u(0) = U b / (gap + b).
    """
    return lid_speed * (np.asarray(y, dtype=float) + slip_length) / (gap + slip_length)


def regularisation_error(law: Law, gamma_dot: ArrayLike, p: float) -> ArrayLike:
    """(tau/p) / mu - 1 in simple shear: how far the regularised law is from the exact one."""
    return law.shear_stress(gamma_dot, p) / (p * law.friction(gamma_dot, p)) - 1.0
