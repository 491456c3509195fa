"""The thesis' random initial field of Section 5.2, (5.2.1)-(5.2.5), on the n x n cell-centred lattice of [-1, 1]^2
(dp = 2/n, flattened with the x index major as base.lattice), RMS speed 1: the Chebyshev series with random
coefficients, tapered, projected onto its divergence-free part and, with projection taper, its stream function
tapered again.

The recipe, the draw order of the seed and the reasons for the Neumann projection and the stream-function taper are
in the docstring of solver/scenes/decaying_box.py (the scene that starts from this field; spinning_box does too, and
fields.thesis_field puts it on a grid for `sphmix field thesis`). This module imports neither of them.
"""
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.polynomial import chebyshev

from ..errors import InputError
from .base import lattice


def sigma(modes):
    """(5.2.2) variance of C_nm, n, m = 0..modes: s(n) s(m) with s(k) = k / (1 + (k/8)^4)."""
    k = np.arange(modes + 1, dtype=np.float64)
    s = k / (1.0 + (k / 8.0) ** 4)
    return np.outer(s, s)


def draw_coefficients(modes, rng):
    """C[c, n, m] for the components c = 0 (u), 1 (v): zero-mean Gaussian with variance sigma_nm."""
    z = rng.standard_normal((2, modes + 1, modes + 1))
    return z * np.sqrt(sigma(modes))


def chebyshev_grid(xs, ys, C):
    """(5.2.1) on the grid xs x ys, separable: V[i, j] = sum_nm T_n(xs_i) C_nm T_m(ys_j) = (T_x C T_y^T)_ij."""
    deg_x, deg_y = C.shape[0] - 1, C.shape[1] - 1
    return chebyshev.chebvander(xs, deg_x) @ C @ chebyshev.chebvander(ys, deg_y).T


def chebyshev_points(x, y, C):
    """(5.2.1) at scattered points (x_a, y_a): sum_n T_n(x_a) (C T_y^T)_na."""
    deg_x, deg_y = C.shape[0] - 1, C.shape[1] - 1
    return np.einsum("am,am->a", chebyshev.chebvander(x, deg_x) @ C, chebyshev.chebvander(y, deg_y))


def taper(x):
    """(5.2.3) f(x) = 1 - exp(-100 (1 - x^2)^2)."""
    return 1.0 - np.exp(-100.0 * (1.0 - x * x) ** 2)


def _grad_1d(n, dp):
    """Central difference with the even (Neumann) ghost phi(-1) = phi(0), phi(n) = phi(n-1)."""
    g = sp.diags([-np.ones(n - 1), np.ones(n - 1)], [-1, 1], shape=(n, n), format="lil")
    g[0, 0] = -1.0
    g[n - 1, n - 1] = 1.0
    return (g / (2.0 * dp)).tocsr()


def fd_operators(n, dp):
    """(Gx, Gy, Dx, Dy) on the n x n lattice flattened with x index major (as base.lattice). D = -G^T: the
    central difference with the odd ghost u(-1) = -u(0) (zero normal velocity at the wall face)."""
    g = _grad_1d(n, dp)
    eye = sp.identity(n, format="csr")
    gx, gy = sp.kron(g, eye, format="csr"), sp.kron(eye, g, format="csr")
    return gx, gy, (-gx.T).tocsr(), (-gy.T).tocsr()


def divergence(u, v, n, dp):
    """Discrete divergence D v of the projection (u, v flattened like base.lattice)."""
    _, _, dx, dy = fd_operators(n, dp)
    return dx @ u + dy @ v


def project(u, v, n, dp):
    """(5.2.4)-(5.2.5): v_d = v - G phi with D G phi = D v (Neumann, phi pinned to 0 at the first point)."""
    gx, gy, dx, dy = fd_operators(n, dp)
    lap = (dx @ gx + dy @ gy).tocsc()  # (5.2.5) L = D G
    rhs = dx @ u + dy @ v
    phi = _solve_pinned(lap, rhs)
    return u - gx @ phi, v - gy @ phi


def _solve_pinned(a, rhs):
    """Solve the singular symmetric a x = rhs (null space spanned by z with z[0] != 0, rhs in the range) with
    x[0] = 0: the residual r is 0 except r[0], and z.r = 0, so the dropped first equation holds too."""
    x = np.zeros(rhs.size)
    x[1:] = spla.splu(a[1:, 1:].tocsc(), permc_spec="MMD_AT_PLUS_A").solve(rhs[1:])
    return x


def stream_taper(u, v, n, dp, weight):
    """curl(weight psi) with curl = (Dy, -Dx) and psi the least-squares stream function of (u, v):
    (Dx^T Dx + Dy^T Dy) psi = Dy^T u - Dx^T v. Its null space is the lattice checkerboard (killed by D)."""
    _, _, dx, dy = fd_operators(n, dp)
    psi = _solve_pinned((dx.T @ dx + dy.T @ dy).tocsc(), dy.T @ u - dx.T @ v)
    q = weight * psi
    return dy @ q, -(dx @ q)


def initial_velocity(n, modes, seed, projection="taper"):
    """Fluid lattice (x, y) and the initial velocity (u, v) of Section 5.2, RMS speed 1. projection: taper,
    neumann or none (the tapered series, not divergence-free; for tests)."""
    dp = 2.0 / n
    xs = -1.0 + (np.arange(n) + 0.5) * dp
    C = draw_coefficients(modes, np.random.default_rng(seed))
    f = taper(xs)
    ff = np.outer(f, f)
    u = (chebyshev_grid(xs, xs, C[0]) * ff).ravel()
    v = (chebyshev_grid(xs, xs, C[1]) * ff).ravel()
    if projection != "none":
        u, v = project(u, v, n, dp)
    if projection == "taper":
        u, v = stream_taper(u, v, n, dp, ff.ravel())
    s = np.sqrt(np.mean(u * u + v * v))
    if not s > 0:
        raise InputError("decaying_box: the initial field vanishes (modes too small?)")
    x, y = lattice(n, n, dp, -1.0, -1.0)
    return x, y, u / s, v / s
