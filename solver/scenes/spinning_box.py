"""The oscillating ("spinning") box of Section 6.6 (Robinson 2009; Wells et al. 2007).

Fluid fills [-1, 1]^2 (rho = 1000, L = 1 the half-width) on a cell-centred n x n lattice (dp = 2/n) inside
`wall_layers` layers of no-slip wall particles (the four plane groups of base.walled_box). The box turns about its
centre with the angular velocity (6.6.1) Omega(t) = A sin(f t); the thesis (after Wells et al.) runs A = 0.75,
f = 1, i.e. the dimensionless frequency F = f/A = 1.333 (the thesis writes 1.25, which its A and f do not give;
the predictions below use f/A) and Re = A L^2 / nu = 5000 (nu = A/re = 1.5e-4), to
t~ = t f / 2 pi ~ 10 (t ~ 63).

Initial velocity: the chapter-5 field (decaying_box.initial_velocity: the Chebyshev series (5.2.1)-(5.2.2),
tapered (5.2.3), projected (5.2.4)-(5.2.5), `modes` and `seed` as there), scaled to the RMS speed
`initial_rms`. Omega(0) = 0, so at t = 0 the rotating and the lab frame coincide and the field is the same in
both. The thesis does not give its amplitude (it only says the field is initialised "in a similar fashion as"
Chapter 5, to break the four-fold symmetry and seed dipole formation). The default 0.1875 = A L / 4 keeps it
well below the walls' speed scale A L (0.75 at the middle of a wall, A L sqrt 2 = 1.06 at the corners), so the
boundary layers the walls drive dominate from the first oscillation on, while its eddies (up to ~3.5x the RMS)
are strong enough to roll the layers up off the walls as the thesis describes; `initial_rms: 1` is the chapter-5
amplitude.

`frame: rotating` (default) solves in the frame of the box: the walls are at rest (plane walls, so the
first-order no-slip of the sphmix method applies) and the fluid feels the Coriolis, centrifugal and Euler
accelerations of solver/frame.py, booked as `frame_energy`. `frame: lab` turns the four wall groups about (0, 0)
with Omega(t) (WallMotion "rotate") and adds no frame term; turned walls are not the planes first-order
extrapolation is written for, so it needs `wall_order: 0` (the thesis preset's; refused otherwise), and the
domain (its attributes and the escape guard) is then the square of half-width sqrt 2 (1 + wall_layers dp) that
holds the box at any angle. Both frames record `frame_angle` theta(t) = (A/f)(1 - cos f t) and `frame_omega`
Omega(t) per diagnostic row, and the attributes `frame`, `spin_amplitude`, `spin_frequency`: a rotating-frame
state turns into the lab frame with solver.frame.to_lab (positions turned by theta, v_lab = R(theta)(v +
Omega z x r), omega_lab = omega_rot + 2 Omega). In the lab frame the walls' angle is the solver's midpoint-rule
integral of Omega, equal to theta(t) to O(dt^2).

Sound speed: the velocity scale is `v_m` = 1.5 (sound_speed 10 gives c0 = 15). The wall speed reaches
A L sqrt 2 = 1.06 at the corners, the fluid's speed relative to the rotating frame about as much (the interior
lags the box), and the input vortices (6.6.4) omega_max r / 2 ~ 1.2 (lab); 1.5 keeps Mach <= 0.1.
Chapter 6's numerics otherwise (Section 6.1.3): Wendland C2, h/dp = 1.95, rho0 = 0.995 rho, adaptive dt.

Resolution: the Stokes layer's e-folding length sqrt(2 nu / f) = 0.017 (delta of (6.6.2) is pi times it) is
below dp for n < 120. Measured to t = 2 pi (sphmix preset, rotating frame): max |omega_lab| 7.1 / 14.9 / 28.5 at
n = 48 / 100 / 200 (thesis 18-21 for the vortices, Wells et al. 25); the mid-wall vorticity changes sign at
s = 0.19 / 0.09 / 0.065 from the wall at t~ = 0.75 ((6.6.2): 0.056) and leads Omega by 0 / 8 / 23 degrees
(a Stokes layer: 45). At t~ = 1 (n = 200) the negative layer of the second half-period has left the wall
(s = 0.035-0.15, omega ~ -3.7) above a new positive one.
"""
import math

import numpy as np

from ..errors import InputError
from ..frame import SpinningFrame, spin_angle, spin_omega
from .base import SceneSetup, WallMotion, walled_box
from .decaying_box import initial_velocity
from .params import Param

NAME = "spinning_box"
DOC = ("2D turbulence in a no-slip box oscillating as Omega = A sin(f t) about its centre, from the chapter-5 "
       "random field; rotating frame (default) or lab frame (Robinson 2009 Sec. 6.6, Wells et al. 2007)")
