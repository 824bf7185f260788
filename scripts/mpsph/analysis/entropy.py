"""Entropic function, the S06 critical entropy A_crit and the hot/cold split (physics.md §1, §9)."""

from __future__ import annotations

import numpy as np

from .. import constants as c
from ..units import GADGET_UNITS, Units


def mu_for_temperature(temperature_k) -> float | np.ndarray:
    """μ of the code's T ↔ u convention (physics.md §1, core/units.hpp ``gas_u``):
    fully ionised primordial gas at T ≥ 1e4 K, neutral below."""
    t = np.asarray(temperature_k, dtype=np.float64)
    mu = np.where(t >= c.IONISATION_TEMPERATURE_K, c.MU_IONISED, c.MU_NEUTRAL)
    return float(mu) if mu.ndim == 0 else mu


def u_from_temperature(temperature_k, mu: float = c.MU_IONISED, units: Units = GADGET_UNITS,
                       gamma: float = c.GAMMA):
    """Specific internal energy in code units: u = k_B T / ((γ-1) μ m_p) / U_V²."""
    u_cgs = c.BOLTZMANN_CGS * np.asarray(temperature_k) / ((gamma - 1.0) * mu * c.PROTON_MASS_G)
    return u_cgs / units.velocity_cm_s**2


def temperature_from_u(u, mu: float = c.MU_IONISED, units: Units = GADGET_UNITS,
                       gamma: float = c.GAMMA):
    """Inverse of :func:`u_from_temperature` (K)."""
    return (np.asarray(u) * units.velocity_cm_s**2 * (gamma - 1.0) * mu * c.PROTON_MASS_G
            / c.BOLTZMANN_CGS)


def density_to_internal(rho_cgs, units: Units = GADGET_UNITS, h: float = 0.7):
    """Physical density (g cm^-3) in h-scaled code units: ρ_int = ρ_cgs / (U_ρ h²)."""
    return np.asarray(rho_cgs) / (units.density_cgs * h**2)


def entropy_from_u(u, rho, gamma: float = c.GAMMA):
    """A = P / ρ^γ = (γ-1) u ρ^(1-γ), code units (the snapshot's Entropy dataset)."""
    return (gamma - 1.0) * np.asarray(u) * np.asarray(rho) ** (1.0 - gamma)


def a_crit(temperature_k: float = 2.0 * c.T_STAR_K, density_cgs: float = 0.1 * c.RHO_STAR_CGS,
           mu: float = c.MU_IONISED, units: Units = GADGET_UNITS, h: float = 0.7,
           gamma: float = c.GAMMA) -> float:
    """S06 critical entropy A_crit = A(T = 2T*, ρ = 0.1ρ*) in code units.

    Use the same μ (T ↔ u convention) as the code that wrote the snapshot
    (:func:`mu_for_temperature` gives mpsph's: μ_ionised at 2T* = 8e4 K);
    physics.md §1 gives 1.470e6 for μ_ionised and h = 0.7.
    """
    u = u_from_temperature(temperature_k, mu, units, gamma)
    return float(entropy_from_u(u, density_to_internal(density_cgs, units, h), gamma))


def hot_cold_split(entropy, a_critical: float):
    """Boolean masks (hot, cold): hot ≡ A ≥ A_crit, cold ≡ A < A_crit (S06 §2.1.2)."""
    a = np.asarray(entropy)
    hot = a >= a_critical
    return hot, ~hot
