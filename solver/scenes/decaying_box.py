"""Decaying 2D turbulence in a no-slip box (Robinson 2009, Sections 5.1-5.2; Clercx et al. 1999).

Fluid fills [-1, 1]^2 (rho = 1000) on a cell-centred lattice of n x n particles (dp = 2/n), surrounded by
`wall_layers` layers of fixed SPH particles at rest (four plane wall groups, as in the cavity, so the
first-order no-slip of Section 2.6 applies). Initial velocity (Section 5.2):

1. each component is the Chebyshev series (5.2.1), v = sum_{n,m=0..modes} C_nm T_n(x) T_m(y), with
   T_n(x) = cos(n arccos x), evaluated in the separable form V = T_x C T_y^T on the lattice;
2. C_nm ~ N(0, sigma_nm) (zero mean, VARIANCE sigma_nm of (5.2.2); every C_0m and C_n0 is 0), drawn as
   `numpy.random.default_rng(seed).standard_normal((2, modes + 1, modes + 1))` -- index 0 the u
   coefficients, 1 the v coefficients, then n (x order), then m (y order), C order -- times sqrt(sigma);
3. tapered by f(x) f(y) of (5.2.3);
4. projected onto its divergence-free part, (5.2.4)-(5.2.5): solve D G phi = D v, v_d = v - G phi;
5. scaled so the RMS speed over the fluid particles is 1.

Steps 1-5 are solver/scenes/random_field.py (initial_velocity; its names are importable from here too).

With `initial_field` (a netCDF field file of solver/scenes/fields.py, e.g. from `sphmix field thesis|quiet`),
steps 1-5 are replaced by the file's u(y, x), v(y, x), interpolated bicubically to the fluid lattice and used as
given: no projection and no rescaling, so modes, projection and the seed's draw do not apply (the seed still
seeds the run's other draws). The velocity scale is still the maximum initial speed over the fluid particles;
the run file records the field file's sha256 as `initial_field_sha256`. fields.thesis_field (`sphmix field
thesis`) is the field of steps 1-5 on the file's own lattice plus u = v = 0 on the walls, so a field made at one
n can start runs at another.

Projection operators (second order, on the lattice). G is the central difference with the even ghost
phi(-1) = phi(0) across each wall (homogeneous Neumann, d phi/dn = 0 on the wall face); D is the central
difference with the odd ghost u(-1) = -u(0) (normal velocity 0 on the wall face). Then D = -G^T, so
L = D G is symmetric, its null space is exactly the constants (the even ghosts couple the two sub-lattices
of the 2 dp stencil) and D v always lies in its range: the Neumann problem is solvable for every v, and
D v_d = D v - L phi = 0 to solver precision. phi is pinned to 0 at one point (the constant is irrelevant).
Why Neumann: the impermeable wall must stay impermeable, i.e. the projection must not add normal flow at
the wall, which is exactly d phi/dn = 0 (a Dirichlet phi would push fluid through the walls).

The projection cannot also keep the tangential velocity zero (that would over-determine phi), and it does
not: the plain projection (`projection: neumann`, the thesis' recipe read literally) leaves a slip of RMS
~0.4 (for U_rms = 1) on the first particle row at every n, i.e. a vortex sheet at t = 0, which undoes the
quiet start that (5.2.3) is for. `projection: taper` (default) therefore re-applies the taper to the
stream function: with the discrete stream function psi of v_d (least squares v_d ~ curl psi, i.e.
curl^T curl psi = curl^T v_d, a Poisson problem with psi = 0 on the wall face by the odd ghost), the field is v = curl(f(x) f(y) psi) with
curl = (Dy, -Dx). Because Dx = d x I and Dy = I x d (Kronecker products) commute, D curl = 0 exactly, so
this field is divergence-free to rounding as well; both components vanish at the walls like s^2 (s the
wall distance), and away from the walls (f f = 1) it equals v_d.

Scales: L = 1 (half-width), U = 1 (the initial RMS speed), nu = 1/re. The kinetic energy is then
E(0) = 1/2 sum m |v|^2 = 1/2 rho (area) <|v|^2> = 1/2 * 1000 * 4 * 1 = 2000, the value quoted in Section 5.5
(and Clercx et al.'s E(0) = 1/2 int |u|^2 dA = 2 per unit density). The "E(0) = 1 per unit mass" of
Section 5.2 is then <|v|^2> = sum m |v|^2 / M = 1 (twice the kinetic energy per unit mass, 0.5); we follow
the unambiguous U_rms = 1 of Section 5.1 and E(0) = 2000 of Section 5.5. The velocity scale handed to the
solver is the maximum initial speed |v|max, so `sound_speed` (in units of it) = 10 gives c0 = 10 |v|max
as in Section 5.2.
"""
import numpy as np

