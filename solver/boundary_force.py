"""Boundary-force particles (Section 2.6, eqs 2.6.1-2.6.4, Fig. 2.2; time step 2.7.14).

One layer of particles on a wall that repel the fluid (Monaghan 1994, 2005; Monaghan et al. 2003) and exert the
run's viscous pair force on it. They are not particles of the solver's main arrays: they are few, their positions
are the rigid motion of their wall group (setup.wall_motions[group]), and they take no part in continuity or
pressure. Every MPI rank holds all of them and evaluates them for its own fluid particles (no ghosts, no
migration). A scene without them (setup.boundary_particles None) runs none of this code.

The force per unit mass on fluid particle a from boundary particle beta (2.6.1)-(2.6.4), with the literature's
corrections (docs: /work/shared/thesis/chapters-3-6-7.md, Sec. 1.1):

    f_a,beta = [m_beta / (m_a + m_beta)] B(T, N) n_beta,       B(x, y) = F(y) G(x)          (2.6.1), (2.6.2)
    G(x) = 1 - |x|/dp_b for |x| < dp_b, else 0                                             (2.6.3)
    F(y) = beta {2/3; 2q - 3q^2/2; (2 - q)^2/2; 0} on q = y/h_a in (0, 2/3), (2/3, 1), (1, 2), beyond   (2.6.4)

* the mass ratio is Monaghan (2005)'s and PySPH's m_beta/(m_a + m_beta) (the thesis prints m_a/(...); equal for
  equal masses);
* beta, undefined in the thesis, is Monaghan & Kos's beta = boundary_beta c0^2 / y (key boundary_beta, 0.02);
* T = |t . r_a,beta| the tangential and N = |n . r_a,beta| the normal distance, N floored at N_FLOOR h_a so that
  nothing divides by zero; the direction is always n (into the fluid): a particle behind the wall is pushed back;
* dp_b is the particle's own `width` (the spacing of its side, which the builders make divide the side), so G
  is a partition of unity along a straight side.

Corners (Fig. 2.2). A corner particle carries the normals n_a, n_b of the side arriving at it and the side leaving
it when the boundary is walked with the fluid on the left (the normal is the left normal of the walking
direction). t_2 = (n_a,y, -n_a,x) and t_3 = (-n_b,y, n_b,x) are the tangents of the two sides pointing along
them towards the corner; r = r_a - r_corner.
* convex corner (the walk turns right: the fluid is outside the angle, e.g. the tip of a cam): if r.t_2 < 0 use
  n_a (T = |r.t_2|, width of side a), elif r.t_3 < 0 use n_b (T = |r.t_3|, width of side b), else (the wedge
  beyond the tip, region 1) the unit radial vector r/|r| with N = |r|, T = 0. The force is continuous across the
  region borders.
* concave corner (the walk turns left: the fluid is inside the angle, e.g. a box corner seen from inside): there
  is no region 1 in the fluid; the particle is the end particle of both sides and adds both forces, n_a with
  (T, N) of side a and n_b with those of side b, so the partition of unity of G holds along each side up to the
  corner (the Fig. 2.2 rule would drop one side's share next to the corner). This case is our choice.
* a straight "corner" (n_a = n_b) follows the convex rule, which then is one plain particle.

Viscosity: "they also exert viscous forces on the fluid particles through the normal viscosity term" (Sec. 2.6):
each fluid-boundary pair within the kernel support S h_a gets the run's viscosity pair term (solver/rates.py) with
v_beta the rigid-body velocity of the boundary particle, rho_beta = rho_fluid, c_beta = c0 and m_beta the boundary
mass, at the kernel of h_a; the fluid gets that acceleration only (the wall is driven).

Energy (docs/energy.md): the loop returns, per fluid particle, the repulsion, the viscous acceleration and the
wall's viscous power m_a sum_beta f_visc . v_beta.

Here: the particles (BoundaryParticles and its builders), the pair terms as inline functions (repulsion_F,
repulsion_G, side_repulsion, side_push, tip_push and boundary_push for the corner rule, boundary_viscous), the loop
that calls them (boundary_loop), and BoundaryForce, which places and bins the particles and runs the loop.
"""
import math
from dataclasses import dataclass

import numpy as np
from numba import prange

