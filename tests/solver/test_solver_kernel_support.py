"""A kernel whose support is not 2h (the quintic spline, 3h; solver.kernels.kernel_support): the cells, the
neighbour list, the ghosts and every pair loop must reach 3h. On a jittered lattice with random velocities the
summation density, the continuity rate and the pressure + Morris accelerations equal an O(N^2) numpy sum over
all pairs within 3h (minimum image when periodic) with the kernel written out independently
(sph_helpers.KERNELS_NP), in a walled and in a periodic box; and the pairs between 2h and 3h matter there.
Also: the walled scenes' unset wall_layers follows the support, and the constant-h runs of the thesis kernels are
unchanged by the support becoming a kernel property."""
from pathlib import Path

import numpy as np
import pytest

import solver
from solver import density_rates
from solver.eos import eos_fields
from solver.errors import InputError
from solver.kernels import KERNEL_SUPPORT

from neighbour_oracles import brute_force_pairs
from sph_helpers import KERNELS_NP, pair_geometry

REL = 1e-11
KERNEL = "quintic_spline"
DATA = Path(__file__).parent / "data"


def _jittered(scene, over, seed=4, amp=0.35):
    """The scene with its fluid displaced by up to amp dp and random velocities, list rebuilt, EOS fields set."""
    sim = solver.build(scene, dict(over, kernel=KERNEL))
    n = sim.n_real
    rng = np.random.default_rng(seed)
    f = np.flatnonzero(sim.kind[:n] == 0)
    sim.x[f] += amp * sim.dp * rng.uniform(-1.0, 1.0, f.size)
    sim.y[f] += amp * sim.dp * rng.uniform(-1.0, 1.0, f.size)
    sim.u[f] = rng.normal(0.0, 0.3, f.size)
    sim.v[f] = rng.normal(0.0, 0.3, f.size)
    sim.rho[:n] *= 1.0 + 0.002 * rng.uniform(-1.0, 1.0, n)
    sim._rebuild()
    e = sim.eos
    eos_fields(sim.n_real + sim.n_ghost, sim.rho, e.rho0, e.B, e.c0, sim.pr2, sim.cs, sim.p)
    return sim


def _geometry(sim):
    n = sim.n_real
    lx = (sim.xhi - sim.xlo) if sim.periodic_x else None
    ly = (sim.yhi - sim.ylo) if sim.periodic_y else None
    dx, dy, r = pair_geometry(sim.x[:n], sim.y[:n], lx, ly)
    return dx, dy, r


# at h/dp 1.95 (the quintic's own default is 1.48, Wendland C2's width): its 3h then reaches 5.85 dp
CASES = [("taylor_green", {"nx": 24, "viscosity": "morris", "shifting": 0.0, "h_over_dp": 1.95}),
         ("forced_box", {"n": 16, "viscosity": "morris", "wall_order": 0, "forcing_factor": 0.0, "h_over_dp": 1.95})]
IDS = ["periodic", "walled"]


@pytest.mark.parametrize("scene,over", CASES, ids=IDS)
def test_neighbour_list_reaches_the_support(scene, over):
    sim = _jittered(scene, over)
    s = KERNEL_SUPPORT[KERNEL]
    assert s == 3.0 and sim.support == s
    assert sim.nlist.core == pytest.approx(s * sim.h) and sim.cells.reach_length == pytest.approx(s * sim.h * 1.2)
    if sim.n_boundary:
        assert sim.params["wall_layers"] == 6  # ceil(3 x 1.95), unset in the scene
    n, nl = sim.n_real, sim.nlist
    got = {(a, int(b)) for a in range(n) for b in nl.nbr_index[nl.nbr_start[a]:nl.nbr_start[a + 1]]}
    bf = {(a, b) for a, b in brute_force_pairs(sim.x, sim.y, n, n + sim.n_ghost, nl.radius) if b > a}
    assert got == bf


@pytest.mark.parametrize("scene,over", CASES, ids=IDS)
def test_density_sum_is_the_sum_over_every_pair_within_3h(scene, over):
    sim = _jittered(scene, over)
    n, nl, h = sim.n_real, sim.nlist, sim.h
    _, _, r = _geometry(sim)
    w = KERNELS_NP[KERNEL][0]
    m = sim.m[:n]
    ref = np.sum(m[None, :] * np.where(r < 3.0 * h, w(r, h), 0.0), axis=1)  # self term included (r = 0)
    got = sim.rho.copy()
    density_rates.density_sum(n, sim.x, sim.y, sim.m, *nl.pairs(), *nl.chunks(), nl.acc(2), h, sim.kcode, sim.q0, False,
                              False, sim.kind, got)
    assert np.max(np.abs(got[:n] / ref - 1.0)) < REL
    # the pairs between 2h and 3h carry a part that a 2h search would lose
    ref2 = np.sum(m[None, :] * np.where(r < 2.0 * h, w(r, h), 0.0), axis=1)
    assert np.min(ref / ref2 - 1.0) > 1e-4


