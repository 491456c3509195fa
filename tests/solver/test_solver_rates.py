"""The compiled rate loops against an O(N^2) numpy evaluation of the thesis formulas with the minimum-image
convention: continuity (2.5.5), pressure gradient (2.5.12) and the four viscous terms (2.5.14), (2.5.17),
(2.5.18) (with the thesis' and the linear signal velocity), (2.5.19) (with the parameter the calibration gives),
the anti-clumping term (2.10.1) in the form (2.10.2) and Monaghan (2000)'s, the shifting gradients, and in a
channel with a sliding wall the power the wall feeds into the fluid.

(2.5.12) as printed reads (P_b/rho_b^2 + P_b/rho_b^2), a typo: the symmetric form of (2.5.11) and (2.10.1)
is (P_a/rho_a^2 + P_b/rho_b^2), which is what the reference below uses.

This is the PHYSICS oracle of the rate loops: its kernels (sph_helpers.KERNELS_NP), its constants and the
mapping of nu onto each viscosity form's parameter come from the thesis and the continuum derivation, not from
the solver (test_solver_pair_loops.py, in contrast, is an equivalence test against the solver's older loops).
A wrong softening, a wrong C or a wrong nu -> parameter mapping in the solver fails test_viscous_terms_brute_force."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

import solver
from solver.kernels import KERNEL_SUPPORT

from sph_helpers import KERNELS_NP, pair_geometry

REL = 1e-10

# the oracle's constants, typed from the thesis (not imported from solver.viscosity)
EPS = 0.01  # beta of (2.5.14)/(2.5.17): "a small constant" in the thesis; 0.01 as in Monaghan (1992), eta^2 = 0.01 h^2
CLEARY_C = 19.8  # (2.5.17): "the constant C = 19.8"
# the Taylor-Green case of _state, set explicitly: unit periodic square, U = 1, nu = U L / re,
# dp = 1 / nx, h = h_over_dp dp, c0 = sound_speed U (= c at the fluid density since rho0_ratio = 1)
NX, RE, H_OVER_DP, C0 = 20, 50.0, 1.95, 10.0
NU, H = 1.0 / RE, H_OVER_DP / NX


def _state(kernel, viscosity, steps=3, **over):
    sim = solver.build("taylor_green", dict({"nx": NX, "jitter": 0.4, "shifting": 0.0, "kernel": kernel,
                                             "viscosity": viscosity, "re": RE, "seed": 3, "h_over_dp": H_OVER_DP,
                                             "sound_speed": C0, "rho0_ratio": 1.0}, **over))
    assert sim.h == pytest.approx(H, rel=1e-14)
    sim.advance(steps)
    sim._refresh_ghosts()
    sim._evaluate_full(initial=True)
    n = sim.n_real
    st = {k: getattr(sim, k)[:n].copy() for k in ("x", "y", "u", "v", "rho", "m")}
    return sim, st


def _brute(sim, st, kernel):
    """Numpy rates from the thesis formulas; returns drho, pressure acceleration, pair arrays."""
    w_fn, dw_fn = KERNELS_NP[kernel]
    x, y, u, v, rho, m = (st[k] for k in ("x", "y", "u", "v", "rho", "m"))
    dx, dy, r = pair_geometry(x, y, 1.0, 1.0)
    near = (r < KERNEL_SUPPORT[kernel] * sim.h) & (r > 0)
    dwdr = np.where(near, dw_fn(r, sim.h), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        gx = np.where(near, dwdr * dx / r, 0.0)  # grad_a W_ab = r_ab/|r_ab| dW/dr (2.4.7)
        gy = np.where(near, dwdr * dy / r, 0.0)
    rho0 = sim.eos.rho0
    c0 = sim.eos.c0
    B = rho0 * c0 ** 2 / 7.0  # (2.5.7)
    P = B * ((rho / rho0) ** 7 - 1.0)  # (2.5.6)
    dvx = u[:, None] - u[None, :]
    dvy = v[:, None] - v[None, :]
    drho = np.sum(m[None, :] * (dvx * gx + dvy * gy), axis=1)  # (2.5.5)
    coef = P[:, None] / rho[:, None] ** 2 + P[None, :] / rho[None, :] ** 2
    apx = -np.sum(m[None, :] * coef * gx, axis=1)  # (2.5.12)
    apy = -np.sum(m[None, :] * coef * gy, axis=1)
    geo = dict(dx=dx, dy=dy, r=r, near=near, gx=gx, gy=gy, dwdr=dwdr, dvx=dvx, dvy=dvy, P=P,
               c=c0 * (rho / rho0) ** 3)
    return drho, apx, apy, geo


def _close(got, ref, terms=None):
    """max |got - ref| < REL max |ref|; when the sums cancel strongly (`terms` = the sum of |terms| per
    particle), rounding is bounded by 1e-13 of the largest term sum instead."""
    scale = np.max(np.abs(ref))
    assert scale > 0
    tol = REL * scale
    if terms is not None:
        tol = max(tol, 1e-13 * np.max(terms))
    err = np.max(np.abs(got - ref))
    assert err < tol, (err, scale)


@pytest.mark.parametrize("kernel", ["wendland_c2", "cubic_spline", "wendland_c4", "wendland_c6", "quintic_spline"])
def test_continuity_and_pressure_gradient_brute_force(kernel):
    sim, st = _state(kernel, "none")
    drho, apx, apy, _ = _brute(sim, st, kernel)
    n = sim.n_real
    _close(sim.drho[:n], drho)
    _close(sim.ax[:n], apx)
    _close(sim.ay[:n], apy)
    assert np.all(sim.avx[:n] == 0.0) and np.all(sim.avy[:n] == 0.0)


@pytest.mark.parametrize("form", ["thesis", "monaghan"])
@pytest.mark.parametrize("n_exp", [4, 2])
def test_anticlumping_term_brute_force(n_exp, form):
    """(2.10.1): f_ab = R_ab (W(r_ab)/W(dp))^n added to the pressure term, its part of the acceleration also in
    (acx, acy). thesis, (2.10.2): R_ab = eps (P_a/rho_a^2 + P_b/rho_b^2). monaghan (Monaghan 2000): the same when
    both pressures are positive, else R_ab = R_a + R_b, R_i = tension |P_i|/rho_i^2 for P_i < 0 (0 for P_i >= 0)."""
    eps, tension = 0.01, 0.2
    sim = solver.build("taylor_green", {"nx": 20, "jitter": 0.4, "shifting": 0.0, "kernel": "cubic_spline",
                                        "viscosity": "none", "anticlump": eps, "anticlump_n": n_exp, "seed": 3,
                                        "anticlump_form": form, "anticlump_tension": tension})
    sim.advance(3)
    sim._refresh_ghosts()
    sim._evaluate_full(initial=True)
    n = sim.n_real
    st = {k: getattr(sim, k)[:n].copy() for k in ("x", "y", "u", "v", "rho", "m")}
    drho, apx, apy, geo = _brute(sim, st, "cubic_spline")
    w = KERNELS_NP["cubic_spline"][0]
    rho, m, P = st["rho"], st["m"], geo["P"]
    pr = P / rho ** 2
    coef = pr[:, None] + pr[None, :]
    R = eps * coef
    if form == "monaghan":
        both = (P[:, None] > 0) & (P[None, :] > 0)
        ri = np.where(P < 0, tension * np.abs(pr), 0.0)
        assert np.any(~both & geo["near"]) and np.any(both & geo["near"])  # both branches
        R = np.where(both, R, ri[:, None] + ri[None, :])
    f = R * (w(geo["r"], sim.h) / w(sim.dp, sim.h)) ** n_exp
    fx = -np.sum(m[None, :] * f * geo["gx"], axis=1)
    fy = -np.sum(m[None, :] * f * geo["gy"], axis=1)
    assert np.max(np.abs(fx)) > 1e-4 * np.max(np.abs(apx))  # the term is not negligible here
    _close(sim.ax[:n], apx + fx)
    _close(sim.ay[:n], apy + fy)
    _close(sim.acx[:n], fx)
    _close(sim.acy[:n], fy)
    _close(sim.drho[:n], drho)


def _viscous_pairs(form, st, geo, param, h, vsig_w):
    """Per pair (a, b): the viscous acceleration of a due to b (x, y) and a bound of its |terms|.

    param is the form's own parameter as the thesis writes the term: alpha of (2.5.14)/(2.5.18), the particle
    viscosity nu_c (mu = rho nu_c) of (2.5.17), nu (mu = rho nu) of (2.5.19); vsig_w the weight of |w| in the
    signal velocity of (2.5.18) (2 as printed, 0 linear)."""
    rho, m = st["rho"], st["m"]
    dx, dy, r, near, gx, gy = (geo[k] for k in ("dx", "dy", "r", "near", "gx", "gy"))
    dvx, dvy, c = geo["dvx"], geo["dvy"], geo["c"]
    vdr = dvx * dx + dvy * dy
    rbar = 0.5 * (rho[:, None] + rho[None, :])
    with np.errstate(invalid="ignore", divide="ignore"):
        if form == "morris":
            # (2.5.19)/(2.5.20) with mu = rho nu: dv_a/dt = sum m_b (mu_a+mu_b)/(rho_a rho_b) (1/r dW/dr) v_ab
            mu = rho * param
            f = np.where(near, m[None, :] * (mu[:, None] + mu[None, :]) / (rho[:, None] * rho[None, :])
                         * geo["dwdr"] / r, 0.0)
            return f * dvx, f * dvy, np.abs(f) * (np.abs(dvx) + np.abs(dvy))
        if form == "monaghan_signal":
            # (2.5.18), v_sig = c_a + c_b + 2 |v_ab . r_ab| / |r_ab| (thesis) or c_a + c_b (linear)
            w = np.where(near, vdr / r, 0.0)
            vsig = c[:, None] + c[None, :] + vsig_w * np.abs(w)
            pi = -param * vsig * w / rbar
        elif form == "monaghan_gingold":  # (2.5.14)
            cbar = 0.5 * (c[:, None] + c[None, :])
            pi = -param * h * cbar / rbar * vdr / (r ** 2 + EPS * h ** 2)
        elif form == "cleary":  # (2.5.17) with mu = rho nu_c
            mu = rho * param
            pi = (-CLEARY_C * mu[:, None] * mu[None, :]
                  / (rho[:, None] * rho[None, :] * (mu[:, None] + mu[None, :]))
                  * vdr / (r ** 2 + EPS * h ** 2))
        pi = np.where(near, pi, 0.0)
    return -m[None, :] * pi * gx, -m[None, :] * pi * gy, m[None, :] * np.abs(pi) * (np.abs(gx) + np.abs(gy))


def _viscous_brute(form, st, geo, param, h, vsig_w):
    """The viscous acceleration (x, y) and the sum of its |terms| per particle."""
    return tuple(np.sum(t, axis=1) for t in _viscous_pairs(form, st, geo, param, h, vsig_w))


def _nu_per_unit_parameter(k_over_r2, kernel):
    """The shear viscosity per unit parameter of a pair term Pi = -K(r) (v_ab . r_ab) / (rho_bar r^2), K the
    parameter's coefficient: expanding v_ab to second order and replacing the sum by the integral over the
    (2D-normalised) kernel, nu = -(1/2) int x^2 y^2 (K/r^2) F dA = -(pi/8) int_0^2h r^5 (K/r^2) F dr,
    F = (1/r) dW/dr. Quadrature of the test's own kernel at the test's h."""
    dw = KERNELS_NP[kernel][1]
    val, _ = quad(lambda r: r ** 5 * k_over_r2(r) * float(dw(r, H)) / r, 0.0, 2.0 * H, points=[H], epsabs=0,
                  epsrel=1e-13, limit=200)
    return -math.pi / 8.0 * val


def _first_moment(kernel):
    """M = int |q| W(q) dA in units of h (the kernel's first radial moment), by quadrature."""
    w = KERNELS_NP[kernel][0]
    val, _ = quad(lambda q: 2.0 * math.pi * q * q * float(w(q, 1.0)), 0.0, 2.0, points=[1.0], epsabs=0,
                  epsrel=1e-13, limit=200)
    return val


def _lattice_ratio_morris(kernel):
    """(2.5.19) on the square lattice of spacing dp = 1/NX: a shear flow u(y) sees nu S2 / I2 instead of nu, with
    S2 = sum_b dp^2 y_b^2 F(r_b) over the lattice and I2 = int y^2 F dA (= -1 for a normalised kernel, by parts)."""
    dw = KERNELS_NP[kernel][1]
    dp = 1.0 / NX
    n = int(math.ceil(2.0 * H / dp)) + 1
    i, j = np.meshgrid(np.arange(-n, n + 1) * dp, np.arange(-n, n + 1) * dp, indexing="ij")
    r = np.hypot(i, j)
    ok = (r > 0) & (r < 2.0 * H)
    s2 = float(np.sum(dp * dp * j[ok] ** 2 * dw(r[ok], H) / r[ok]))
    i2, _ = quad(lambda r: math.pi * r ** 3 * float(dw(r, H)) / r, 0.0, 2.0 * H, points=[H], epsabs=0,
                 epsrel=1e-13)
    assert i2 == pytest.approx(-1.0, rel=1e-10)
    return s2 / i2


def _expected_parameter(form, calibration, kernel="wendland_c2"):
    """The parameter the form must get for the physical nu = NU, from the derivation above (not from the solver):
    monaghan_gingold (2.5.14), K = alpha h c: nu = alpha h c / 8 (S = 8 of (2.5.15));
    monaghan_signal (2.5.18), K = alpha v_sig r with v_sig -> 2c: nu = (3/8) alpha c M h;
    cleary (2.5.17) with mu = rho nu_c, K = C nu_c / 2: nu = C nu_c / 16;
    morris (2.5.19): nu itself, or on the lattice nu / (S2 / I2)."""
    if form == "monaghan_gingold":
        per_alpha = _nu_per_unit_parameter(lambda r: H * C0 / r ** 2, kernel)
        assert per_alpha == pytest.approx(H * C0 / 8.0, rel=1e-10)  # (2.5.15) with S = 8
        return NU / per_alpha
    if form == "monaghan_signal":
        per_alpha = _nu_per_unit_parameter(lambda r: 2.0 * C0 / r, kernel)
        assert per_alpha == pytest.approx(3.0 / 8.0 * C0 * _first_moment(kernel) * H, rel=1e-10)
        return NU / per_alpha
    if form == "cleary":
        per_nu_c = _nu_per_unit_parameter(lambda r: 0.5 * CLEARY_C / r ** 2, kernel)
        assert per_nu_c == pytest.approx(CLEARY_C / 16.0, rel=1e-10)
        return NU / per_nu_c
    if form == "morris":
        return NU if calibration == "continuum" else NU / _lattice_ratio_morris(kernel)
    raise ValueError(form)


@pytest.mark.parametrize("form,over", [
    ("monaghan_signal", {"signal_velocity": "thesis"}), ("monaghan_signal", {"signal_velocity": "linear"}),
    ("monaghan_gingold", {}), ("cleary", {}), ("morris", {}), ("morris", {"viscosity_calibration": "lattice"})],
    ids=lambda v: v if isinstance(v, str) else "-".join(str(t) for t in v.values()) or "default")
def test_viscous_terms_brute_force(form, over):
    """The four viscous terms with the thesis' constants (EPS, C) and the parameter the derivation gives for
    nu = 1/re; the artificial forms with the continuum mapping (viscosity_calibration: continuum), Morris' form
    with both mappings (the lattice one computed here by its own lattice sum)."""
    over = dict({"viscosity_calibration": "continuum", "signal_velocity": "thesis"}, **over)
    sim, st = _state("wendland_c2", form, **over)
    param = _expected_parameter(form, over["viscosity_calibration"])
    if over["viscosity_calibration"] == "lattice":
        assert abs(param / NU - 1.0) > 1e-3  # the calibrated parameter differs from nu
    vsig_w = 2.0 if over["signal_velocity"] == "thesis" else 0.0  # (2.5.18): v_sig = 2 (c + |w|) as printed
    drho, apx, apy, geo = _brute(sim, st, "wendland_c2")
    n = sim.n_real
    vx, vy, _ = _viscous_brute(form, st, geo, param, H, vsig_w)
    _close(sim.drho[:n], drho)
    _close(sim.avx[:n], vx)
    _close(sim.avy[:n], vy)
    _close(sim.ax[:n] - sim.avx[:n], apx)
    _close(sim.ay[:n], apy + vy)


def test_signal_velocity_forms_differ():
    """The |w| part of the thesis' signal velocity is not negligible in the brute-force case above."""
    res = {}
    for sv in ("thesis", "linear"):
        sim, st = _state("wendland_c2", "monaghan_signal", signal_velocity=sv)
        res[sv] = sim.avx[:sim.n_real].copy()
    assert np.max(np.abs(res["thesis"] - res["linear"])) > 1e-3 * np.max(np.abs(res["linear"]))


@pytest.mark.parametrize("kernel", ["wendland_c2", "cubic_spline"])
def test_shifting_gradients_brute_force(kernel):
    """grad C_a = sum_b (m_b/rho_b) grad_a W_ab and the first-order gradients sum_b (m_b/rho_b) (f_b - f_a)
    grad_a W_ab of u, v and rho (sim.grad rows: C, u, v, rho, x then y each)."""
    sim, st = _state(kernel, "morris", shifting=1.0)
    assert sim.shift_A > 0 and sim.grad.shape[0] == 8
    _, _, _, geo = _brute(sim, st, kernel)
    n = sim.n_real
    vol = st["m"] / st["rho"]
    for row, f in enumerate((None, "u", "v", "rho")):
        df = 1.0 if f is None else st[f][None, :] - st[f][:, None]
        for c, g in enumerate(("gx", "gy")):
            t = vol[None, :] * df * geo[g]
            _close(sim.grad[2 * row + c, :n], t.sum(1), np.abs(t).sum(1))


def test_rates_vanish_for_uniform_lattice_at_rest():
    """A uniform periodic lattice at the reference density and at rest is an exact equilibrium."""
    sim = solver.build("taylor_green", {"nx": 16, "viscosity": "monaghan_signal"})
    n = sim.n_real
    sim.u[:n] = 0.0
    sim.v[:n] = 0.0
    sim.rho[:n] = sim.rho_fluid
    sim._refresh_ghosts()
    sim._evaluate_full(initial=True)
    assert np.max(np.abs(sim.drho[:n])) == 0.0
    assert np.max(np.abs(sim.ax[:n])) == 0.0  # P = 0 everywhere at rho = rho0
    # with a background pressure the forces still cancel by symmetry (to rounding)
    sim = solver.build("taylor_green", {"nx": 16, "rho0_ratio": 0.9, "viscosity": "none"})
    sim.u[:n] = 0.0
    sim.v[:n] = 0.0
    sim.rho[:n] = sim.rho_fluid
    sim._refresh_ghosts()
    sim._evaluate_full(initial=True)
    p = float(sim.eos.pressure(sim.rho_fluid))
    assert p > 0
    assert np.max(np.abs(sim.ax[:n])) < 1e-10 * p / (sim.rho_fluid * sim.h)


# the default cap and Morris et al. (1997)'s 1.5: both always run (a renamed key fails the build, not the coverage)
@pytest.mark.parametrize("extra", [{}, {"wall_beta_max": 1.5}],
                         ids=lambda e: "-".join(f"{k}={v}" for k, v in e.items()) or "default")
@pytest.mark.parametrize("scene,form", [("poiseuille", "morris"), ("poiseuille", "monaghan_signal"),
                                        ("couette", "morris")])
def test_channel_rates_with_first_order_walls_brute_force(scene, form, extra):
    """Channels (periodic in x, wall particles below y = 0 and above y = L; couette: the upper wall is a
    belt sliding at wall_speed, its particles fixed in place).

    Fluid particles: continuity and pressure see the wall velocity itself (Section 2.6); in the viscous term
    the wall velocity is extrapolated antisymmetrically across the wall plane (Morris et al. 1997):
    v_ab -> beta (v_a - v_wall), beta = min(beta_max, 1 + d_b/d_a), d the distances to the plane.
    Wall particles: their density rate sums over fluid neighbours only, with their own velocity of motion
    (zero: belt particles do not move)."""
    sim = solver.build(scene, dict({"ny": 10, "viscosity": form, "kernel": "wendland_c2"}, **extra))
    beta_max = float(extra["wall_beta_max"] if extra else sim.params["wall_beta_max"])
    sim.advance(5)
    sim._refresh_ghosts()
    sim._evaluate_full(initial=True)
    n = sim.n_real
    st = {k: getattr(sim, k)[:n].copy() for k in ("x", "y", "u", "v", "rho", "m")}
    kind = sim.kind[:n]
    fl, wl = kind == 0, kind == 1
    lx, L = sim.xhi - sim.xlo, sim.yhi - sim.ylo
    top = wl & (st["y"] > L)
    speed = float(sim.params.get("wall_speed", 0.0)) if scene == "couette" else 0.0
    assert np.all(st["u"][wl & ~top] == 0) and np.all(st["u"][top] == speed)
    assert np.any(st["u"][fl] > 0)
    w_fn, dw_fn = KERNELS_NP["wendland_c2"]
    x, y, u, v, rho, m = (st[k] for k in ("x", "y", "u", "v", "rho", "m"))
    dx, dy, r = pair_geometry(x, y, lx, None)
    near = (r < 2.0 * sim.h) & (r > 0)
    near_w = near & ~(wl[:, None] & wl[None, :])  # no wall-wall pairs
    with np.errstate(invalid="ignore", divide="ignore"):
        dwdr = np.where(near, dw_fn(r, sim.h), 0.0)
        gx = np.where(near, dwdr * dx / r, 0.0)
        gy = np.where(near, dwdr * dy / r, 0.0)
    e = sim.eos
    P = e.B * ((rho / e.rho0) ** 7 - 1.0)
    dvx = u[:, None] - u[None, :]
    dvy = v[:, None] - v[None, :]
    gabs = np.abs(gx) + np.abs(gy)
    u_own = np.where(top, 0.0, u)  # a belt particle's own continuity: it does not move
    cvx = np.where(wl[:, None], u_own[:, None] - u[None, :], dvx)
    dterm = np.where(near_w, m[None, :] * (cvx * gx + dvy * gy), 0.0)
    dabs = np.where(near_w, m[None, :] * (np.abs(cvx) + np.abs(dvy)) * gabs, 0.0)
    _close(sim.drho[:n][fl], dterm.sum(1)[fl], dabs.sum(1)[fl])
    _close(sim.drho[:n][wl], dterm.sum(1)[wl], dabs.sum(1)[wl])
    coef = P[:, None] / rho[:, None] ** 2 + P[None, :] / rho[None, :] ** 2
    apx = -np.sum(m[None, :] * coef * gx, axis=1)
    apy = -np.sum(m[None, :] * coef * gy, axis=1)
    # (the pressure part is recovered as ax - avx, so its rounding also scales with |avx|)
    pterms = np.sum(m[None, :] * np.abs(coef) * gabs, axis=1) + 10.0 * (np.abs(sim.avx[:n]) + np.abs(sim.avy[:n]))
    _close((sim.ax[:n] - sim.avx[:n])[fl], apx[fl], pterms[fl])
    _close((sim.ay[:n] - sim.avy[:n])[fl], apy[fl], pterms[fl])
    # distance of a fluid particle from the plane of the wall particle it meets, and of that wall particle
    d_wall = np.where(y < 0, -y, y - L)  # depth of a wall particle behind its own plane
    da = np.where(y[None, :] < 0, y[:, None], L - y[:, None])
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.minimum(beta_max, 1.0 + d_wall[None, :] / da)
    beta = np.ones((n, n))
    pair_fw = fl[:, None] & wl[None, :]
    beta[pair_fw] = b[pair_fw]
    assert np.any(pair_fw & near & (beta > 1.0))
    assert np.any(pair_fw & near & (beta == beta_max))  # the cap is exercised
    geo = dict(dx=dx, dy=dy, r=r, near=near, gx=gx, gy=gy, dwdr=dwdr, dvx=beta * dvx, dvy=beta * dvy, P=P,
               c=e.c0 * (rho / e.rho0) ** 3)
    # the form's parameter is the solver's here: its mapping from nu is checked by test_viscous_terms_brute_force,
    # this test checks the wall extrapolation, the wall rows and the wall power
    vargs = (sim.visc_a, sim.h, 2.0 if sim.params["signal_velocity"] == "thesis" else 0.0)
    pvx, pvy, pvt = _viscous_pairs(form, st, geo, *vargs)
    vx, vy, vterms = pvx.sum(1), pvy.sum(1), pvt.sum(1)
    _close(sim.avx[:n][fl], vx[fl], vterms[fl])
    assert np.max(np.abs(sim.avy[:n][fl] - vy[fl])) < 1e-13 * np.max(vterms[fl])
    # the extrapolation matters: without it (beta = 1) the wall-adjacent viscous force is clearly different
    geo0 = dict(geo, dvx=dvx, dvy=dvy)
    vx0, _, _ = _viscous_brute(form, st, geo0, *vargs)
    assert np.max(np.abs(vx0[fl] - vx[fl])) > 0.05 * np.max(np.abs(vx[fl]))
    # a sliding belt feeds power into the fluid (per fluid particle f, from its wall neighbours w):
    # pressure -m_f m_w (P_f/rho_f^2 v_w + P_w/rho_w^2 v^m_w) . grad_f W (v^m_w = 0: the belt particles stay put),
    # viscous m_f a^visc_fw . v_w
    assert sim.wallpow == (scene == "couette")
    if sim.wallpow:
        fw = (fl[:, None] & wl[None, :]) & near
        pr = P / rho ** 2
        um = np.where(top, 0.0, u)
        t = -m[:, None] * m[None, :] * (pr[:, None] * (u[None, :] * gx + v[None, :] * gy)
                                        + pr[None, :] * (um[None, :] * gx + v[None, :] * gy))
        t = np.where(fw, t, 0.0)
        _close(sim.wpp[:n][fl], t.sum(1)[fl], np.abs(t).sum(1)[fl])
        t = np.where(fw, m[:, None] * (pvx * u[None, :] + pvy * v[None, :]), 0.0)
        _close(sim.wpv[:n][fl], t.sum(1)[fl], (m[:, None] * pvt * np.abs(u[None, :])).sum(1)[fl])
        assert np.all(sim.wpp[:n][wl] == 0) and np.all(sim.wpv[:n][wl] == 0)