from .errors import InputError
from .jit import njit
from .kernels import kernel_gradient_factor, kernel_support
from .viscosity import SOFTENING
from .rates import VISC_MORRIS, VISC_NONE, artificial_viscosity, morris_coefficient, viscosity_parameter_at

N_FLOOR = 1e-3  # N is floored at N_FLOOR h_a in F(y) and beta = boundary_beta c0^2 / y and in (2.7.14)
PLAIN, CONVEX, CONCAVE = 0, 1, 2  # kinds of boundary particle
STRAIGHT_TOL = 1e-9  # |n_a x n_b| below this: a straight joint (convex rule = a plain particle)


@dataclass
class BoundaryParticles:
    """Boundary-force particles at wall angle 0. Normals point INTO the fluid; (n2x, n2y) is the second normal of
    a corner particle (zero otherwise; for a corner (nx, ny) is the normal of the side arriving at it and (n2x,
    n2y) of the side leaving it, walking with the fluid on the left). group indexes setup.wall_motions: that
    group's motion moves them rigidly (rest, slide, translate, rotate). spacing is the nominal dp_b of (2.6.3);
    width (width2: of the leaving side of a corner) is each particle's own dp_b, the spacing of its side (default
    spacing). mass is m_beta of the repulsion's ratio (2.6.1) (None: the fluid particle mass rho_fluid dp^2 of the
    scene); the viscous term takes the line mass rho_fluid dp width (BoundaryForce.viscous_mass)."""
    x0: np.ndarray
    y0: np.ndarray
    nx: np.ndarray
    ny: np.ndarray
    n2x: np.ndarray
    n2y: np.ndarray
    corner: np.ndarray
    group: np.ndarray
    spacing: float
    mass: float = None
    width: np.ndarray = None
    width2: np.ndarray = None

    def __post_init__(self):
        for a in ("x0", "y0", "nx", "ny", "n2x", "n2y"):
            setattr(self, a, np.ascontiguousarray(np.atleast_1d(getattr(self, a)), dtype=np.float64))
        n = self.x0.shape[0]
        self.corner = np.ascontiguousarray(np.broadcast_to(np.atleast_1d(self.corner), (n,)), dtype=bool)
        self.group = np.ascontiguousarray(np.broadcast_to(np.atleast_1d(self.group), (n,)), dtype=np.int16)
        for a in ("width", "width2"):
            w = getattr(self, a)
            w = np.full(n, float(self.spacing) if self.spacing else 0.0) if w is None else w
            setattr(self, a, np.ascontiguousarray(np.broadcast_to(np.atleast_1d(w), (n,)), dtype=np.float64))
        for a in ("y0", "nx", "ny", "n2x", "n2y"):
            if getattr(self, a).shape != (n,):
                raise InputError(f"boundary particles: {a} has shape {getattr(self, a).shape}, expected ({n},)")
        for nx, ny, name in ((self.nx, self.ny, "n"), (self.n2x[self.corner], self.n2y[self.corner], "n2")):
            if nx.size and np.max(np.abs(np.hypot(nx, ny) - 1.0)) > 1e-9:
                raise InputError(f"boundary particles: the normals {name} must be unit vectors")

    @property
    def n(self):
        return self.x0.shape[0]

    def kinds(self):
        """PLAIN, CONVEX or CONCAVE per particle (int8), from the corner normals' turn (see the module doc)."""
        # walking directions d = (n_y, -n_x): cross(d_a, d_b) = n_a,y (-n_b,x) - (-n_a,x) n_b,y = n_a x n_b
        cross = self.nx * self.n2y - self.ny * self.n2x
        k = np.where(cross > STRAIGHT_TOL, CONCAVE, CONVEX)
        return np.where(self.corner, k, PLAIN).astype(np.int8)

    @classmethod
    def concat(cls, parts):
        return concat(parts)


