"""The half-pair (symmetric) rate loops over the Verlet list against the gather-form reference loops over the
cell list (tests/solver/sph_helpers.py): the same sums to rounding, for a disordered periodic case, walled
cases with first-order wall extrapolation and a sliding lid, every viscosity code, anti-clumping, shifting,
and the summation density with and without Shepard; the half list against brute force; and results that do
not depend on the thread count."""
import numba
import numpy as np
import pytest

import solver
from solver import rates
from solver.eos import eos_fields
from solver.kernels import KERNEL_CODES, kernel_dwdr
from solver.neighbours import brute_force_pairs
from solver.viscosity import SOFTENING

from sph_helpers import gather_density_rate, gather_density_sum, gather_full_rates

REL = 1e-12
FORMS = ["none", "monaghan_signal", "monaghan_gingold", "cleary", "morris"]
OUT = ("drho", "ax", "ay", "avx", "avy", "gcx", "gcy")


def _sim(scene, over, steps=6):
    sim = solver.build(scene, over)
    sim.advance(steps)
    # a few steps in, so the list in use was built some steps earlier (reused) or at the last step
    sim._refresh_ghosts()
    e = sim.eos
    eos_fields(sim.n_real + sim.n_ghost, sim.rho, e.rho0, e.B, e.c0, sim.pr2, sim.cs, sim.p)
    return sim


def _reference_full(sim):
    n, c = sim.n_real, sim.cells
    out = {k: np.zeros(n) for k in OUT}
    pairs = gather_full_rates(
        n, sim.x, sim.y, sim.u, sim.v, sim.rho, sim.m, sim.pr2, sim.cs, c.cell_of, c.cell_start, c.cell_order,
        c.ncx, c.ncy, sim.h, sim.kcode, sim.q0, sim.vcode, sim.visc_a, SOFTENING, sim.nu, sim.ac_eps, sim.ac_n,
        sim.ac_winv, sim.shift_coef > 0, sim.n_boundary > 0, sim.kind_all, sim.bplane, sim.plane_nx, sim.plane_ny,
        sim.plane_c, sim.params["wall_beta_max"], *(out[k] for k in OUT))
    return out, pairs


def _new_full(sim):
    n, nl = sim.n_real, sim.nlist
    out = {k: np.full(n, np.nan) for k in OUT}
    if not sim.shift_coef > 0:
        out["gcx"][:] = out["gcy"][:] = 0.0
    pairs = rates.full_rates(
        n, sim.x, sim.y, sim.u, sim.v, sim.rho, sim.m, sim.pr2, sim.cs, nl.nbr_start, nl.nbr_index, *nl.chunks(),
        nl.acc(8), sim.h, sim.kcode, sim.q0, sim.vcode, sim.visc_a, SOFTENING, sim.nu, sim.ac_eps, sim.ac_n,
        sim.ac_winv, sim.shift_coef > 0, sim.n_boundary > 0, sim.kind_all, sim.bplane, sim.plane_nx, sim.plane_ny,
        sim.plane_c, sim.params["wall_beta_max"], *(out[k] for k in OUT))
    return out, pairs


def _term_sums(sim):
    """Per owned particle, bounds of the sums of |pair terms| of each output (numpy over the list pairs): the
    rounding of a sum whose terms cancel scales with these, not with the result."""
    n, nl, h = sim.n_real, sim.nlist, sim.h
    a = np.repeat(np.arange(n), np.diff(nl.nbr_start[:n + 1]))
    b = nl.nbr_index[:nl.nbr_start[n]].astype(np.int64)
    dx, dy = sim.x[a] - sim.x[b], sim.y[a] - sim.y[b]
    r = np.hypot(dx, dy)
    keep = r < 2.0 * h
    a, b, r = a[keep], b[keep], r[keep]
    name = {v: k for k, v in KERNEL_CODES.items()}[sim.kcode]
    G = np.abs(kernel_dwdr(name, r, h, sim.q0))
    m, rho, cs = sim.m, sim.rho, sim.cs
    vab = np.hypot(sim.u[a], sim.v[a]) + np.hypot(sim.u[b], sim.v[b])
    bm = max(1.0, float(sim.params["wall_beta_max"]))
    rbar = 0.5 * (rho[a] + rho[b])
    with np.errstate(divide="ignore", invalid="ignore"):
        if sim.vcode == rates.VISC_MORRIS:
            visc = np.where(r > 0, sim.nu * (rho[a] + rho[b]) / (rho[a] * rho[b]) * G / r * vab, 0.0)
        else:
            pi = {rates.VISC_NONE: 0.0 * vab,
                  rates.VISC_MONAGHAN_SIGNAL: sim.visc_a * (cs[a] + cs[b] + 2 * bm * vab) * vab / rbar,
                  rates.VISC_MONAGHAN_GINGOLD: sim.visc_a * h * 0.5 * (cs[a] + cs[b]) * vab * r
                  / (rbar * (r * r + SOFTENING * h * h)),
                  rates.VISC_CLEARY: sim.visc_a * vab * r / ((rho[a] + rho[b]) * (r * r + SOFTENING * h * h))}
            visc = pi[sim.vcode] * G
    terms = {"drho": vab * G, "p": (np.abs(sim.pr2[a]) + np.abs(sim.pr2[b])) * G * (1.0 + sim.ac_eps),
             "v": bm * visc, "gc": G / rho[np.r_[a]] + G / rho[b]}
    own = b < n
    out = {}
    for k, t in terms.items():
        s = np.zeros(n)
        np.add.at(s, a, m[b] * t)
        np.add.at(s, b[own], (m[a] * t)[own])
        out[k] = s
    return {"drho": out["drho"], "ax": out["p"] + out["v"], "ay": out["p"] + out["v"], "avx": out["v"],
            "avy": out["v"], "gcx": out["gc"], "gcy": out["gc"]}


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
    for k in OUT:
        _agree(got[k], ref[k], k, terms[k])
    return ref


