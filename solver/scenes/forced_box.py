"""Forced 2D turbulence in the box [-1, 1]^2 (Robinson 2009, Chapter 6; Molenaar et al. 2004).

The fluid (rho = 1000) starts at rest on a cell-centred n x n lattice (dp = 2/n) and is driven by Lilly's
random-walk forcing (Section 6.1.1, solver/forcing.py): amplitude A, correlation time tau, the integer wave
vectors kmin <= |k| <= kmax. `boundary: walls` surrounds it with `wall_layers` layers of fixed SPH particles
(four plane groups, as the decaying box: no-slip, first order with the sphmix method, zeroth with the thesis
method); `boundary: periodic` wraps both directions (Section 6.5). The forcing field is periodic on the box, so
one field serves both.

Section 6.1.3: Wendland kernel, h/dp = 1.95, rho0 = 0.995 rho (a background pressure that closes voids), the
velocity scale v_m = 2 with c0 = 10 v_m, nu = 5e-4, a fixed dt = h / (25 v_m) (the Courant limit 0.4 h/c0;
`dt_factor` 100 for the sound-speed sweep of Section 6.3.1, 0 for the adaptive step). The thesis ran 300^2 to
t = 375.

The thesis' forcing numbers do not add up as printed: with A = 6, tau = 0.01683, 7 <= |k| <= 9 and L = 1 in
(6.1.10) the force can inject at most <|F|^2> tau = 0.054 per unit mass (0.027 with the half-plane mode set), but
Table 6.1 measures <f_F . v> = 0.185. Our reading, the default (`forcing_length: width`), takes L in the amplitude
as the box width 2: bound 0.214, and the main run at 96^2 takes 0.203 (t = 20-50), within 10 % of the thesis.
`forcing_length: half_width` is the literal variant; `forcing_modes` and `forcing_factor` (power ~ factor^2) are
keys too. Each run records the bound (attribute `forcing_power_bound`) and the reading (`forcing_length`).
"""
import numpy as np

from ..errors import InputError
from ..forcing import MODE_SETS, LillyForcing
from .base import FLUID, SceneSetup, lattice, walled_box
from .params import Param

# the sphmix method's own keys for this scene (params.resolve): those of the decaying box (decaying_box.PRESETS:
# Wendland C2, Morris' viscosity, shifting 17), the zero-mean forcing phase (the printed phase has a steady part that
# depends on dt) and no background pressure: with shifting to keep the particles ordered, the background pressure's
# work on the disorder the flow makes is what a shift takes away (n = 48, periodic, t = 3: 26 % of the forcing input
# with rho0 = 0.995 rho, 2.8 % with rho0 = rho)
PRESETS = {"sphmix": {"kernel": "wendland_c2", "viscosity": "morris", "shifting": 17.0, "forcing_phase": "uniform",
                      "rho0_ratio": 1.0}}
# the readings of L in (6.1.10)'s amplitude, in units of the half-width
FORCING_LENGTHS = {"half_width": 1.0, "width": 2.0}
NAME = "forced_box"
DOC = ("forced 2D turbulence in [-1, 1]^2 from rest, Lilly's random-walk forcing at 7 <= |k| <= 9, walls or "
       "periodic (Robinson 2009 Ch. 6, Molenaar et al. 2004)")