def concat(parts):
    """One BoundaryParticles of several: spacing the largest of the parts' (per-particle widths are kept; a part
    without a spacing, e.g. a lone corner_particle, takes it), mass the common one (masses must agree)."""
    parts = [p for p in parts if p is not None]
    if not parts:
        raise InputError("boundary particles: nothing to concatenate")
    spacing = max(float(p.spacing or 0.0) for p in parts)
    masses = {float(p.mass) for p in parts if p.mass is not None}
    if len(masses) > 1:
        raise InputError(f"boundary particles: the parts have different masses {sorted(masses)}")
    widths = []
    for p in parts:
        w, w2 = p.width.copy(), p.width2.copy()
        w[w <= 0] = spacing
        w2[w2 <= 0] = spacing
        widths.append((w, w2))
    return BoundaryParticles(
        *(np.concatenate([getattr(p, a) for p in parts]) for a in ("x0", "y0", "nx", "ny", "n2x", "n2y", "corner",
                                                                    "group")),
        spacing=spacing, mass=masses.pop() if masses else None,
        width=np.concatenate([w for w, _ in widths]), width2=np.concatenate([w2 for _, w2 in widths]))


def _unit(n):
    n = np.asarray(n, dtype=np.float64)
    return n / math.hypot(n[0], n[1])


def corner_particle(x, y, n_a, n_b, group, spacing=None, width_a=None, width_b=None, mass=None):
    """One corner particle at (x, y) with the normals n_a (side arriving at the corner) and n_b (side leaving it),
    walking the boundary with the fluid on the left; width_a, width_b the spacings of the two sides (default
    spacing; a concat fills them from the other parts' spacing when neither is given)."""
    na, nb = _unit(n_a), _unit(n_b)
    wa = width_a if width_a is not None else (spacing or 0.0)
    wb = width_b if width_b is not None else (spacing or 0.0)
    return BoundaryParticles(x0=[float(x)], y0=[float(y)], nx=[na[0]], ny=[na[1]], n2x=[nb[0]], n2y=[nb[1]],
                             corner=[True], group=[group], spacing=spacing, mass=mass, width=[wa], width2=[wb])


def _segments(length, spacing):
    return max(1, int(round(length / spacing)))


def polygon_particles(vertices, spacing, group, outward=True, mass=None):
    """A closed polygon: a corner particle at each vertex (the normals of its two sides) and each side filled
    with particles at the spacing closest to `spacing` that divides it (that spacing is their width, dp_b of 2.6.3).
    outward=True: the fluid is outside the polygon (a cam), False: inside (a container)."""
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
        raise InputError("polygon_particles: vertices must be a (k >= 3, 2) array")
    area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    # walk with the fluid on the left: clockwise when the fluid is outside, counter-clockwise when inside
    if (outward and area > 0) or (not outward and area < 0):
        v = v[::-1]
    k = v.shape[0]
    xs, ys, nxs, nys, ws = [], [], [], [], []
    normals, widths = [], []
    for i in range(k):
        p, q = v[i], v[(i + 1) % k]
        d = q - p
        length = math.hypot(d[0], d[1])
        d /= length
        n = np.array([-d[1], d[0]])  # the left normal: into the fluid
        m = _segments(length, spacing)
        ds = length / m
        normals.append(n)
        widths.append(ds)
        j = np.arange(1, m)
        xs.append(p[0] + d[0] * ds * j)
        ys.append(p[1] + d[1] * ds * j)
        nxs.append(np.full(m - 1, n[0]))
        nys.append(np.full(m - 1, n[1]))
        ws.append(np.full(m - 1, ds))
    sides = BoundaryParticles(x0=np.concatenate(xs), y0=np.concatenate(ys), nx=np.concatenate(nxs),
                              ny=np.concatenate(nys), n2x=np.zeros(sum(a.size for a in xs)),
                              n2y=np.zeros(sum(a.size for a in xs)), corner=False, group=group, spacing=spacing,
                              mass=mass, width=np.concatenate(ws))
    corners = [corner_particle(v[i, 0], v[i, 1], normals[i - 1], normals[i], group, spacing, widths[i - 1],
                               widths[i], mass) for i in range(k)]
    return concat(corners + [sides])


