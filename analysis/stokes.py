"""Stokes reference solver for the twin-cam mixer (Chapter 3): quasi-static creeping flow by Taylor-Hood FEM.

An optional reference beside the SPH solver (extra `stokes`: scikit-fem and triangle); the SPH solver never
imports it and it imports nothing of `solver`: the geometry is rebuilt here from the scene's keys (same names and
defaults as solver/scenes/twin_cam.py, see docs/twin_cam.md).

Why quasi-static Stokes. The experiment's fluid has mu = 50 Pa s and rho = 1500 kg/m^3 at 0.5 rpm: Re ~ 1e-3
(Sec. 3.5) and the viscous relaxation time over the cam period t_visc/t_cam ~ 2.5e-6 ((3.5.1)), so at each instant
the velocity is the steady Stokes flow in the instantaneous geometry, driven by the cams' rigid rotation, with no
slip on the casing. Inertia and the history do not enter.

Weak form (units: x in mm, u in mm/s, mu in Pa s, so p and stress are in Pa). Find u in [P2]^2 with u = g on the
boundary and p in P1 with int p = 0 such that, for all v in [P2]^2 vanishing on the boundary and all q in P1,

    int 2 mu eps(u):eps(v) dA - int p div v dA = 0,      int q div u dA = 0,      eps(u) = (grad u + grad u^T)/2.

p is pinned at one node and shifted to zero mean; that drops one continuity row, which the others imply when the
wall data have zero net flux (rigid rotations on straight edges and circle chords, and no slip, do exactly).
The viscous dissipation per unit depth is Phi = int 2 mu eps:eps dA = a(u_h, u_h); the walls' work is
sum_j g_j . r_j over the boundary nodal reactions r = K x of the assembled system, and the two agree exactly (the
discrete energy identity), so the cams' torques T_i = sum_j (x_j - c_i) x r_j satisfy sum_i T_i omega_i = Phi.
With x in mm, Phi is in Pa mm^2/s = 1e-6 W/m and T in Pa mm^2 = 1e-6 N m/m: the twin-cam functions report W/m and
N m/m (per metre of depth).

Time. The cams turn at omega = 2 pi rpm / 60; the left cam's tip is at cam_angle + omega t, the right one's at the
same angle (rotation co), at -(cam_angle + omega t) (counter: mirrored about the line through the barrel
centres, turning clockwise) or at pi - (cam_angle + omega t) (mirrored: the mirror image about x = W/2, turning
clockwise; it needs cam_radius below W/2 - R = 26.24 mm, which the scene checks and this module does not).
An equilateral cam repeats after 1/3 turn, so the flow is periodic with T = 20/rpm s (40 s at 0.5 rpm). The scene's sin^2 spin-up is not modelled: after it, the cams lag the impulsive start by
spin_up/2, so compare the scene at t with these fields at t - spin_up/2.

Advection (`advect`) through the quasi-static sequence uses fields solved on n_angles equally spaced angles over
1/3 turn, cached, and linear interpolation in time between the two nearest. Each field is extended into the cams
by their rigid rotation and outside the casing by zero (continuous, as the boundary data are), so a tracer never
meets a hole. The interpolation error is O(dtheta^2) max|d^2 u/dtheta^2| / 8 away from the cams, but first order,
O(|grad u| omega r_cam dt_grid), in the band a cam edge sweeps between two grid angles; `angle_interpolation_error`
measures it. Measured at h = 2 mm, rotation co, first interval, the RMS over the fluid (1 mm lattice) of the
mid-angle error over the RMS speed (cam_radius 27.5 mm): 5.6 % at 12 angles (10 deg), 2.1 % at 24 (5 deg),
0.71 % at 48 (2.5 deg), an observed order of about 1.5 between the two.

Meshes (`twin_cam_mesh`): element size h far from the walls, h/4 in the cams' closest approach (4.85 mm) and ~h/3
in the 6.26 mm tip gaps (GAP_*), h/10 at the cam tips and cusps (CORNER_*), the casing's vertices on its arcs.
Measured at t = 0 (0.5 rpm, mu = 50 Pa s, co, cam_radius 27.5 mm): cams' power 4.4608e-3, 4.4558e-3, 4.4564e-3
W/m at h = 4, 2, 1 mm (3780, 14 048, 55 835 elements; mesh and solve 0.8, 2.2, 20 s on one core); over a period
(24 angles, h = 2 mm) it varies between 4.46e-3 and 5.56e-3 W/m, mean 5.14e-3 (at 28 mm: 4.9e-3 to 6.3e-3,
mean 5.77e-3).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy import sparse
from scipy.spatial import cKDTree

__all__ = ["StokesSolution", "stokes_solve", "annulus_mesh", "couette_velocity", "couette_torque", "twin_cam_power",
           "twin_cam_geometry", "twin_cam_mesh", "twin_cam_solve", "twin_cam_velocity", "twin_cam_flow",
           "advect", "angle_interpolation_error", "casing_area", "cam_area"]

# scene defaults (solver/scenes/twin_cam.py, docs/twin_cam.md); mu is the experiment's 50 Pa s, not the scene's
TWIN_CAM = dict(width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0, rotation="co", rpm=0.5, mu=50.0)
UNIT_POWER = 1e-6  # Pa mm^2/s -> W/m (per metre of depth)
UNIT_TORQUE = 1e-6  # Pa mm^2 -> N m/m


def _skfem():
    import skfem  # the optional `stokes` extra
    return skfem


def _triangulate(tri, opts):
    import triangle
    return triangle.triangulate(tri, opts)


# ------------------------------------------------------------------ the Stokes solve
@dataclass
class StokesSolution:
    """A Taylor-Hood solution: velocity dofs `u` on `basis_u` ([P2]^2), pressure dofs `p` on `basis_p` (P1),
    viscosity `mu`, the nodal reactions `reaction` (boundary rows of K x; zero elsewhere) and a(u_h, u_h)."""
    mesh: object
    basis_u: object
    basis_p: object
    u: np.ndarray
    p: np.ndarray
    mu: float
    reaction: np.ndarray = field(repr=False)
    energy: float
    _interp: object = field(default=None, repr=False)

    def velocity(self, points):
        """Velocity (N, 2) at points (N, 2); NaN outside the mesh."""
        if self._interp is None:
            self._interp = P2Interpolator(self.mesh, self.basis_u, self.u)
        return self._interp(points)

    def dissipation(self):
        """int 2 mu eps(u):eps(u) dA = a(u_h, u_h) (units of mu x velocity^2)."""
        return self.energy

    def torque(self, facets, centre):
        """Torque about `centre` of the nodal reactions on the boundary dofs of `facets`: the moment the wall
        exerts on the fluid (its work rate is omega times this for a wall turning at omega)."""
        comp = _component_dofs(self.basis_u, facets)
        x = self.basis_u.doflocs
        rx, ry = self.reaction[comp[0]], self.reaction[comp[1]]
        return float(np.sum((x[0, comp[0]] - centre[0]) * ry - (x[1, comp[1]] - centre[1]) * rx))

    def divergence_norms(self):
        """(int div u dA, ||div u||_L2, ||grad u||_L2)."""
        skfem = _skfem()
        from skfem.helpers import ddot, div, grad
        w = self.basis_u.interpolate(self.u)
        one = skfem.Functional(lambda w: div(w["u"]))
        sq = skfem.Functional(lambda w: div(w["u"]) ** 2)
        gg = skfem.Functional(lambda w: ddot(grad(w["u"]), grad(w["u"])))
        return (float(one.assemble(self.basis_u, u=w)), math.sqrt(sq.assemble(self.basis_u, u=w)),
                math.sqrt(gg.assemble(self.basis_u, u=w)))

    def velocity_error(self, exact):
        """L2 norm of u_h - exact over the mesh (exact: callable (2, ...) -> (2, ...))."""
        skfem = _skfem()
        fine = skfem.Basis(self.mesh, self.basis_u.elem, intorder=8)
        fn = skfem.Functional(lambda w: sum((w["u"][i] - exact(w.x)[i]) ** 2 for i in range(2)))
        return math.sqrt(fn.assemble(fine, u=fine.interpolate(self.u)))


def _component_dofs(basis, facets):
    """The x and y velocity dofs on `facets` (vertex and edge-midpoint dofs of P2)."""
    d = basis.get_dofs(facets)
    return [np.concatenate([d.nodal[f"u^{c}"], d.facet[f"u^{c}"]]) for c in (1, 2)]


def stokes_solve(mesh, mu, walls):
    """Taylor-Hood P2/P1 Stokes solve on a skfem MeshTri with Dirichlet velocity on every boundary facet.

    walls: {boundary name in mesh.boundaries: g} with g(x) -> (2, N) velocity at points x (2, N); together they
    must cover the whole boundary. Pressure has zero mean."""
    skfem = _skfem()
    from skfem.helpers import ddot, div, sym_grad
    ub = skfem.Basis(mesh, skfem.ElementVector(skfem.ElementTriP2()), intorder=4)
    pb = ub.with_element(skfem.ElementTriP1())
    A = mu * skfem.BilinearForm(lambda u, v, w: 2.0 * ddot(sym_grad(u), sym_grad(v))).assemble(ub)
    B = skfem.BilinearForm(lambda u, q, w: div(u) * q).assemble(ub, pb)  # (Np, Nu)
    K = sparse.bmat([[A, -B.T], [-B, None]], format="csr")
    nu, np_ = ub.N, pb.N
    x = np.zeros(nu + np_)
    covered = np.zeros(0, int)
    dirichlet = []
    for name, g in walls.items():
        facets = mesh.boundaries[name]
        covered = np.union1d(covered, facets)
        for c, idx in enumerate(_component_dofs(ub, facets)):
            x[idx] = np.asarray(g(ub.doflocs[:, idx]))[c]
            dirichlet.append(idx)
    missing = np.setdiff1d(mesh.boundary_facets(), covered)
    if missing.size:
        raise ValueError(f"stokes_solve: {missing.size} boundary facets have no wall velocity")
    D = np.unique(np.concatenate(dirichlet))
    # p is fixed at its first dof, then shifted to zero mean: its continuity row is implied by the others when the
    # wall data have zero net flux (pinning keeps K sparse; a mean-value multiplier row makes SuperLU ~20x slower)
    x = skfem.solve(*skfem.condense(K, np.zeros_like(x), x=x, D=np.append(D, nu)))
    weights = skfem.LinearForm(lambda q, w: q).assemble(pb)
    x[nu:] -= (weights @ x[nu:]) / weights.sum()
    reaction = np.zeros(nu)
    reaction[D] = (K @ x)[D]
    return StokesSolution(mesh, ub, pb, x[:nu], x[nu:], mu, reaction, float(x[:nu] @ (A @ x[:nu])))


class P2Interpolator:
    """Evaluate a [P2]^2 field at arbitrary points: triangle lookup (matplotlib's trapezoid map), barycentric
    coordinates, the six quadratic Lagrange functions. NaN outside the mesh."""

    def __init__(self, mesh, basis, u):
        from matplotlib.tri import Triangulation
        self.p, self.t = mesh.p, mesh.t
        self.finder = Triangulation(self.p[0], self.p[1], self.t.T).get_trifinder()
        nodal, facet = basis.nodal_dofs, basis.facet_dofs  # (2, n_vertices), (2, n_facets)
        # per element: values at its 3 vertices and at its edges' midpoints (t2f: edges 01, 12, 02)
        self.uv = np.stack([u[nodal[c]][self.t] for c in range(2)])  # (2, 3, n_el)
        self.ue = np.stack([u[facet[c]][mesh.t2f] for c in range(2)])
        a, b, c = (self.p[:, self.t[i]] for i in range(3))
        self.a, self.ba, self.ca = a, b - a, c - a
        self.det = self.ba[0] * self.ca[1] - self.ba[1] * self.ca[0]

    def __call__(self, points):
        pts = np.asarray(points, float).reshape(-1, 2)
        e = self.finder(pts[:, 0], pts[:, 1])
        out = np.full(pts.shape, np.nan)
        ok = e >= 0
        e = e[ok]
        d = pts[ok].T - self.a[:, e]
        l1 = (d[0] * self.ca[1, e] - d[1] * self.ca[0, e]) / self.det[e]
        l2 = (self.ba[0, e] * d[1] - self.ba[1, e] * d[0]) / self.det[e]
        l0 = 1.0 - l1 - l2
        phi = np.stack([l0 * (2 * l0 - 1), l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), 4 * l0 * l1, 4 * l1 * l2, 4 * l0 * l2])
        vals = np.concatenate([self.uv[:, :, e], self.ue[:, :, e]], axis=1)  # (2, 6, n)
        out[ok] = np.einsum("kn,ckn->nc", phi, vals)
        return out


# ------------------------------------------------------------------ meshing
def _mesh_from_triangle(tri):
    skfem = _skfem()
    return skfem.MeshTri(np.ascontiguousarray(tri["vertices"].T), np.ascontiguousarray(tri["triangles"].T))


def _graded(length, size_at, n_min):
    """Parameter values 0 = s_0 < ... < s_n = 1 (n >= n_min) along a curve whose arc length is `length` x s, spaced
    by the local target size size_at(s) (evaluated on a fine sample)."""
    q = np.linspace(0.0, 1.0, 2001)
    dens = length / np.maximum(size_at(q), 1e-12)  # elements per unit of s
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(q))])
    n = max(int(math.ceil(cum[-1])), n_min)
    return np.interp(np.linspace(0.0, cum[-1], n + 1), cum, q)


def _loop(points):
    """Segments closing a loop of n points starting at index 0."""
    n = len(points)
    return np.column_stack([np.arange(n), (np.arange(n) + 1) % n])


def _pslg_mesh(loops, holes, size, circles=None):
    """Quality constrained Delaunay mesh (min angle 30 deg) of the region bounded by `loops` (lists of boundary
    points, each a closed polygon) with `holes` (a point inside each hole), refined until every triangle's area is
    at most that of an equilateral triangle of side size(centroid). circles: {loop index: [(centre, radius), ...]}:
    the vertices the quality refinement inserted on that loop's chords are moved onto the nearest of the circles."""
    verts, segs, marks, off = [], [], [], 0
    for i, pts in enumerate(loops):
        verts.append(pts)
        segs.append(_loop(pts) + off)
        marks.append(np.full(len(pts), i + 2))  # triangle reserves markers 0 and 1
        off += len(pts)
    tri = {"vertices": np.concatenate(verts), "segments": np.concatenate(segs),
           "segment_markers": np.concatenate(marks)[:, None]}
    if len(holes):
        tri["holes"] = np.asarray(holes, float)
    area = lambda s: math.sqrt(3.0) / 4.0 * s ** 2
    out = _triangulate(tri, f"pq30a{area(float(np.max(size(tri['vertices'])))):.12g}")
    for _ in range(8):
        cen = out["vertices"][out["triangles"]].mean(axis=1)
        target = area(size(cen))
        v = out["vertices"][out["triangles"]]
        actual = 0.5 * np.abs((v[:, 1, 0] - v[:, 0, 0]) * (v[:, 2, 1] - v[:, 0, 1])
                              - (v[:, 2, 0] - v[:, 0, 0]) * (v[:, 1, 1] - v[:, 0, 1]))
        if np.all(actual <= 1.2 * target):
            break
        out = _triangulate({"vertices": out["vertices"], "triangles": out["triangles"], "segments": out["segments"],
                            "segment_markers": out["segment_markers"], "vertex_markers": out["vertex_markers"],
                            "triangle_max_area": target}, "rpq30a")
    v, marker = out["vertices"], out["vertex_markers"][:, 0]
    for i, cs in (circles or {}).items():
        on = marker == i + 2
        d = np.stack([np.abs(np.hypot(*(v[on] - c).T) - r) for c, r in cs])
        near = np.argmin(d, axis=0)
        for j, (c, r) in enumerate(cs):
            sel = np.flatnonzero(on)[near == j]
            rel = v[sel] - c
            v[sel] = c + r * rel / np.hypot(*rel.T)[:, None]
    return _mesh_from_triangle(out)


def annulus_mesh(r_in, r_out, h):
    """Mesh of r_in < r < r_out about the origin, element size h, boundaries 'inner' and 'outer' (polygons with
    their vertices on the circles)."""
    circle = lambda r: (lambda th: np.column_stack([r * np.cos(th), r * np.sin(th)]))(
        np.linspace(0.0, 2 * math.pi, max(int(math.ceil(2 * math.pi * r / h)), 8), endpoint=False))
    origin = np.zeros(2)
    mesh = _pslg_mesh([circle(r_out), circle(r_in)], [[0.0, 0.0]], lambda x: np.full(len(x), h),
                      circles={0: [(origin, r_out)], 1: [(origin, r_in)]})
    mid = 0.5 * (r_in + r_out)
    return mesh.with_boundaries({"inner": lambda x: np.hypot(x[0], x[1]) < mid,
                                 "outer": lambda x: np.hypot(x[0], x[1]) >= mid})


def couette_velocity(x, r_in, r_out, omega):
    """Exact Stokes (and Navier-Stokes) circular Couette flow, inner cylinder turning at omega, outer at rest:
    u_theta = A r + B / r with A = -omega r_in^2 / (r_out^2 - r_in^2), B = omega r_in^2 r_out^2 / (r_out^2 - r_in^2).
    x: (2, ...) -> (2, ...)."""
    A = -omega * r_in ** 2 / (r_out ** 2 - r_in ** 2)
    B = omega * r_in ** 2 * r_out ** 2 / (r_out ** 2 - r_in ** 2)
    r2 = x[0] ** 2 + x[1] ** 2
    f = A + B / r2  # u_theta / r
    return np.stack([-f * x[1], f * x[0]])


def couette_torque(r_in, r_out, omega, mu):
    """Torque per unit depth the inner cylinder exerts on the fluid: 4 pi mu B (shear stress 2 mu B / r^2 times
    r on the circumference 2 pi r); the dissipation equals torque x omega."""
    return 4.0 * math.pi * mu * omega * r_in ** 2 * r_out ** 2 / (r_out ** 2 - r_in ** 2)


# ------------------------------------------------------------------ the twin-cam geometry
def _barrel_centres(width, barrel_radius):
    R = barrel_radius
    return np.array([[R, R], [width - R, R]])


def _cusp_angle(width, barrel_radius):
    """Polar angle of the upper cusp seen from the left barrel centre."""
    half = 0.5 * width - barrel_radius
    return math.atan2(math.sqrt(barrel_radius ** 2 - half ** 2), half)


def casing_area(width=120.0, barrel_radius=33.76):
    """Area of the union of the two discs: 2 pi R^2 minus their lens 2 R^2 acos(d/2R) - (d/2) sqrt(4R^2 - d^2)."""
    R, d = barrel_radius, width - 2.0 * barrel_radius
    return 2 * math.pi * R ** 2 - (2 * R ** 2 * math.acos(d / (2 * R)) - 0.5 * d * math.sqrt(4 * R ** 2 - d ** 2))


def cam_area(cam_radius=27.5):
    """Area of an equilateral triangle of circumradius r: 3 sqrt(3) r^2 / 4."""
    return 3.0 * math.sqrt(3.0) / 4.0 * cam_radius ** 2


def twin_cam_geometry(angle, width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0, rotation="co",
                      rpm=0.5):
    """The cams after turning by `angle` (rad, the left cam's rotation since t = 0): dict with 'centres' (2, 2),
    'cams' (two (3, 2) counter-clockwise vertex arrays), 'omegas' (rad/s, counter-clockwise positive)."""
    if rotation not in ("co", "counter", "mirrored"):
        raise ValueError(f"rotation: {rotation!r} is not co, counter or mirrored")
    c = _barrel_centres(width, barrel_radius)
    a = math.radians(cam_angle) + angle
    tips = {"co": (a, a), "counter": (a, -a), "mirrored": (a, math.pi - a)}[rotation]
    om = 2.0 * math.pi * rpm / 60.0
    th = 2.0 * math.pi * np.arange(3) / 3.0
    cams = [np.column_stack([c[i, 0] + cam_radius * np.cos(tips[i] + th), c[i, 1] + cam_radius * np.sin(tips[i] + th)])
            for i in range(2)]
    return {"centres": c, "cams": cams, "omegas": (om, om if rotation == "co" else -om)}


def _segment_distance(x, a, b):
    """Distance of points x (N, 2) from the segment a-b."""
    ab = b - a
    s = np.clip(((x - a) @ ab) / float(ab @ ab), 0.0, 1.0)
    return np.hypot(*(x - a - s[:, None] * ab).T)


def _polygon_distance(x, verts):
    return np.min([_segment_distance(x, verts[i], verts[(i + 1) % len(verts)]) for i in range(len(verts))], axis=0)


def _inside_polygon(x, verts):
    """Points x (N, 2) strictly inside the convex counter-clockwise polygon verts."""
    inside = np.ones(len(x), bool)
    for i in range(len(verts)):
        a, b = verts[i], verts[(i + 1) % len(verts)]
        inside &= (b[0] - a[0]) * (x[:, 1] - a[1]) - (b[1] - a[1]) * (x[:, 0] - a[0]) > 0.0
    return inside


def _inside_casing(x, width, barrel_radius):
    c = _barrel_centres(width, barrel_radius)
    return (np.hypot(*(x - c[0]).T) < barrel_radius) | (np.hypot(*(x - c[1]).T) < barrel_radius)


def fluid_mask(points, angle, margin=0.0, width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0,
               rotation="co", rpm=0.5):
    """True for points (N, 2) in the fluid at cam rotation `angle` (rad) and at least `margin` mm from the casing's
    circles and from both cams."""
    x = np.asarray(points, float).reshape(-1, 2)
    c = _barrel_centres(width, barrel_radius)
    ok = (np.hypot(*(x - c[0]).T) < barrel_radius - margin) | (np.hypot(*(x - c[1]).T) < barrel_radius - margin)
    for verts in twin_cam_geometry(angle, width, barrel_radius, cam_radius, cam_angle, rotation, rpm)["cams"]:
        ok &= ~_inside_polygon(x, verts) & (_polygon_distance(x, verts) > margin)
    return ok


# the size field: h far away, down to GAP_MIN h where the local width (the sum of the two smallest wall distances)
# falls below GAP_LENGTH (tip gaps 6.26 mm, cams' closest approach 4.85 mm), and to CORNER_MIN h at the cam tips
# and cusps (the corner singularities), growing linearly over CORNER_LENGTH
GAP_LENGTH, GAP_MIN = 16.0, 0.25
CORNER_LENGTH, CORNER_MIN = 10.0, 0.1


def twin_cam_mesh(angle, h=2.0, width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0, rotation="co"):
    """Mesh of the fluid at cam rotation `angle` (rad): the casing polygon (two arcs, vertices on the circles,
    meeting at the cusps) minus the two triangular cams; element size h far from the walls, refined in the gaps and
    at the corners (GAP_*, CORNER_*). Boundaries 'casing', 'cam_left', 'cam_right'."""
    geo = twin_cam_geometry(angle, width, barrel_radius, cam_radius, cam_angle, rotation)
    c, cams, R = geo["centres"], geo["cams"], barrel_radius
    a0 = _cusp_angle(width, R)
    arcs = [(c[0], a0, 2 * math.pi - a0), (c[1], -(math.pi - a0), math.pi - a0)]  # counter-clockwise, cusp to cusp
    dense = np.concatenate([ci + R * np.column_stack([np.cos(th), np.sin(th)])
                            for ci, t0, t1 in arcs for th in [np.linspace(t0, t1, 4000)]])
    casing_tree = cKDTree(dense)
    corners = np.concatenate([cams[0], cams[1], dense[[0, 3999]]])

    def size(x):
        x = np.atleast_2d(x)
        d = np.sort(np.stack([casing_tree.query(x)[0], _polygon_distance(x, cams[0]), _polygon_distance(x, cams[1])]),
                    axis=0)
        f_gap = np.clip((d[0] + d[1]) / GAP_LENGTH, GAP_MIN, 1.0)
        dc = np.min(np.hypot(x[:, None, 0] - corners[None, :, 0], x[:, None, 1] - corners[None, :, 1]), axis=1)
        f_corner = np.clip(dc / CORNER_LENGTH, CORNER_MIN, 1.0)
        return h * np.minimum(f_gap, f_corner)

    casing = []
    for ci, t0, t1 in arcs:
        arc = lambda s: ci + R * np.column_stack([np.cos(t0 + s * (t1 - t0)), np.sin(t0 + s * (t1 - t0))])
        s = _graded(R * (t1 - t0), lambda q: size(arc(q)), 4)
        casing.append(arc(s[:-1]))  # each arc without its end cusp (the next arc starts there)
    holes = []
    loops = [np.concatenate(casing)]
    for verts in cams:
        edges = []
        for k in range(3):
            a, b = verts[k], verts[(k + 1) % 3]
            seg = lambda s: a + s[:, None] * (b - a)
            s = _graded(float(np.hypot(*(b - a))), lambda q: size(seg(q)), 2)
            edges.append(seg(s[:-1]))
        loops.append(np.concatenate(edges))
        holes.append(verts.mean(axis=0))
    mesh = _pslg_mesh(loops, holes, size, circles={0: [(c[0], R), (c[1], R)]})
    tol = 1e-6 * width

    def on_cam(i):
        return lambda x: _polygon_distance(x.T, cams[i]) < tol
    return mesh.with_boundaries({"cam_left": on_cam(0), "cam_right": on_cam(1),
                                 "casing": lambda x: (_polygon_distance(x.T, cams[0]) >= tol)
                                 & (_polygon_distance(x.T, cams[1]) >= tol)})


# ------------------------------------------------------------------ the quasi-static twin-cam flow
@dataclass
class TwinCamField:
    """The Stokes flow at one cam angle: `solution`, the cams' geometry, their torques (N m/m, the moment each cam
    exerts on the fluid), the total power (W/m, = the viscous dissipation = sum of torque x omega)."""
    angle: float
    geometry: dict
    solution: StokesSolution
    params: dict
    torques: tuple
    power: float

    def velocity(self, points):
        """Velocity (mm/s) at points (N, 2) (mm): the FEM field in the fluid, the rigid rotation inside a cam, zero
        outside the casing."""
        return _extended(self.solution.velocity, self.geometry, points)


def _extended(fem_velocity, geometry, points):
    """fem_velocity where it is defined (not NaN), the cams' rigid rotation inside them, zero elsewhere."""
    pts = np.asarray(points, float).reshape(-1, 2)
    u = fem_velocity(pts)
    miss = np.isnan(u[:, 0])
    if np.any(miss):
        q = pts[miss]
        fill = np.zeros_like(q)
        for verts, ci, om in zip(geometry["cams"], geometry["centres"], geometry["omegas"]):
            ins = _inside_polygon(q, verts)
            fill[ins] = om * np.column_stack([-(q[ins, 1] - ci[1]), q[ins, 0] - ci[0]])
        u[miss] = fill
    return u


def twin_cam_solve(angle, h=2.0, width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0, rotation="co",
                   rpm=0.5, mu=50.0):
    """The quasi-static Stokes field after the cams turned by `angle` (rad): cams in rigid rotation at rpm, no slip
    on the casing, viscosity mu (Pa s)."""
    geo = twin_cam_geometry(angle, width, barrel_radius, cam_radius, cam_angle, rotation, rpm)
    mesh = twin_cam_mesh(angle, h, width, barrel_radius, cam_radius, cam_angle, rotation)

    def rigid(i):
        ci, om = geo["centres"][i], geo["omegas"][i]
        return lambda x: om * np.stack([-(x[1] - ci[1]), x[0] - ci[0]])
    sol = stokes_solve(mesh, mu, {"casing": lambda x: np.zeros_like(x), "cam_left": rigid(0), "cam_right": rigid(1)})
    torques = tuple(UNIT_TORQUE * sol.torque(mesh.boundaries[name], geo["centres"][i])
                    for i, name in enumerate(("cam_left", "cam_right")))
    params = dict(h=h, width=width, barrel_radius=barrel_radius, cam_radius=cam_radius, cam_angle=cam_angle,
                  rotation=rotation, rpm=rpm, mu=mu)
    return TwinCamField(angle, geo, sol, params, torques, UNIT_POWER * sol.dissipation())


def twin_cam_velocity(t, h=2.0, width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0, rotation="co",
                      rpm=0.5, mu=50.0):
    """The quasi-static Stokes field at time t (s): angle omega t (one solve in the instantaneous geometry).
    Returns a TwinCamField: .velocity(points), .power (W/m), .torques (N m/m), .solution."""
    return twin_cam_solve(2.0 * math.pi * rpm / 60.0 * t, h, width, barrel_radius, cam_radius, cam_angle, rotation,
                          rpm, mu)


@lru_cache(maxsize=1024)
def _angle_field(k, n_angles, h, width, barrel_radius, cam_radius, cam_angle, rotation, rpm, mu):
    """(extended velocity, power in W/m) of grid angle k (only the interpolation tables are kept: ~2 MB at
    h = 2 mm)."""
    f = twin_cam_solve(2.0 * math.pi / 3.0 * k / n_angles, h, width, barrel_radius, cam_radius, cam_angle,
                       rotation, rpm, mu)
    interp, geometry = P2Interpolator(f.solution.mesh, f.solution.basis_u, f.solution.u), f.geometry
    return (lambda points: _extended(interp, geometry, points)), f.power


def twin_cam_power(t, n_angles=24, h=2.0, width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0,
                   rotation="co", rpm=0.5, mu=50.0):
    """The cams' power (W/m, = the viscous dissipation) of the quasi-static flow at times t (s, an array), linear in
    the angle between the solves of twin_cam_flow (the same cache: no solve twice)."""
    key = (n_angles, h, width, barrel_radius, cam_radius, cam_angle, rotation, rpm, mu)
    grid = np.array([_angle_field(k, *key)[1] for k in range(n_angles)])
    s = (2.0 * math.pi * rpm / 60.0 * np.asarray(t, float)) % (2.0 * math.pi / 3.0) / (2.0 * math.pi / 3.0 / n_angles)
    k = np.minimum(s.astype(int), n_angles - 1)
    w = s - k
    return (1.0 - w) * grid[k] + w * grid[(k + 1) % n_angles]


def twin_cam_flow(n_angles=24, h=2.0, width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0,
                  rotation="co", rpm=0.5, mu=50.0):
    """velocity(points, t): the quasi-static field at time t, interpolated linearly in time between cached solves at
    n_angles angles over 1/3 turn (the flow's period; see the module docstring for the error)."""
    key = (n_angles, h, width, barrel_radius, cam_radius, cam_angle, rotation, rpm, mu)
    om = 2.0 * math.pi * rpm / 60.0
    step = 2.0 * math.pi / 3.0 / n_angles

    def velocity(points, t):
        s = (om * t) % (2.0 * math.pi / 3.0) / step
        k = min(int(s), n_angles - 1)
        w = s - k
        u = (1.0 - w) * _angle_field(k, *key)[0](points)
        if w > 0.0:
            u = u + w * _angle_field((k + 1) % n_angles, *key)[0](points)
        return u
    return velocity


def advect(points, t0, t1, dt, velocity=None, **twin_cam):
    """Positions (N, 2) at t1 of tracers at `points` (N, 2) at t0, by classical RK4 with steps of at most |dt|
    (t1 < t0 runs backwards). velocity(points, t) -> (N, 2); by default the quasi-static twin-cam flow of
    twin_cam_flow(**twin_cam)."""
    if velocity is None:
        velocity = twin_cam_flow(**twin_cam)
    x = np.array(points, float).reshape(-1, 2)
    n = max(int(math.ceil(abs(t1 - t0) / abs(dt) - 1e-9)), 1)
    step = (t1 - t0) / n
    for i in range(n):
        t = t0 + i * step
        k1 = velocity(x, t)
        k2 = velocity(x + 0.5 * step * k1, t + 0.5 * step)
        k3 = velocity(x + 0.5 * step * k2, t + 0.5 * step)
        k4 = velocity(x + step * k3, t + step)
        x = x + step / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return x


def angle_interpolation_error(n_angles, k=0, spacing=1.0, **twin_cam):
    """RMS over the fluid (a lattice of `spacing` mm) of the field at the middle of grid interval k minus the
    linear interpolation of its two ends, over the RMS speed there: the time-interpolation error of twin_cam_flow."""
    p = dict(TWIN_CAM, h=2.0)
    p.update(twin_cam)
    p.pop("n_angles", None)
    step = 2.0 * math.pi / 3.0 / n_angles
    fields = [twin_cam_solve(a, **p) for a in (k * step, (k + 0.5) * step, (k + 1) * step)]
    W, R = p["width"], p["barrel_radius"]
    g = np.arange(0.5 * spacing, W, spacing)
    X, Y = np.meshgrid(g, np.arange(0.5 * spacing, 2 * R, spacing))
    pts = np.column_stack([X.ravel(), Y.ravel()])
    mid_geo = fields[1].geometry
    fluid = _inside_casing(pts, W, R) & ~_inside_polygon(pts, mid_geo["cams"][0]) \
        & ~_inside_polygon(pts, mid_geo["cams"][1])
    pts = pts[fluid]
    mid = fields[1].velocity(pts)
    interp = 0.5 * (fields[0].velocity(pts) + fields[2].velocity(pts))
    return float(np.sqrt(np.mean(np.sum((interp - mid) ** 2, axis=1)) / np.mean(np.sum(mid ** 2, axis=1))))
