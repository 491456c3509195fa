"""The half-pair (symmetric) rate loops over the Verlet list against the gather-form reference loops over the
cell list (tests/solver/sph_helpers.py): the same sums to rounding -- drho, the total, viscous and anti-clumping
accelerations, the wall power of moving walls and lids, and the eight shifting gradients -- for disordered
periodic cases, walled cases with first-order wall extrapolation, a sliding lid and translating / rotating walls,
every viscosity code (the signal form with both signal velocities), both anti-clumping forms, shifting, and the
summation density with and without Shepard (and fluid rows only); the half list against brute force; and results
that do not depend on the thread count.

These are EQUIVALENCE tests: the reference is the solver before the half-pair form (sph_helpers.py), called with
the solver's own kernel functions, softening (solver.viscosity.SOFTENING) and viscosity parameter. They prove that
the refactoring equals the old loops, not that either is the thesis' physics: a wrong constant shared by both
would pass here. The physics oracle is test_solver_rates.py (thesis formulas, independent kernels, the thesis'
constants and the derived nu -> parameter mapping)."""
import numba
import numpy as np
import pytest

import solver
from solver import density_rates, rates
from solver.eos import eos_fields
from solver.kernels import KERNEL_CODES, KERNEL_SUPPORT, kernel_dwdr, kernel_value
from neighbour_oracles import brute_force_pairs
from solver.scenes import SCENES
from solver.scenes.base import FLUID, WALL, SceneSetup, WallMotion, lattice
from solver.scenes.params import resolve
from solver.simulation import Simulation
from solver.viscosity import SOFTENING

from sph_helpers import gather_density_rate, gather_density_sum, gather_full_rates

REL = 1e-12
FORMS = ["none", "monaghan_signal", "monaghan_gingold", "cleary", "morris"]
BASE = ("drho", "ax", "ay", "avx", "avy")
AC = ("acx", "acy")  # written with anti-clumping on
WP = ("wpp", "wpv")  # written when a wall moves or slides
GRAD = ("gCx", "gCy", "gux", "guy", "gvx", "gvy", "grhox", "grhoy")  # the rows of grad, written with shifting


def _compared(sim):
    """The outputs full_rates writes for this simulation."""
    return BASE + (AC if sim.anticlump else ()) + (WP if sim.wallpow else ()) + (GRAD if sim.shift_A > 0 else ())


def _prepare(sim, steps):
    sim.advance(steps)
    # a few steps in, so the list in use was built some steps earlier (reused) or at the last step
    sim._refresh_ghosts()
    e = sim.eos
    eos_fields(sim.n_real + sim.n_ghost, sim.rho, e.rho0, e.B, e.c0, sim.pr2, sim.cs, sim.p)
    return sim


def _sim(scene, over, steps=6):
    return _prepare(solver.build(scene, over), steps)


def _moving_walls_sim(viscosity, steps=6, n=16):
    """Fluid at rest in [0,1]^2 inside 4 layers of walls split into two groups, one translating and one rotating
    (kind 1 walls whose particles move: the velocity of motion is the velocity they carry)."""
    dp = 1.0 / n
    xa, ya = lattice(n + 8, n + 8, dp, -4 * dp, -4 * dp)
    inside = (xa > 0) & (xa < 1) & (ya > 0) & (ya < 1)
    group = np.where(inside, -1, np.where(xa < 0.5, 0, 1)).astype(np.int16)
    kind = np.where(inside, FLUID, WALL).astype(np.int8)
    motions = [WallMotion("translate", velocity=(0.3, -0.2)), WallMotion("rotate", centre=(0.5, 0.5), omega=0.8)]
    setup = SceneSetup(x=xa, y=ya, u=np.zeros(xa.size), v=np.zeros(xa.size), rho=np.ones(xa.size),
                       m=np.full(xa.size, dp * dp), kind=kind, group=group, wall_motions=motions,
                       dp=dp, rho_fluid=1.0, velocity_scale=1.0, nu=0.01, domain=(0.0, 1.0, 0.0, 1.0),
                       periodic=(False, False))
    params = resolve("lid_driven_cavity", SCENES["lid_driven_cavity"].params,
                     {"nx": n, "t_end": 1.0, "viscosity": viscosity, "dt": 1e-3})
    return _prepare(Simulation(setup, params), steps)