def arc_particles(centre, radius, theta0, theta1, spacing, group, fluid_inside=True, endpoints=True, mass=None):
    """Particles along the arc of the circle (centre, radius) from angle theta0 to theta1 (radians), at the arc
    spacing closest to `spacing` that divides it (their width); normals radial, towards the centre if the fluid is
    inside the circle. endpoints: include the particles at theta0 and theta1 (a full circle has one there)."""
    span = float(theta1) - float(theta0)
    full = abs(abs(span) - 2.0 * math.pi) < 1e-12
    m = _segments(radius * abs(span), spacing)
    j = np.arange(0, m + 1)
    if full:
        j = j[:-1]
    elif not endpoints:
        j = j[1:-1]
    th = theta0 + span * j / m
    cx, cy = centre
    c, s = np.cos(th), np.sin(th)
    sign = -1.0 if fluid_inside else 1.0
    return BoundaryParticles(x0=cx + radius * c, y0=cy + radius * s, nx=sign * c, ny=sign * s, n2x=np.zeros(th.size),
                             n2y=np.zeros(th.size), corner=False, group=group, spacing=spacing, mass=mass,
                             width=np.full(th.size, radius * abs(span) / m))


# ------------------------------------------------------------------ pair terms (2.6.1)-(2.6.4), Fig. 2.2
@njit(inline="always", cache=True)
def repulsion_F(y, h, beta_c2, yfloor):
    """F(y) of (2.6.4) with q = y/h and Monaghan & Kos's beta = boundary_beta c0^2 / y (beta_c2 = boundary_beta
    c0^2), y floored at yfloor."""
    yy = max(y, yfloor)
    q = yy / h
    beta = beta_c2 / yy
    if q < 2.0 / 3.0:
        return 2.0 / 3.0 * beta
    if q < 1.0:
        return beta * (2.0 * q - 1.5 * q * q)
    if q < 2.0:
        t = 2.0 - q
        return 0.5 * beta * t * t
    return 0.0


@njit(inline="always", cache=True)
def repulsion_G(x, width):
    """G(x) of (2.6.3) with |x|, the tangential distance on either side: 1 - |x|/dp_b inside dp_b."""
    ax = abs(x)
    if ax < width:
        return 1.0 - ax / width
    return 0.0


@njit(inline="always", cache=True)
def side_repulsion(dx, dy, nx, ny, width, h, beta_c2, yfloor):
    """B(T, N) = F(N) G(T) of a plain particle (or one side of a corner) with normal n: (B, N floored, acts)."""
    tn = -ny * dx + nx * dy
    g = repulsion_G(tn, width)
    nd = abs(nx * dx + ny * dy)
    if g == 0.0 or nd >= 2.0 * h:
        return 0.0, 0.0, False
    return repulsion_F(nd, h, beta_c2, yfloor) * g, max(nd, yfloor), True


@njit(inline="always", cache=True)
def side_push(srx, sry, nm, dx, dy, nx, ny, width, h, beta_c2, yfloor, ratio):
    """One side's share of (2.6.1), ratio B n, added to the sums (srx, sry) and its N (floored) to their minimum nm,
    where it acts; returns the sums."""
    bb, nd, act = side_repulsion(dx, dy, nx, ny, width, h, beta_c2, yfloor)
    if act:
        return srx + ratio * bb * nx, sry + ratio * bb * ny, min(nm, nd)
    return srx, sry, nm


@njit(inline="always", cache=True)
def tip_push(srx, sry, nm, dx, dy, nax, nay, nbx, nby, h, beta_c2, yfloor, ratio):
    """Region 1 of a convex corner (Fig. 2.2), beyond the tip: (2.6.1) along the unit radial vector with N = |r|,
    T = 0 (on the corner itself along the bisector), added to the sums as in side_push."""
    rr = math.sqrt(dx * dx + dy * dy)
    if rr < 2.0 * h:
        if rr > 0.0:
            ex = dx / rr
            ey = dy / rr
        else:
            ex = nax + nbx
            ey = nay + nby
            en = math.sqrt(ex * ex + ey * ey)
            ex /= en
            ey /= en
        bb = repulsion_F(rr, h, beta_c2, yfloor)
        return srx + ratio * bb * ex, sry + ratio * bb * ey, min(nm, max(rr, yfloor))
    return srx, sry, nm