def _compare_density(sim):
    n, c, nl = sim.n_real, sim.cells, sim.nlist
    ref = np.zeros(n)
    gather_density_rate(n, sim.x, sim.y, sim.u, sim.v, sim.m, sim.kind_all, c.cell_of, c.cell_start, c.cell_order,
                        c.ncx, c.ncy, sim.h, sim.kcode, sim.q0, ref)
    got = np.full(n, np.nan)
    rates.density_rate(n, sim.x, sim.y, sim.u, sim.v, sim.m, sim.n_boundary > 0, sim.kind_all, nl.nbr_start,
                       nl.nbr_index, *nl.chunks(), nl.acc(1), sim.h, sim.kcode, sim.q0, got)
    _agree(got, ref, "density rate", _term_sums(sim)["drho"])
    for shepard in (False, True):
        r_ref = sim.rho.copy()
        gather_density_sum(n, sim.x, sim.y, sim.m, c.cell_of, c.cell_start, c.cell_order, c.ncx, c.ncy, sim.h,
                           sim.kcode, sim.q0, shepard, r_ref)
        r_got = sim.rho.copy()
        rates.density_sum(n, sim.x, sim.y, sim.m, nl.nbr_start, nl.nbr_index, *nl.chunks(), nl.acc(2), sim.h,
                          sim.kcode, sim.q0, shepard, r_got)
        _agree(r_got[:n], r_ref[:n], f"density sum shepard={shepard}")
        assert np.array_equal(r_got[n:], sim.rho[n:])  # ghosts untouched
        # relative, not only against the maximum
        assert np.max(np.abs(r_got[:n] / r_ref[:n] - 1.0)) < 1e-13


@pytest.mark.parametrize("form", FORMS)
def test_periodic_disordered_every_viscosity(form):
    sim = _sim("taylor_green", {"nx": 24, "jitter": 0.5, "viscosity": form, "re": 50, "seed": 5,
                                "kernel": "wendland_c2", "shifting": 0.0})
    ref = _compare_full(sim)
    if form != "none":
        assert np.max(np.abs(ref["avx"])) > 0
    _compare_density(sim)


@pytest.mark.parametrize("kernel", ["cubic_spline", "generalised_cubic"])
def test_periodic_anticlumping_and_shifting(kernel):
    sim = _sim("taylor_green", {"nx": 20, "jitter": 0.5, "viscosity": "morris", "kernel": kernel, "q0": 0.8,
                                "anticlump": 0.01, "shifting": 1.0, "seed": 2})
    assert sim.ac_eps > 0 and sim.shift_coef > 0
    ref = _compare_full(sim)
    assert np.max(np.abs(ref["gcx"])) > 0
    _compare_density(sim)


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("scene,over", [("lid_driven_cavity", {"nx": 16, "re": 100}),
                                        ("couette", {"ny": 10, "wall_speed": 1.25e-5}),
                                        ("poiseuille", {"ny": 10, "wall_beta_max": 1.5})])
def test_walls_first_order_every_viscosity(scene, over, form):
    if scene == "poiseuille" and form == "none":
        pytest.skip("the inviscid driven channel blows up at once")
    sim = _sim(scene, dict(over, viscosity=form, wall_order=1), steps=8)
    assert sim.n_boundary > 0
    if scene != "poiseuille":
        assert np.any(sim.kind_all[:sim.n_real] == 2)  # a sliding wall
    assert np.any(sim.bplane[:sim.n_real] >= 0)  # planes for the extrapolation
    _compare_full(sim)
    _compare_density(sim)


def test_walls_zeroth_order_with_anticlumping():
    sim = _sim("lid_driven_cavity", {"nx": 16, "viscosity": "monaghan_signal", "wall_order": 0, "anticlump": 0.01,
                                     "kernel": "cubic_spline"})
    assert not np.any(sim.bplane[:sim.n_real + sim.n_ghost] >= 0)
    _compare_full(sim)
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
    sim = _sim("lid_driven_cavity", {"nx": 30, "viscosity": "monaghan_signal", "anticlump": 0.01}, steps=3)
    old = numba.get_num_threads()
    res = []
    try:
        for t in (1, 2):
            numba.set_num_threads(t)
            got, _ = _new_full(sim)
            r = sim.rho.copy()
            nl = sim.nlist
            rates.density_sum(sim.n_real, sim.x, sim.y, sim.m, nl.nbr_start, nl.nbr_index, *nl.chunks(), nl.acc(2),
                              sim.h, sim.kcode, sim.q0, True, r)
            res.append((got, r))
    finally:
        numba.set_num_threads(old)
    for k in OUT:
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