def _reference_full(sim):
    n, c = sim.n_real, sim.cells
    out = {k: np.zeros(n) for k in BASE + AC + WP}
    grad = np.zeros((8, n))
    pairs = gather_full_rates(
        n, sim.x, sim.y, sim.u, sim.v, sim.rho, sim.m, sim.pr2, sim.cs, c.cell_of, c.cell_start, c.cell_order,
        c.ncx, c.ncy, sim.h, sim.kcode, sim.q0, sim.vcode, sim.visc_a, SOFTENING, sim.vsig_w, sim.ac_eps, sim.ac_n,
        sim.ac_winv, sim.ac_form, sim.ac_tension, sim.n_boundary > 0, sim.kind_all, sim.bplane, sim.plane_nx,
        sim.plane_ny, sim.plane_c, sim.params["wall_beta_max"], *(out[k] for k in BASE + AC + WP), grad)
    out.update(zip(GRAD, grad))
    return out, pairs


def _new_full(sim):
    """full_rates called as Simulation._evaluate_full calls it, on NaN-filled outputs."""
    n, nl = sim.n_real, sim.nlist
    shift = sim.shift_A > 0
    out = {k: np.full(n, np.nan) for k in BASE + AC + WP}
    grad = np.full((8, n), np.nan) if shift else np.zeros((8, 1))
    pairs = rates.full_rates(
        n, sim.x, sim.y, sim.u, sim.v, sim.rho, sim.m, sim.pr2, sim.cs, *nl.pairs(), *nl.chunks(),
        nl.acc(rates.full_rates_fields(shift, sim.anticlump)), sim.h, sim.kcode, sim.q0, sim.vcode, sim.visc_a,
        SOFTENING, sim.vsig_w, sim.ac_eps, sim.ac_n, sim.ac_winv, sim.ac_form, sim.ac_tension, shift,
        sim.n_boundary > 0, sim.kind_all, sim.bplane, sim.plane_nx, sim.plane_ny, sim.plane_c,
        sim.params["wall_beta_max"], sim.wallpow, *(out[k] for k in BASE + AC + WP), grad)
    if shift:
        out.update(zip(GRAD, grad))
    return out, pairs


def _term_sums(sim):
    """Per owned particle, bounds of the sums of |pair terms| of each output (numpy over the list pairs): the
    rounding of a sum whose terms cancel scales with these, not with the result."""
    n, nl, h = sim.n_real, sim.nlist, sim.h
    a = np.repeat(np.arange(n), np.diff(nl.nbr_start[:n + 1]))
    b = nl.nbr_index[:nl.nbr_start[n]].astype(np.int64)
    dx, dy = sim.x[a] - sim.x[b], sim.y[a] - sim.y[b]
    r = np.hypot(dx, dy)
    name = {v: k for k, v in KERNEL_CODES.items()}[sim.kcode]
    keep = r < KERNEL_SUPPORT[name] * h
    a, b, r = a[keep], b[keep], r[keep]
    G = np.abs(kernel_dwdr(name, r, h, sim.q0))
    m, rho, cs, u, v = sim.m, sim.rho, sim.cs, sim.u, sim.v
    vab = np.hypot(u[a], v[a]) + np.hypot(u[b], v[b])
    bm = max(1.0, float(sim.params["wall_beta_max"]))
    rbar = 0.5 * (rho[a] + rho[b])
    pab = np.abs(sim.pr2[a]) + np.abs(sim.pr2[b])
    with np.errstate(divide="ignore", invalid="ignore"):
        if sim.vcode == rates.VISC_MORRIS:
            visc = np.where(r > 0, sim.visc_a * (rho[a] + rho[b]) / (rho[a] * rho[b]) * G / r * vab, 0.0)
        else:
            pi = {rates.VISC_NONE: 0.0 * vab,
                  rates.VISC_MONAGHAN_SIGNAL: sim.visc_a * (cs[a] + cs[b] + sim.vsig_w * bm * vab) * vab / rbar,
                  rates.VISC_MONAGHAN_GINGOLD: sim.visc_a * h * 0.5 * (cs[a] + cs[b]) * vab * r
                  / (rbar * (r * r + SOFTENING * h * h)),
                  rates.VISC_CLEARY: sim.visc_a * vab * r / ((rho[a] + rho[b]) * (r * r + SOFTENING * h * h))}
            visc = pi[sim.vcode] * G
    ac = np.zeros_like(r)
    if sim.anticlump:
        wr = np.array([kernel_value(sim.kcode, qq, sim.q0) for qq in r / h]) * sim.ac_winv
        ac = max(sim.ac_eps, sim.ac_tension) * pab * wr ** sim.ac_n * G
    # wall power: fluid-wall pairs only (m_a m_b terms: the own mass is multiplied in below)
    ka, kb = sim.kind_all[a], sim.kind_all[b]
    fw = (ka == 0) != (kb == 0)
    gc = G / rho[a] + G / rho[b]  # m_b/rho_b G for a and m_a/rho_a G for b
    terms = {"drho": vab * G, "p": pab * G + ac, "ac": ac, "v": bm * visc,
             "wpp": np.where(fw, 3.0 * pab * vab * G, 0.0), "wpv": np.where(fw, bm * visc * vab, 0.0),
             "gC": gc, "gu": gc * np.abs(u[b] - u[a]), "gv": gc * np.abs(v[b] - v[a]),
             "grho": gc * np.abs(rho[b] - rho[a])}
    own = b < n
    out = {}
    for k, t in terms.items():
        s = np.zeros(n)
        np.add.at(s, a, m[b] * t)
        np.add.at(s, b[own], (m[a] * t)[own])
        out[k] = s
    res = {"drho": out["drho"], "ax": out["p"] + out["v"], "ay": out["p"] + out["v"], "avx": out["v"],
           "avy": out["v"], "acx": out["ac"], "acy": out["ac"], "wpp": m[:n] * out["wpp"],
           "wpv": m[:n] * out["wpv"]}
    for f in ("C", "u", "v", "rho"):
        res[f"g{f}x"] = res[f"g{f}y"] = out[f"g{f}"]
    return res


