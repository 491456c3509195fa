"""Cost of the spectral reference solver (solver/spectral.py) per step, and where it goes.

For N Legendre modes per direction (default 64, 96, 128) on the thesis' field (seed 0, a 200^2 lattice): ms per
IMEX-RK3 step (three advection evaluations and three sparse solves), the share of the advection term (dense
transforms on the 3/2 Gauss grid) and of the solves, the automatic dt at cfl 0.5 and the CPU seconds per unit
time; the median of --repeats runs of --steps steps each, ratios against the first N in the same process.

    PYTHONPATH=. OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_spectral.py [--modes 64 96 128]
"""
import argparse
import json
import statistics
import time

import numpy as np


def thesis_grid(n=200):
    from solver.scenes import fields

    x, y, u, v, _ = fields.make_field("thesis", **fields.field_options("thesis", n=n, modes=65, seed=0,
                                                                       projection="taper", degree=None))
    return x, y, u, v


def measure(n_modes, grid, steps, repeats):
    from solver import spectral

    x, y, u, v = grid
    box = spectral.SpectralBox(n_modes, 1.0 / 1500.0)
    psi = box.project_velocity(x, y, u, v)
    dt = spectral.auto_dt(n_modes, float(np.sqrt(np.max(u * u + v * v))))
    box.step(psi, dt)  # factorisations
    per_step, adv, solve = [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        p = psi
        for _ in range(steps):
            p = box.step(p, dt)
        per_step.append((time.perf_counter() - t0) / steps)
        t0 = time.perf_counter()
        for _ in range(steps):
            box.advection_term(psi)
        adv.append(3 * (time.perf_counter() - t0) / steps)
        rhs = box.apply(box.A, psi)
        t0 = time.perf_counter()
        for _ in range(steps):
            box.solve(1.0, spectral.SMR_BETA[0] * box.nu * dt, rhs)
        solve.append(3 * (time.perf_counter() - t0) / steps)
    step = statistics.median(per_step)
    return {"n_modes": n_modes, "ms_per_step": 1e3 * step, "advection_share": statistics.median(adv) / step,
            "solve_share": statistics.median(solve) / step, "dt": dt, "cpu_s_per_time_unit": step / dt}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--modes", type=int, nargs="+", default=[64, 96, 128])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args(argv)
    grid = thesis_grid()
    rows = [measure(n, grid, a.steps, a.repeats) for n in a.modes]
    base = rows[0]["ms_per_step"]
    for r in rows:
        r["step_ratio_to_first"] = r["ms_per_step"] / base
    print(json.dumps({"benchmark": "spectral", "steps": a.steps, "repeats": a.repeats, "rows": rows}, indent=2))


if __name__ == "__main__":
    main()
