"""Taylor-Green vortices in the periodic unit square (U = 1, L = 1, nu = 1/re).

u = -cos(2 pi x) sin(2 pi y), v = sin(2 pi x) cos(2 pi y); the steady Euler pressure
p = -(rho/4)(cos 4 pi x + cos 4 pi y) sets the initial density through the inverse of (2.5.6).
Velocities decay as exp(-8 pi^2 nu t), the kinetic energy as exp(-16 pi^2 nu t).
With `density: summation` the initial density is the lattice sum (uniform), so such a run starts without the
Euler pressure field (an acoustic transient follows).
"""
import numpy as np

from ..eos import Tait
from .base import FLUID, SceneSetup, check_resolution, lattice
from .params import Param

NAME = "taylor_green"
DOC = "Taylor-Green vortices in the periodic unit square (U = 1, L = 1, rho = 1)"
PARAMS = [
    Param("nx", 50, "-", "particles per side", int, minimum=4),
    Param("re", 100.0, "-", "Reynolds number U L / nu", float, minimum=0.0, exclusive_minimum=True),
    Param("shifting", 17.0, "-", "particle shifting strength A of dr = -kappa h^2 grad C, kappa = min(A U dt / h, "
          "0.9 x the stability bound) (beyond the thesis; 17 gives kappa = 0.68 at the default time step, just under "
          "the cap 0.707 of Wendland C2, so the strength is per unit time; 0 = the thesis method, which lets the "
          "lattice collapse into lines at the hyperbolic points and decays too fast)", float, minimum=0.0),
    Param("jitter", 0.0, "dp", "random displacement of the initial lattice, uniform in +-jitter/2 (seeded)",
          float, minimum=0.0),
]


def build(p):
    nx = p["nx"]
    check_resolution(nx, "nx", p["h_over_dp"], nx, p["kernel"])
    dp = 1.0 / nx
    rho_f = 1.0
    x, y = lattice(nx, nx, dp)
    if p["jitter"] > 0:
        rng = np.random.default_rng(p["seed"])
        x = (x + p["jitter"] * dp * rng.uniform(-0.5, 0.5, x.size)) % 1.0
        y = (y + p["jitter"] * dp * rng.uniform(-0.5, 0.5, y.size)) % 1.0
    k = 2.0 * np.pi
    u = -np.cos(k * x) * np.sin(k * y)
    v = np.sin(k * x) * np.cos(k * y)
    eos = Tait(rho0=p["rho0_ratio"] * rho_f, c0=p["sound_speed"] * 1.0)
    p_background = float(eos.pressure(rho_f))
    pres = p_background - 0.25 * rho_f * (np.cos(2 * k * x) + np.cos(2 * k * y))
    rho = eos.density(pres)
    m = np.full(x.size, rho_f * dp * dp)
    return SceneSetup(x=x, y=y, u=u, v=v, rho=rho, m=m, kind=np.full(x.size, FLUID, np.int8), dp=dp,
                      rho_fluid=rho_f, velocity_scale=1.0, nu=1.0 / p["re"], domain=(0.0, 1.0, 0.0, 1.0),
                      periodic=(True, True))