def _agree(got, ref, what, terms=None):
    """|got - ref| <= REL max|ref|, or, where the sums cancel, 1e-13 of the particle's sum of |terms|."""
    scale = np.max(np.abs(ref))
    err = np.abs(got - ref)
    assert np.all(np.isfinite(got)), what
    tol = REL * scale
    if terms is not None:
        tol = np.maximum(tol, 1e-13 * terms)
    assert np.all(err <= tol), (what, np.max(err), scale)


def _compare_full(sim):
    ref, p_ref = _reference_full(sim)
    got, p_got = _new_full(sim)
    assert p_got == p_ref
    terms = _term_sums(sim)
    keys = _compared(sim)
    for k in keys:
        _agree(got[k], ref[k], k, terms[k])
    # the Simulation's own call (its argument order) gives the same
    n = sim.n_real
    p_wall, v_wall = sim._evaluate_full(initial=True)
    own = {k: getattr(sim, k)[:n] for k in BASE + AC + WP}
    own.update(zip(GRAD, sim.grad[:, :n]))
    for k in keys:
        assert np.array_equal(own[k], got[k]), k
    fluid = sim.kind[:n] == FLUID
    if sim.wallpow:  # per fluid particle; its sums are the step's wall powers
        assert np.all(ref["wpp"][~fluid] == 0) and np.all(ref["wpv"][~fluid] == 0)
        assert abs(p_wall - np.sum(ref["wpp"][fluid])) <= 1e-13 * np.sum(terms["wpp"])
        assert abs(v_wall - np.sum(ref["wpv"][fluid])) <= 1e-13 * np.sum(terms["wpv"])
    else:
        assert p_wall == 0.0 and v_wall == 0.0
    return ref


def _compare_density(sim):
    n, c, nl = sim.n_real, sim.cells, sim.nlist
    ref = np.zeros(n)
    gather_density_rate(n, sim.x, sim.y, sim.u, sim.v, sim.m, sim.kind_all, c.cell_of, c.cell_start, c.cell_order,
                        c.ncx, c.ncy, sim.h, sim.kcode, sim.q0, ref)
    got = np.full(n, np.nan)
    density_rates.density_rate(n, sim.x, sim.y, sim.u, sim.v, sim.m, sim.n_boundary > 0, sim.kind_all, *nl.pairs(),
                               *nl.chunks(), nl.acc(1), sim.h, sim.kcode, sim.q0, got)
    _agree(got, ref, "density rate", _term_sums(sim)["drho"])
    walls = sim.kind[:n] != 0
    for shepard in (False, True):
        for fluid_only in (False, True):
            r_ref = sim.rho.copy()
            gather_density_sum(n, sim.x, sim.y, sim.m, c.cell_of, c.cell_start, c.cell_order, c.ncx, c.ncy, sim.h,
                               sim.kcode, sim.q0, shepard, fluid_only, sim.kind, r_ref)
            r_got = sim.rho.copy()
            density_rates.density_sum(n, sim.x, sim.y, sim.m, *nl.pairs(), *nl.chunks(), nl.acc(2), sim.h,
                                      sim.kcode, sim.q0, shepard, fluid_only, sim.kind, r_got)
            what = f"density sum shepard={shepard} fluid_only={fluid_only}"
            _agree(r_got[:n], r_ref[:n], what)
            assert np.array_equal(r_got[n:], sim.rho[n:]), what  # ghosts untouched
            # relative, not only against the maximum
            assert np.max(np.abs(r_got[:n] / r_ref[:n] - 1.0)) < 1e-13, what
            if fluid_only:
                assert np.array_equal(r_got[:n][walls], sim.rho[:n][walls]), what  # wall rows left alone
            elif np.any(walls) and not shepard:  # (their sums are truncated at the outer layers)
                assert not np.array_equal(r_got[:n][walls], sim.rho[:n][walls]), what