@njit(inline="always", cache=True)
def boundary_push(srx, sry, nm, dx, dy, b, btype, bnx, bny, bn2x, bn2y, bw, bw2, h, beta_c2, yfloor, ratio):
    """The repulsion (2.6.1) of boundary particle b, added to the sums as in side_push: along its normal n_a (PLAIN),
    or by the corner rule (Fig. 2.2; module doc) with n_a, n_b and the widths w, w2 of the two sides (read only for a
    corner)."""
    kb = btype[b]
    nax = bnx[b]
    nay = bny[b]
    w = bw[b]
    if kb == PLAIN:
        return side_push(srx, sry, nm, dx, dy, nax, nay, w, h, beta_c2, yfloor, ratio)
    nbx = bn2x[b]
    nby = bn2y[b]
    w2 = bw2[b]
    if kb == CONCAVE:  # the end particle of both sides
        srx, sry, nm = side_push(srx, sry, nm, dx, dy, nax, nay, w, h, beta_c2, yfloor, ratio)
        return side_push(srx, sry, nm, dx, dy, nbx, nby, w2, h, beta_c2, yfloor, ratio)
    if dx * nay - dy * nax < 0.0:  # region 2: r . t_2 < 0, t_2 = (n_a,y, -n_a,x) along side a towards the corner
        return side_push(srx, sry, nm, dx, dy, nax, nay, w, h, beta_c2, yfloor, ratio)
    if -dx * nby + dy * nbx < 0.0:  # region 3: r . t_3 < 0, t_3 = (-n_b,y, n_b,x) along side b towards the corner
        return side_push(srx, sry, nm, dx, dy, nbx, nby, w2, h, beta_c2, yfloor, ratio)
    return tip_push(srx, sry, nm, dx, dy, nax, nay, nbx, nby, h, beta_c2, yfloor, ratio)


# ------------------------------------------------------------------ viscosity (Sec. 2.6: the run's pair term)
@njit(inline="always", cache=True)
def boundary_viscous(vcode, F, dx, dy, r, r2, ua, va, ub, vb, rhoa, rho_b, ca, c_b, h, vpar, visc_eps, vsig_w, mbv):
    """The viscous acceleration of fluid particle a from boundary particle beta: the run's pair term (solver/rates.py,
    2.5.14-2.5.19) with v_beta the wall's velocity (zeroth order), rho_beta, c_beta and the line mass mbv."""
    dvx = ua - ub
    dvy = va - vb
    if vcode == VISC_MORRIS:
        f = mbv * morris_coefficient(vpar, rhoa, rho_b, F)
        return f * dvx, f * dvy
    pi = artificial_viscosity(vcode, dvx * dx + dvy * dy, r, r2, rhoa, rho_b, ca, c_b, h, vpar, visc_eps, vsig_w)
    return -mbv * pi * F * dx, -mbv * pi * F * dy


@njit(inline="always", cache=True)
def boundary_cell(xa, ya, ox, oy, cell, ncx, ncy):
    """(near, ix, iy): the cell of (xa, ya) among the boundary particles' cells, and whether its 3 x 3 block meets
    them."""
    fx = (xa - ox) / cell
    fy = (ya - oy) / cell
    if fx < -1.0 or fy < -1.0 or fx >= ncx + 1.0 or fy >= ncy + 1.0:
        return False, 0, 0
    return True, int(math.floor(fx)), int(math.floor(fy))


