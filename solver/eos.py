"""Tait equation of state (2.5.6) with B from the sound speed (2.5.7), gamma = 7.

P = B ((rho/rho0)^gamma - 1),  B = rho0 c0^2 / gamma,  c = c0 (rho/rho0)^((gamma-1)/2).
rho0 may be set below the fluid density (rho0_ratio < 1) to add a background pressure.
"""
from dataclasses import dataclass

import numpy as np

from .jit import njit

GAMMA = 7.0


@dataclass(frozen=True)
class Tait:
    rho0: float  # reference density of the EOS (rho0_ratio * fluid density)
    c0: float  # sound speed at rho0

    @property
    def B(self):
        return self.rho0 * self.c0 * self.c0 / GAMMA  # (2.5.7)

    def pressure(self, rho):
        return self.B * ((np.asarray(rho) / self.rho0) ** GAMMA - 1.0)  # (2.5.6)

    def density(self, p):
        """Inverse of (2.5.6): the density that gives pressure p."""
        return self.rho0 * (1.0 + np.asarray(p) / self.B) ** (1.0 / GAMMA)

    def sound_speed(self, rho):
        return self.c0 * (np.asarray(rho) / self.rho0) ** ((GAMMA - 1.0) / 2.0)

    def elastic_energy_per_mass(self, rho, rho_fluid):
        """u(rho) = int_{rho_fluid}^{rho} P/rho'^2 drho': du/dt = (P/rho^2) drho/dt (2.9.6-2.9.7)."""
        def prim(r):
            r = np.asarray(r, dtype=float)
            return self.B * ((r / self.rho0) ** GAMMA / ((GAMMA - 1.0) * r) + 1.0 / r)
        return prim(rho) - prim(rho_fluid)


@njit(cache=True)
def eos_fields(n, rho, rho0, B, c0, pr2, cs, p):
    """For particles 0..n-1: P/rho^2, sound speed and pressure (gamma = 7)."""
    for i in range(n):
        r = rho[i] / rho0
        r3 = r * r * r
        P = B * (r3 * r3 * r - 1.0)
        p[i] = P
        pr2[i] = P / (rho[i] * rho[i])
        cs[i] = c0 * r3