PERIODIC_FORMS = [(f, "thesis") for f in FORMS] + [("monaghan_signal", "linear")]


@pytest.mark.parametrize("form,signal", PERIODIC_FORMS)
def test_periodic_disordered_every_viscosity(form, signal):
    sim = _sim("taylor_green", {"nx": 24, "jitter": 0.5, "viscosity": form, "re": 50, "seed": 5,
                                "kernel": "wendland_c2", "shifting": 0.0, "signal_velocity": signal})
    assert sim.vsig_w == (2.0 if signal == "thesis" else 0.0)
    assert not (sim.anticlump or sim.wallpow or sim.shift_A > 0)
    ref = _compare_full(sim)
    if form != "none":
        assert np.max(np.abs(ref["avx"])) > 0
    _compare_density(sim)


@pytest.mark.parametrize("ac_form", ["thesis", "monaghan"])
@pytest.mark.parametrize("kernel", ["cubic_spline", "generalised_cubic"])
def test_periodic_anticlumping_and_shifting(kernel, ac_form):
    sim = _sim("taylor_green", {"nx": 20, "jitter": 0.5, "viscosity": "morris", "kernel": kernel, "q0": 0.8,
                                "anticlump": 0.01, "anticlump_form": ac_form, "anticlump_tension": 0.2,
                                "shifting": 1.0, "seed": 2})
    assert sim.anticlump and sim.shift_A > 0 and sim.grad.shape == (8, sim.cap)
    assert sim.ac_form == (1 if ac_form == "monaghan" else 0)
    nt = sim.n_real + sim.n_ghost
    assert np.any(sim.pr2[:nt] < 0) and np.any(sim.pr2[:nt] > 0)  # both branches of the Monaghan form
    ref = _compare_full(sim)
    for k in AC + GRAD:
        assert np.max(np.abs(ref[k])) > 0, k
    _compare_density(sim)


WALLED = [("lid_driven_cavity", {"nx": 16, "re": 100}), ("couette", {"ny": 10, "wall_speed": 1.25e-5}),
          ("poiseuille", {"ny": 10, "wall_beta_max": 1.5})]


# every form on every walled scene, except an inviscid Poiseuille channel (a body force with nothing to
# balance it: not a physical case, and it blows up at once); the signal form also with the linear signal velocity
@pytest.mark.parametrize("scene,over,form,signal",
                         [(s, o, f, "thesis") for s, o in WALLED for f in FORMS
                          if not (s == "poiseuille" and f == "none")]
                         + [(s, o, "monaghan_signal", "linear") for s, o in WALLED[:2]])
def test_walls_first_order_every_viscosity(scene, over, form, signal):
    sim = _sim(scene, dict(over, viscosity=form, wall_order=1, signal_velocity=signal), steps=8)
    assert sim.n_boundary > 0
    if scene != "poiseuille":
        assert np.any(sim.kind_all[:sim.n_real] == 2)  # a sliding wall (a lid or a belt): the wall power is on
        assert sim.wallpow
    else:
        assert not sim.wallpow
    assert np.any(sim.bplane[:sim.n_real] >= 0)  # planes for the extrapolation
    ref = _compare_full(sim)
    if scene == "lid_driven_cavity" and form != "none":  # (inviscid, the fluid does not feel the lid)
        assert np.max(np.abs(ref["wpp"])) > 0 and np.max(np.abs(ref["wpv"])) > 0
    _compare_density(sim)