@njit(parallel=True, cache=True)
def boundary_loop(n, kind, x, y, u, v, rho, m, cs, varh, hs, h,
                  bx, by, bnx, bny, bn2x, bn2y, btype, bw, bw2, bu, bv,
                  ox, oy, cell, ncx, ncy, cstart, corder,
                  mb, mbv, beta_c2, kcode, q0, vcode, visc_a, visc_eps, vsig_w, rho_b, c_b,
                  rx, ry, vx, vy, pw, nmin):
    """Per owned fluid particle a (< n): the repulsion (rx, ry) of (2.6.1)-(2.6.4) with the corner rule, the
    viscous acceleration (vx, vy) of the run's viscosity form and the wall's viscous power pw = m_a sum f_visc .
    v_beta, and nmin, the smallest (floored) normal distance N of the repelling pairs (1e300 if none; 2.7.14).
    Boundary particles are binned in cells of side `cell` (>= their reach) from (ox, oy), cstart/corder the
    cell-sorted lists; each fluid particle sums in a fixed order, so the thread count does not change results."""
    visc = vcode != VISC_NONE
    sup = kernel_support(kcode)
    for a in prange(n):
        rx[a] = 0.0
        ry[a] = 0.0
        vx[a] = 0.0
        vy[a] = 0.0
        pw[a] = 0.0
        nmin[a] = 1e300
        if kind[a] != 0:
            continue
        xa = x[a]
        ya = y[a]
        ha = hs[a] if varh else h
        ma = m[a]
        ratio = mb / (ma + mb)  # Monaghan (2005): m_beta / (m_a + m_beta)
        yfloor = N_FLOOR * ha
        near, ix, iy = boundary_cell(xa, ya, ox, oy, cell, ncx, ncy)
        if not near:
            continue
        invh = 1.0 / ha
        fscale = invh * invh * invh * invh
        rcut2 = (sup * ha) * (sup * ha)
        vpar = viscosity_parameter_at(vcode, visc_a, h, invh)
        srx = 0.0
        sry = 0.0
        svx = 0.0
        svy = 0.0
        spw = 0.0
        nm = 1e300
        ua = u[a]
        va = v[a]
        rhoa = rho[a]
        ca = cs[a]
        for jy in range(max(iy - 1, 0), min(iy + 2, ncy)):
            for jx in range(max(ix - 1, 0), min(ix + 2, ncx)):
                c = jy * ncx + jx
                for k in range(cstart[c], cstart[c + 1]):
                    b = corder[k]
                    dx = xa - bx[b]
                    dy = ya - by[b]
                    # ---- repulsion (2.6.1): direction n_beta (into the fluid), or the corner rule (Fig. 2.2)
                    srx, sry, nm = boundary_push(srx, sry, nm, dx, dy, b, btype, bnx, bny, bn2x, bn2y, bw, bw2, ha,
                                                 beta_c2, yfloor, ratio)
                    # ---- viscosity through the run's pair term, v_beta the wall's velocity (zeroth order)
                    if visc:
                        r2 = dx * dx + dy * dy
                        if r2 < rcut2 and r2 > 0.0:
                            r = math.sqrt(r2)
                            F = kernel_gradient_factor(kcode, r * invh, q0) * fscale
                            ub = bu[b]
                            vb = bv[b]
                            avx, avy = boundary_viscous(vcode, F, dx, dy, r, r2, ua, va, ub, vb, rhoa, rho_b, ca, c_b,
                                                        ha, vpar, visc_eps, vsig_w, mbv[b])
                            svx += avx
                            svy += avy
                            spw += ma * (avx * ub + avy * vb)
        rx[a] = srx
        ry[a] = sry
        vx[a] = svx
        vy[a] = svy
        pw[a] = spw
        nmin[a] = nm