RHO = 1000.0
PARAMS = [
    Param("n", 100, "-", "fluid particles per side (dp = 2/n; thesis 300)", int, minimum=8),
    Param("boundary", "walls", "-", "walls: no-slip box of fixed wall particles (Sections 6.1-6.4); periodic: "
          "both directions periodic (Section 6.5)", str, ("walls", "periodic")),
    Param("nu", 5e-4, "L^2/T", "kinematic viscosity (Section 6.1.2, after Molenaar et al. 2004)", float,
          minimum=0.0, exclusive_minimum=True),
    Param("v_m", 2.0, "L/T", "characteristic maximum speed: the velocity scale of sound_speed and dt_factor "
          "(Section 6.1.3)", float, minimum=0.0, exclusive_minimum=True),
    Param("dt_factor", 25.0, "-", "fixed time step dt = h / (dt_factor v_m) (thesis 25; 100 in the sound-speed "
          "sweep); 0 = the adaptive step", float, minimum=0.0),
    Param("forcing_amplitude", 6.0, "1/T^2", "A of the random walk (6.1.1): the stationary RMS vorticity-forcing "
          "amplitude per mode", float, minimum=0.0),
    Param("forcing_tau", 0.01683, "T", "correlation time tau of the amplitudes (6.1.3), (6.1.5)", float,
          minimum=0.0, exclusive_minimum=True),
    Param("forcing_kmin", 7, "-", "smallest |k| of the forcing shell (wavelength 2L/k)", int, minimum=1),
    Param("forcing_kmax", 9, "-", "largest |k| of the forcing shell", int, minimum=1),
    Param("forcing_modes", "full", "-", "full: every integer vector of the shell has its own amplitude (108 for "
          "7..9, the literal sum of (6.1.7)); half_plane: one per pair k, -k (54; half the power)", str, MODE_SETS),
    Param("forcing_phase", "gaussian", "-", "law of g in the phase exp(i pi g) of (6.1.1): gaussian, g ~ N(0, 1) as "
          "printed (its mean exp(-pi^2/2) leaves a steady forcing pattern ~ A e^(-pi^2/2) sqrt(4 tau/dt) per mode, so "
          "the forcing depends on dt); uniform (beyond the thesis), g uniform on [-1, 1): a zero-mean phase", str,
          ("gaussian", "uniform")),
    Param("forcing_length", "width", "-", "the length L in the amplitude B_k = |a_k| L / (pi |k|^2) of "
          "(6.1.10): width, the box width 2 (our reading of the thesis: power bound 0.214 per unit mass, the "
          "thesis measures 0.185); half_width, L = 1 as printed (half the amplitude, a quarter of the power, bound "
          "0.0535); the wave numbers pi k / L keep the half-width", str, tuple(FORCING_LENGTHS)),
    Param("forcing_factor", 1.0, "-", "factor on the forcing field (the power scales with its square); 0 = no "
          "forcing (the box stays at rest)", float, minimum=0.0),
    Param("seed", 0, "-", "seed of the forcing's random walk (numpy default_rng; the initial phases, then one "
          "draw of g per mode per step, forcing_phase's law)", int, minimum=0),
    Param("rho0_ratio", 0.995, "-", "EOS reference density over fluid density (Section 6.1.3: 995/1000)", float,
          minimum=0.0, exclusive_minimum=True),
    Param("t_end", 60.0, "T", "end time (thesis 375 with walls, about 210 periodic)", float, minimum=0.0,
          exclusive_minimum=True),
]


def forcing_from(p):
    """The scene's LillyForcing, or None when forcing_factor is 0."""
    if p["forcing_kmax"] < p["forcing_kmin"]:
        raise InputError(f"forcing_kmax: must be >= forcing_kmin = {p['forcing_kmin']}, got {p['forcing_kmax']}")
    if p["forcing_factor"] == 0:
        return None
    return LillyForcing(p["forcing_amplitude"], p["forcing_tau"], p["forcing_kmin"], p["forcing_kmax"],
                        p["forcing_modes"], p["forcing_factor"], p["seed"], half_length=1.0,
                        phase=p["forcing_phase"], amplitude_length=FORCING_LENGTHS[p["forcing_length"]])


def build(p):
    n = p["n"]
    dp = 2.0 / n
    xf, yf = lattice(n, n, dp, -1.0, -1.0)
    zero = np.zeros(xf.size)
    if p["boundary"] == "walls":
        x, y, u, v, kind, group, motions = walled_box(xf, yf, zero, zero, dp, p["wall_layers"])
    else:
        x, y, u, v = xf, yf, zero, zero.copy()
        kind = np.full(x.size, FLUID, np.int8)
        group, motions = None, []
    h = p["h_over_dp"] * dp
    dt = h / (p["dt_factor"] * p["v_m"]) if p["dt_factor"] > 0 else 0.0
    periodic = p["boundary"] == "periodic"
    return SceneSetup(x=x, y=y, u=u, v=v, rho=np.full(x.size, RHO), m=np.full(x.size, RHO * dp * dp), kind=kind,
                      group=group, wall_motions=motions, dp=dp, rho_fluid=RHO, velocity_scale=p["v_m"],
                      nu=p["nu"], domain=(-1.0, 1.0, -1.0, 1.0), periodic=(periodic, periodic),
                      forcing=forcing_from(p), fixed_dt=dt)