@pytest.mark.parametrize("scene,over", CASES, ids=IDS)
def test_pair_loop_rates_are_the_sums_over_every_pair_within_3h(scene, over):
    """Continuity (2.5.5), pressure (2.5.12) and Morris (2.5.19) (with the solver's parameter), walls at rest with
    wall-wall pairs skipped, against numpy over all pairs."""
    sim = _jittered(scene, over)
    sim._evaluate_full(initial=True)
    n, h = sim.n_real, sim.h
    dx, dy, r = _geometry(sim)
    kind = sim.kind_all[:n]
    near = (r < 3.0 * h) & (r > 0) & ~((kind[:, None] != 0) & (kind[None, :] != 0))
    assert np.any(near & (r > 2.0 * h))
    with np.errstate(invalid="ignore", divide="ignore"):
        F = np.where(near, KERNELS_NP[KERNEL][1](r, h) / r, 0.0)  # grad_a W_ab = F r_ab
    x = {k: getattr(sim, k)[:n] for k in ("u", "v", "rho", "m", "pr2")}
    m, rho = x["m"], x["rho"]
    dvx, dvy = x["u"][:, None] - x["u"][None, :], x["v"][:, None] - x["v"][None, :]
    drho = np.sum(m[None, :] * F * (dvx * dx + dvy * dy), axis=1)
    coef = x["pr2"][:, None] + x["pr2"][None, :]
    fm = sim.visc_a * (rho[:, None] + rho[None, :]) / (rho[:, None] * rho[None, :]) * F
    ax = np.sum(m[None, :] * (-coef * F * dx + fm * dvx), axis=1)
    ay = np.sum(m[None, :] * (-coef * F * dy + fm * dvy), axis=1)
    avx = np.sum(m[None, :] * fm * dvx, axis=1)
    for got, ref in ((sim.drho, drho), (sim.ax, ax), (sim.ay, ay), (sim.avx, avx)):
        assert np.max(np.abs(got[:n] - ref)) < REL * np.max(np.abs(ref))


@pytest.mark.parametrize("scene,over", [("forced_box", {"n": 16}), ("decaying_box", {"n": 16}),
                                        ("lid_driven_cavity", {"nx": 16}), ("taylor_green", {"nx": 16})])
def test_scenes_run_with_the_3h_kernel_without_setting_wall_layers(scene, over):
    sim = solver.build(scene, dict(over, kernel=KERNEL, h_over_dp=1.95))
    if sim.n_boundary:
        assert sim.params["wall_layers"] == 6
    sim.advance(3)
    assert np.all(np.isfinite(sim.u[:sim.n_real]))


def test_wall_layers_default_and_its_check():
    assert solver.build("lid_driven_cavity", {"nx": 12}).params["wall_layers"] == 4  # the 2h kernels: as before
    assert solver.build("lid_driven_cavity", {"nx": 12, "h_over_dp": 1.3}).params["wall_layers"] == 4
    assert solver.build("lid_driven_cavity", {"nx": 12, "h_over_dp": 4.0}).params["wall_layers"] == 8
    with pytest.raises(InputError, match="wall_layers.*3h.*needs wall_layers >= 6"):
        solver.build("lid_driven_cavity", {"nx": 12, "kernel": KERNEL, "h_over_dp": 1.95, "wall_layers": 5})
    with pytest.raises(InputError, match="nx=14 is too small"):  # a periodic side must hold 2 x 3h (1 + skin)
        solver.build("taylor_green", {"nx": 14, "kernel": KERNEL, "h_over_dp": 1.95})
    solver.build("taylor_green", {"nx": 15, "kernel": KERNEL, "h_over_dp": 1.95})
    # unset, the quintic takes Wendland C2's width at 1.95: h/dp 1.48, 3h = 4.44 dp, 5 layers
    own = solver.build("lid_driven_cavity", {"nx": 12, "kernel": KERNEL}).params
    assert own["h_over_dp"] == 1.48 and own["wall_layers"] == 5


# forced_box with the keys its sphmix preset had when the reference was made (before decaying_box.PRESETS); the
# taylor_green arrays were made again when the shift's density step changed (dr . grad rho plus the mean kernel-sum
# change, shift_density mean), with the keys its preset had before Morris' viscosity and shifting 17
REFERENCE = {"forced_box": ({"n": 16, "viscosity": "monaghan_signal", "shifting": 0.0, "mean_density": "free",
                             "forcing_phase": "gaussian", "rho0_ratio": 0.995,
                             "forcing_length": "half_width"}, 20),  # the forcing the reference was made with
             "taylor_green": ({"nx": 20, "viscosity": "monaghan_signal", "shifting": 20.0, "shift_velocity": "taylor",
                               "shift_density": "mean"}, 20)}


@pytest.mark.parametrize("scene", list(REFERENCE))
def test_constant_h_runs_are_unchanged(scene):
    """forced_box n = 16 and taylor_green nx = 20 (Wendland C2, 20 steps) against the arrays the solver gave
    before the support became a kernel property (data/constant_h_reference.npz): bit for bit on the machine that
    made them; the tolerance only allows for a platform's libm (the scenes' initial cos/sin)."""
    over, steps = REFERENCE[scene]
    sim = solver.build(scene, over)
    sim.advance(steps)
    p = sim.particles()
    ref = np.load(DATA / "constant_h_reference.npz")
    for k in ("x", "y", "u", "v", "rho"):
        want = ref[f"{scene}/{k}"]
        assert p[k].shape == want.shape, k
        assert np.max(np.abs(p[k] - want)) <= 1e-12 * np.max(np.abs(want)), k