class BoundaryForce:
    """The boundary-force particles of a run: their placement at a time (the rigid motion of their groups) and the
    loop's arguments. The Simulation owns one when setup.boundary_particles is set."""

    def __init__(self, particles, setup, params, support, h_max):
        self.p = particles
        self.n = particles.n
        if particles.group.size and (particles.group.min() < 0 or particles.group.max() >= len(setup.wall_motions)):
            raise InputError(f"boundary particles: group indices must be in [0, {len(setup.wall_motions)}) "
                             f"(setup.wall_motions)")
        self.motions = setup.wall_motions
        self.mass = float(particles.mass) if particles.mass is not None else float(setup.rho_fluid * setup.dp ** 2)
        self.btype = particles.kinds()
        sp = float(particles.spacing or 0.0)
        self.width = np.ascontiguousarray(np.where(particles.width > 0, particles.width, sp))
        self.width2 = np.ascontiguousarray(np.where(particles.width2 > 0, particles.width2, sp))
        # the viscous term's m_beta: the line mass of one fluid layer, rho dp dp_b (dp_b the particle's spacing; a
        # corner the mean of its two sides'), so that the line stands for the half plane of wall particles it
        # replaces: a Couette flow between such walls is within 0.5 % of the analytic profile at ny = 20 for
        # spacings dp/4 to dp (Morris' form; 1.9-3.4 % too frictional with the full fluid mass rho dp^2 at dp/2)
        side = np.where(particles.corner, 0.5 * (self.width + self.width2), self.width)
        self.viscous_mass = np.ascontiguousarray(setup.rho_fluid * setup.dp * side)
        if np.any(self.width <= 0) or np.any(self.width2[particles.corner] <= 0):
            raise InputError("boundary particles: every particle needs a positive spacing (width)")
        self.beta = float(params["boundary_beta"])
        self.dt_factor = float(params["boundary_dt_factor"])
        self.support = float(support)
        self.groups = sorted(set(int(g) for g in np.unique(particles.group)))
        self.sel = {g: np.flatnonzero(particles.group == g) for g in self.groups}
        n = self.n
        self.x, self.y = particles.x0.copy(), particles.y0.copy()
        self.nx, self.ny = particles.nx.copy(), particles.ny.copy()
        self.n2x, self.n2y = particles.n2x.copy(), particles.n2y.copy()
        self.u, self.v = np.zeros(n), np.zeros(n)
        self.set_reach(h_max)

    def set_reach(self, h_max):
        """Cell side: the largest reach of a boundary particle, max(S h, sqrt((2h)^2 + dp_b^2)) (the repulsion acts
        for N < 2h, |T| < dp_b; the viscosity within S h; the corner's region 1 within 2h)."""
        wmax = max(float(self.width.max()), float(self.width2.max()))
        self.cell = max(self.support * h_max, math.hypot(2.0 * h_max, wmax)) * (1.0 + 1e-12)

    def place(self, t, angles):
        """Positions, normals and velocities at time t: rest and slide stay put (slide: the belt velocity),
        translate moves with its velocity, rotate turns by the solver's accumulated angle angles[g] with velocity
        omega(t) x (r - c)."""
        p = self.p
        for g in self.groups:
            w = self.motions[g]
            s = self.sel[g]
            if w.kind == "rotate":
                th = angles.get(g, 0.0)
                om = w.omega_at(t)
                cx, cy = w.centre
                ct, st = math.cos(th), math.sin(th)
                dx, dy = p.x0[s] - cx, p.y0[s] - cy
                self.x[s] = cx + ct * dx - st * dy
                self.y[s] = cy + st * dx + ct * dy
                for a, b, src_a, src_b in ((self.nx, self.ny, p.nx, p.ny), (self.n2x, self.n2y, p.n2x, p.n2y)):
                    a[s] = ct * src_a[s] - st * src_b[s]
                    b[s] = st * src_a[s] + ct * src_b[s]
                self.u[s] = -om * (self.y[s] - cy)
                self.v[s] = om * (self.x[s] - cx)
            elif w.kind == "translate":
                self.x[s] = p.x0[s] + w.velocity[0] * t
                self.y[s] = p.y0[s] + w.velocity[1] * t
                self.u[s], self.v[s] = w.velocity
            elif w.kind == "slide":
                self.u[s], self.v[s] = w.velocity
        self._bin()

    def _bin(self):
        """Cell-sort the placed particles (cells of side self.cell from their lower-left corner)."""
        c = self.cell
        self.ox, self.oy = float(self.x.min()), float(self.y.min())
        ix = np.floor((self.x - self.ox) / c).astype(np.int64)
        iy = np.floor((self.y - self.oy) / c).astype(np.int64)
        self.ncx, self.ncy = int(ix.max()) + 1, int(iy.max()) + 1
        key = iy * self.ncx + ix
        self.order = np.argsort(key, kind="stable").astype(np.int64)
        self.cstart = np.searchsorted(key[self.order], np.arange(self.ncx * self.ncy + 1)).astype(np.int64)

    def evaluate(self, sim, n, out):
        """The loop for sim's owned particles [0, n) into out = (rx, ry, vx, vy, pw, nmin)."""
        e = sim.eos
        boundary_loop(n, sim.kind, sim.x, sim.y, sim.u, sim.v, sim.rho, sim.m, sim.cs, sim.variable_h, sim.hs,
                      sim.h, self.x, self.y, self.nx, self.ny, self.n2x, self.n2y, self.btype, self.width,
                      self.width2, self.u, self.v, self.ox, self.oy, self.cell, self.ncx, self.ncy, self.cstart,
                      self.order, self.mass, self.viscous_mass, self.beta * e.c0 * e.c0, sim.kcode, sim.q0,
                      sim.vcode, sim.visc_a,
                      SOFTENING, sim.vsig_w, sim.rho_fluid, e.c0, *out)