from ..errors import InputError
from . import fields
from .base import SceneSetup, lattice, walled_box
from .params import Param
# the initial field of steps 1-5 (built in random_field.py; also importable from here, as decaying_box.X)
from .random_field import (chebyshev_grid, chebyshev_points, divergence, draw_coefficients,  # noqa: F401
                           fd_operators, initial_velocity, project, sigma, stream_taper, taper)

# the sphmix method's own keys for this scene (params.resolve): Wendland C2 (it does not clump, Ch. 7), Morris'
# viscosity (2.5.19) and shifting 17 (an even particle distribution; kappa = 0.68 per step at this scene's
# dt = 0.04 h/U, under the cap 0.707, so the strength is per unit time), its density by shift_density mean and its
# velocity kept (the common defaults): the mean density no longer drifts and the shift feeds no kinetic energy
PRESETS = {"sphmix": {"kernel": "wendland_c2", "viscosity": "morris", "shifting": 17.0}}
NAME = "decaying_box"
DOC = ("decaying 2D turbulence in the no-slip box [-1, 1]^2, Chebyshev random initial field, U_rms = 1, "
       "L = 1 (Robinson 2009 Ch. 5, Clercx et al. 1999)")
RHO = 1000.0
PARAMS = [
    Param("n", 100, "-", "fluid particles per side (dp = 2/n; thesis 300)", int, minimum=8),
    Param("re", 1500.0, "-", "Reynolds number L U / nu (L = 1 half-width, U = 1 initial RMS speed): nu = 1/re",
          float, minimum=0.0, exclusive_minimum=True),
    Param("modes", 65, "-", "highest Chebyshev order per direction of the initial series (5.2.1)", int, minimum=1),
    Param("projection", "taper", "-", "divergence-free projection of the initial field: neumann (5.2.5) with "
          "d phi/dn = 0, or taper (default: then also taper (5.2.3) its stream function, so the walls start "
          "without slip)", str, ("taper", "neumann")),
    Param("seed", 0, "-", "seed of the initial coefficients C_nm (numpy default_rng; see the scene docstring "
          "for the draw order)", int, minimum=0),
    Param("kernel", "cubic_spline", "-", "SPH kernel (the thesis uses the cubic spline (2.4.5) in Ch. 5)", str,
          ("cubic_spline", "wendland_c2", "generalised_cubic", "wendland_c4", "wendland_c6", "quintic_spline")),
    Param("h_over_dp", 1.95, "-", "smoothing length over particle spacing (thesis 1.95)", float, minimum=0.5),
    Param("sound_speed", 10.0, "velocity scale", "sound speed c0 in units of the scene's velocity scale, "
          "which is the maximum initial speed |v|max (thesis: c0 = 10 |v|max)", float, minimum=0.0,
          exclusive_minimum=True),
    Param("t_end", 60.0, "L/U", "end time (E decays to ~1e-3 E(0) and L~ reaches ~0.6 by t ~ 60)", float,
          minimum=0.0, exclusive_minimum=True),
    Param("initial_field", None, "-", "path to a netCDF velocity field u(y, x), v(y, x) on x, y spanning [-1, 1] "
          "(walls included), in the scene's velocity units (U = 1); interpolated (cubic) to the fluid particles and "
          "used as given (no rescaling, no projection); overrides modes, seed's draw and projection "
          "(`sphmix field` writes one)", str, nullable=True),
]


def file_velocity(path, n):
    """The fluid lattice (x, y) and the field of the file `path` interpolated (bicubic) there, as given."""
    x, y = lattice(n, n, 2.0 / n, -1.0, -1.0)
    u, v = fields.interpolate(*fields.read_field(path), x, y)
    if not np.any(u * u + v * v > 0):
        raise InputError(f"initial_field {path}: the field vanishes at every fluid particle")
    return x, y, u, v


def build(p):
    n = p["n"]
    if n < 8:
        raise InputError(f"n: at least 8 fluid particles per side are needed, got {n}")
    dp = 2.0 / n
    nl = p["wall_layers"]
    attrs = {}
    if p["initial_field"] is None:
        xf, yf, uf, vf = initial_velocity(n, p["modes"], p["seed"], p["projection"])
    else:
        xf, yf, uf, vf = file_velocity(p["initial_field"], n)
        attrs["initial_field_sha256"] = fields.file_digest(p["initial_field"])
    x, y, u, v, kind, group, motions = walled_box(xf, yf, uf, vf, dp, nl)
    vmax = float(np.sqrt(np.max(uf * uf + vf * vf)))
    return SceneSetup(x=x, y=y, u=u, v=v, rho=np.full(x.size, RHO), m=np.full(x.size, RHO * dp * dp), kind=kind,
                      group=group, wall_motions=motions, dp=dp, rho_fluid=RHO, velocity_scale=vmax,
                      nu=1.0 / p["re"], domain=(-1.0, 1.0, -1.0, 1.0), periodic=(False, False), attrs=attrs)
