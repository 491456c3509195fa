"""mixer_reference: the Stokes reference beside the SPH transport (analysis.mixer_reference): one period's
particle-by-particle difference per listed run and pair, and the main run's blob and rectangle carried by the
Stokes flow to the figure times (Figs. 3.4-3.5)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import time

import numpy as np

from analysis.io import load_nc
from analysis.mixer_reference import (flow_period, periodic_points, poincare_section, power_row, reference_panels,
                                      run_positions, transport_table)

p = snakemake.params
settings = {k: v for k, v in dict(p.settings).items() if k != "background_every"}
start = time.time()
main_ds = load_nc(snakemake.input.main[0])
params, x0 = run_positions(main_ds, 0.0)[:2]
period = flow_period(params)
runs, datasets = {}, {}
for name, path in zip(p.names, snakemake.input.runs):
    datasets[name] = load_nc(path)
    prm, a0, a1 = run_positions(datasets[name], period)
    runs[name] = (prm, a0, a1)
    print(f"{name}: {a0.shape[0]} fluid particles, positions at t = {period:g} s", flush=True)
rows, pair_rows = transport_table(runs, period, [tuple(x) for x in p.pairs], **settings)
for row in rows:   # the cams' power beside the Stokes power (the same solves, cached)
    row.update(power_row(datasets[row["run"]], runs[row["run"]][0], settings["h"], settings["n_angles"]))
for r in rows:
    print(r, flush=True)
panels = reference_panels(params, x0, dict(p.colourings), list(p.figure_times),
                          background_every=int(p.settings["background_every"]), **settings)
periodic = periodic_points(params, list(p.manifold_times), **settings)
for row in periodic:
    print("periodic point", row, flush=True)
columns = ("t0", "x", "y", "kind", "lambda", "residual")
ds = panels.assign(
    {f"periodic_{k}": ("periodic", np.array([r[i] for r in periodic], dtype=str if k == "kind" else float))
     for i, k in enumerate(columns)})
ds = ds.assign(
    {f"run_{k}": ("run", np.array([r[k] for r in rows])) for k in (rows[0] if rows else {})}
    | {f"pair_{k}": ("pair", np.array([r[k] for r in pair_rows])) for k in (pair_rows[0] if pair_rows else {})})
if p.poincare["n_periods"]:   # the section from the first manifold time, beside its periodic points
    t_sec = min(float(t) for t in p.manifold_times)
    pts, growth, chaotic = poincare_section(params, t_sec, float(p.poincare["spacing"]), int(p.poincare["n_periods"]),
                                            **settings)
    ds = ds.assign(poincare_x=(("iterate", "seed"), pts[..., 0]), poincare_y=(("iterate", "seed"), pts[..., 1]),
                   poincare_growth=("seed", growth), poincare_chaotic=("seed", chaotic))
    ds.attrs.update(poincare_t0=t_sec, poincare_spacing=float(p.poincare["spacing"]))
    print(f"Poincare section: {chaotic.sum()} of {chaotic.size} seeds chaotic over {pts.shape[0] - 1} periods",
          flush=True)
ds.attrs.update(period=period, wall_time_s=time.time() - start)
ds.to_netcdf(snakemake.output[0])
print(f"done in {time.time() - start:.0f} s")