RHO = 1000.0
FRAMES = ("rotating", "lab")
PARAMS = [
    Param("n", 100, "-", "fluid particles per side (dp = 2/n)", int, minimum=8),
    Param("spin_amplitude", 0.75, "1/T", "A of Omega(t) = A sin(f t) (6.6.1); thesis 0.75", float, minimum=0.0,
          exclusive_minimum=True),
    Param("spin_frequency", 1.0, "1/T", "f of Omega(t) = A sin(f t) (6.6.1); thesis 1 (F = f/A = 1.333; the thesis "
          "writes 1.25)", float,
          minimum=0.0, exclusive_minimum=True),
    Param("re", 5000.0, "-", "Reynolds number A L^2 / nu with L = 1 the half-width: nu = A / re (thesis 5000, "
          "nu = 1.5e-4)", float, minimum=0.0, exclusive_minimum=True),
    Param("initial_rms", 0.1875, "L/T", "RMS speed of the initial chapter-5 field (not given by the thesis; "
          "default A L / 4, see the scene docstring; 1 = the chapter-5 amplitude; 0 = start at rest)", float,
          minimum=0.0),
    Param("modes", 65, "-", "highest Chebyshev order per direction of the initial series (5.2.1)", int, minimum=1),
    Param("seed", 0, "-", "seed of the initial coefficients C_nm (as decaying_box)", int, minimum=0),
    Param("frame", "rotating", "-", "rotating: walls at rest, Coriolis + centrifugal + Euler accelerations on "
          "the fluid; lab: the walls turn with Omega(t) (needs wall_order 0)", str, FRAMES),
    Param("v_m", 1.5, "L/T", "velocity scale of sound_speed (c0 = sound_speed v_m): the wall speed reaches "
          "A L sqrt 2 = 1.06 at the corners", float, minimum=0.0, exclusive_minimum=True),
    Param("rho0_ratio", 0.995, "-", "EOS reference density over fluid density (Section 6.1.3: 995/1000)", float,
          minimum=0.0, exclusive_minimum=True),
    Param("t_end", 4.0 * math.pi, "T", "end time (two oscillations; the thesis runs to t f / 2 pi ~ 10, t ~ 63)",
          float, minimum=0.0, exclusive_minimum=True),
]


# ---- Wells et al.'s estimates quoted in Section 6.6 (l = L = 1) ----
def boundary_layer_thickness(re, F):
    """(6.6.2) delta / l ~ pi sqrt(2 / (Re F)): 0.0561 for Re = 5000, F = 1.25."""
    return math.pi * math.sqrt(2.0 / (re * F))


def vortex_radius(re, F):
    """(6.6.3) r / l ~ (2 / (Re F))^(1/4), from pi r^2 = l delta: 0.134 for Re = 5000, F = 1.25."""
    return (2.0 / (re * F)) ** 0.25


def vortex_peak_vorticity(re, F, A):
    """(6.6.4) |omega_max| / A ~ 0.29 sqrt(Re F): 17.2 for A = 0.75 (the thesis quotes 22.9, which is
    0.29 sqrt(Re F) without the factor A)."""
    return 0.29 * math.sqrt(re * F) * A


def build(p):
    n = p["n"]
    A, f = p["spin_amplitude"], p["spin_frequency"]
    lab = p["frame"] == "lab"
    if lab and p["wall_order"] != 0:
        raise InputError("frame: lab turns the walls, which first-order plane no-slip (wall_order 1, the sphmix "
                         "preset) cannot treat; set wall_order=0 (in both frames, to compare them)")
    dp = 2.0 / n
    nl = p["wall_layers"]
    xf, yf, uf, vf = initial_velocity(n, p["modes"], p["seed"])
    uf, vf = p["initial_rms"] * uf, p["initial_rms"] * vf
    x, y, u, v, kind, group, motions = walled_box(xf, yf, uf, vf, dp, nl)

    def omega(t):  # (6.6.1)
        return float(spin_omega(t, A, f))

    if lab:
        motions = [WallMotion("rotate", centre=(0.0, 0.0), omega=omega) for _ in motions]
        half = math.sqrt(2.0) * (1.0 + nl * dp)  # holds the box at any angle
        body = None
    else:
        half = 1.0
        body = SpinningFrame(A, f)
    re, F = p["re"], f / A
    return SceneSetup(
        x=x, y=y, u=u, v=v, rho=np.full(x.size, RHO), m=np.full(x.size, RHO * dp * dp), kind=kind, group=group,
        wall_motions=motions, dp=dp, rho_fluid=RHO, velocity_scale=p["v_m"], nu=A / re,
        domain=(-half, half, -half, half), periodic=(False, False), body_acceleration=body,
        time_diagnostics=lambda t: {"frame_angle": float(spin_angle(t, A, f)), "frame_omega": omega(t)},
        attrs={"frame": p["frame"], "spin_amplitude": A, "spin_frequency": f, "spin_F": F, "spin_reynolds": re,
               "predicted_boundary_layer": boundary_layer_thickness(re, F),
               "predicted_vortex_radius": vortex_radius(re, F),
               "predicted_omega_max": vortex_peak_vorticity(re, F, A)})
