"""Cost of the boundary-force loop (solver/boundary_force.py) against the main pair loop (rates.full_rates).

A twin-cam-like scene: a 120 x 67.5 box (mm-like units) at 160 particles across (dp = 0.75), cubic spline,
h/dp = 1.3, two equilateral cams of circumradius 28 at (33.76, 33.76) and (86.24, 33.76) turning, the box and cams
made of boundary-force particles at spacing dp (or dp/2 with --half), fluid outside the cams. Reports, per
evaluation, ns per fluid particle of: the boundary loop (boundary_loop), the placement (rotation + cell sort), and
the main pair loop (full_rates); the median of --repeats runs of --evals evaluations each.

    PYTHONPATH=. .venv/bin/python benchmarks/bench_boundary_force.py [--threads 1] [--half]

Measured (2-core container, 10 732 fluid, 19 neighbours each, median of 7 x 50 evaluations), ns per fluid particle
per evaluation, boundary loop / placement / main pair loop: 1 thread, spacing dp (890 particles): 83 / 16 / 299
(0.28); spacing dp/2 (1774): 94 / 18 / 300 (0.31); 2 threads: 53 / 14 / 253 (0.21) and 82 / 28 / 264 (0.31).
"""
import argparse
import json
import math
import statistics
import time

import numba
import numpy as np


def build(half, across=160):
    from solver import boundary_force as bfm
    from solver.scenes import SCENES
    from solver.scenes.base import SceneSetup, WallMotion, lattice
    from solver.scenes.params import resolve
    from solver.simulation import Simulation

    W, H = 120.0, 67.5
    dp = W / across
    xf, yf = lattice(across, int(round(H / dp)), dp)
    sp = dp / 2 if half else dp
    cams, parts = [], []
    for g, cx in ((1, 33.76), (2, 86.24)):
        tri = np.array([(cx + 28 * math.cos(math.pi / 2 + 2 * math.pi * k / 3),
                         33.76 + 28 * math.sin(math.pi / 2 + 2 * math.pi * k / 3)) for k in range(3)])
        cams.append(tri)
        parts.append(bfm.polygon_particles(tri, sp, g, outward=True))
    parts.append(bfm.polygon_particles([(0, 0), (W, 0), (W, H), (0, H)], sp, 0, outward=False))
    keep = np.ones(xf.size, bool)
    for tri in cams:
        inside = np.ones(xf.size, bool)
        for i in range(3):
            p, q = tri[i], tri[(i + 1) % 3]
            inside &= (q[0] - p[0]) * (yf - p[1]) - (q[1] - p[1]) * (xf - p[0]) > -0.5 * dp
        keep &= ~inside
    xf, yf = xf[keep], yf[keep]
    n = xf.size
    omega = 2 * math.pi * 0.5 / 60  # 0.5 rpm
    motions = [WallMotion("rest"), WallMotion("rotate", centre=(33.76, 33.76), omega=omega),
               WallMotion("rotate", centre=(86.24, 33.76), omega=omega)]
    setup = SceneSetup(x=xf, y=yf, u=np.zeros(n), v=np.zeros(n), rho=np.full(n, 1500.0), m=np.full(n, 1500 * dp * dp),
                       kind=np.zeros(n, np.int8), dp=dp, rho_fluid=1500.0, velocity_scale=28 * omega, nu=0.005 / 1500,
                       domain=(0.0, W, 0.0, H), periodic=(False, False), wall_motions=motions,
                       boundary_particles=bfm.concat(parts))
    params = resolve("lid_driven_cavity", SCENES["lid_driven_cavity"].params,
                     {"kernel": "cubic_spline", "h_over_dp": 1.3, "method": "thesis"})
    return Simulation(setup, params)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--half", action="store_true", help="boundary spacing dp/2 (Monaghan's usual choice)")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--evals", type=int, default=50)
    a = ap.parse_args()
    if a.threads:
        numba.set_num_threads(a.threads)
    from solver import rates

    sim = build(a.half)
    bf = sim.bforce
    n = sim.n_real
    out = (sim.brx, sim.bry, sim.bvx, sim.bvy, sim.bpw, sim.bnm)
    for _ in range(3):  # warm up
        bf.evaluate(sim, n, out)
    nl = sim.nlist
    args = lambda: (n, sim.x, sim.y, sim.u, sim.v, sim.rho, sim.m, sim.pr2, sim.cs, *nl.pairs(),  # noqa: E731
                    *nl.chunks(), nl.acc(rates.full_rates_fields(False, sim.anticlump)), sim.h, sim.kcode, sim.q0,
                    sim.vcode, sim.visc_a, 0.01, sim.vsig_w, sim.ac_eps, sim.ac_n, sim.ac_winv, sim.ac_form,
                    sim.ac_tension, False, sim.n_boundary > 0, sim.kind_all, sim.bplane, sim.plane_nx, sim.plane_ny,
                    sim.plane_c, sim.params["wall_beta_max"], sim.wallpow, sim.drho.copy(), sim.ax.copy(),
                    sim.ay.copy(), sim.avx.copy(), sim.avy.copy(), sim.acx.copy(), sim.acy.copy(), sim.wpp.copy(),
                    sim.wpv.copy(), sim.grad, False, rates.NO_H)
    fargs = args()
    rates.full_rates(*fargs)

    def per(fn):
        ts = []
        for _ in range(a.repeats):
            t0 = time.perf_counter()
            for _ in range(a.evals):
                fn()
            ts.append((time.perf_counter() - t0) / a.evals / n * 1e9)
        return statistics.median(ts), ts

    loop, loop_all = per(lambda: bf.evaluate(sim, n, out))
    place, _ = per(lambda: bf.place(0.1, {1: 0.3, 2: 0.3}))
    pair, pair_all = per(lambda: rates.full_rates(*fargs))
    print(json.dumps({"threads": numba.get_num_threads(), "fluid": n, "boundary_particles": bf.n,
                      "boundary_spacing_over_dp": 0.5 if a.half else 1.0, "pairs_per_fluid": sim.n_pairs / n,
                      "boundary_loop_ns_per_fluid": round(loop, 2), "placement_ns_per_fluid": round(place, 2),
                      "pair_loop_ns_per_fluid": round(pair, 2), "ratio": round(loop / pair, 4),
                      "boundary_runs": [round(t, 2) for t in loop_all], "pair_runs": [round(t, 2) for t in pair_all]}))


if __name__ == "__main__":
    main()