@pytest.mark.parametrize("ac_form", ["thesis", "monaghan"])
def test_walls_zeroth_order_with_anticlumping(ac_form):
    sim = _sim("lid_driven_cavity", {"nx": 16, "viscosity": "monaghan_signal", "wall_order": 0, "anticlump": 0.01,
                                     "anticlump_form": ac_form, "kernel": "cubic_spline"})
    assert not np.any(sim.bplane[:sim.n_real + sim.n_ghost] >= 0)
    assert sim.anticlump and sim.wallpow
    ref = _compare_full(sim)
    assert np.max(np.abs(ref["acx"])) > 0 and np.max(np.abs(ref["wpv"])) > 0
    _compare_density(sim)


def test_moving_lid_with_shifting_and_anticlumping():
    """Every output at once: a sliding lid (wall power), Monaghan anti-clumping and the shifting gradients."""
    sim = _sim("lid_driven_cavity", {"nx": 16, "viscosity": "morris", "anticlump": 0.01, "anticlump_form": "monaghan",
                                     "shifting": 1.0})
    assert sim.anticlump and sim.wallpow and sim.shift_A > 0
    ref = _compare_full(sim)
    for k in AC + WP + GRAD:
        assert np.max(np.abs(ref[k])) > 0, k
    _compare_density(sim)


@pytest.mark.parametrize("form", ["monaghan_signal", "morris"])
def test_translating_and_rotating_walls(form):
    """Walls whose particles move (kind 1): continuity, pressure and the wall power see their velocity."""
    sim = _moving_walls_sim(form)
    assert sim.wallpow and not np.any(sim.kind_all[:sim.n_real + sim.n_ghost] == 2)
    assert np.any(sim.u[:sim.n_real][sim.kind[:sim.n_real] != 0] != 0)
    ref = _compare_full(sim)
    assert np.max(np.abs(ref["wpp"])) > 0 and np.max(np.abs(ref["wpv"])) > 0
    _compare_density(sim)


@pytest.mark.parametrize("scene,over", [("taylor_green", {"nx": 20, "jitter": 0.6}), ("lid_driven_cavity", {"nx": 12})])
def test_half_list_is_every_pair_once(scene, over):
    """The half list holds each pair (a, b), b > a owned or ghost, closer than 2h (1 + skin), exactly once."""
    sim = _sim(scene, over, steps=0)
    n, nl = sim.n_real, sim.nlist
    got = set()
    for a in range(n):
        for b in nl.nbr_index[nl.nbr_start[a]:nl.nbr_start[a + 1]]:
            assert b > a
            got.add((a, int(b)))
    assert len(got) == int(nl.nbr_start[n])
    bf = {(a, b) for a, b in brute_force_pairs(sim.x, sim.y, n, n + sim.n_ghost, nl.radius) if b > a}
    assert got == bf
    # chunk windows cover every owned partner
    lo, top, off, first = nl.chunks()
    for c in range(len(lo) - 1):
        s, e = nl.nbr_start[lo[c]], nl.nbr_start[lo[c + 1]]
        part = nl.nbr_index[s:e]
        part = part[part < n]
        assert part.size == 0 or part.max() < top[c]
        assert first[c] == min(c2 for c2 in range(c + 1) if top[c2] > lo[c])


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")
def test_results_do_not_depend_on_the_thread_count():
    sim = _sim("lid_driven_cavity", {"nx": 30, "viscosity": "monaghan_signal", "anticlump": 0.01,
                                     "anticlump_form": "monaghan", "shifting": 1.0}, steps=3)
    assert sim.anticlump and sim.wallpow and sim.shift_A > 0
    old = numba.get_num_threads()
    res = []
    try:
        for t in (1, 2):
            numba.set_num_threads(t)
            got, _ = _new_full(sim)
            r = sim.rho.copy()
            nl = sim.nlist
            density_rates.density_sum(sim.n_real, sim.x, sim.y, sim.m, *nl.pairs(), *nl.chunks(), nl.acc(2),
                                      sim.h, sim.kcode, sim.q0, True, False, sim.kind, r)
            res.append((got, r))
    finally:
        numba.set_num_threads(old)
    for k in _compared(sim):
        assert np.array_equal(res[0][0][k], res[1][0][k]), k
    assert np.array_equal(res[0][1], res[1][1])


def test_list_reused_between_rebuilds():
    """Steps rebuild only when some particle moved more than half the skin; otherwise the list is reused."""
    sim = solver.build("taylor_green", {"nx": 24, "jitter": 0.3})
    calls = {"n": 0}
    orig = sim._rebuild

    def counting():
        calls["n"] += 1
        orig()

    sim._rebuild = counting
    sim.advance(30)
    assert 0 < calls["n"] < 30

