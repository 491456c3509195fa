"""analyse_anticlump: clumping of the final snapshot of every anti-clumping case (analysis.clumping.run_clumping),
with the case's settings, its Taylor-Green decay-rate error and its energy-ledger residual: a CSV summary and a
netCDF of the particle maps and R_rho curves (dimension `case`)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd
import xarray as xr

from analysis.clumping import run_clumping
from analysis.validation_errors import run_error
from analysis.validation_fields import scene_config
from analysis.validation_ledger import energy_ledger

p = snakemake.params
rows, maps = [], []
for case, path in zip(p.cases, snakemake.input.runs):
    with xr.open_dataset(path) as ds:
        ds.load()
    cfg = scene_config(ds)
    summary, fields = run_clumping(ds, close=float(p.close_distance))
    err = run_error(ds)
    eps = float(cfg.get("anticlump") or 0.0)
    tension = float(cfg.get("anticlump_tension") or 0.0) if cfg.get("anticlump_form") == "monaghan" else 0.0
    row = {"case": case, "reference_case": p.reference_case, "nx": cfg.get("nx"), "t_end": cfg.get("t_end"),
           "kernel": cfg.get("kernel"), "h_over_dp": cfg.get("h_over_dp"), "viscosity": cfg.get("viscosity"),
           "method": cfg.get("method"), "shifting": cfg.get("shifting"), "rho0_ratio": cfg.get("rho0_ratio"),
           "anticlump": eps, "anticlump_n": cfg.get("anticlump_n"), "anticlump_tension": tension,
           "anticlump_form": cfg.get("anticlump_form") if (eps > 0 or tension > 0) else "off",
           "decay_rate_error": err.get("signed_error", float("nan")),
           "residual_rel": energy_ledger(ds)["residual_rel"], "failure": err.get("failure", "")}
    row.update(summary)
    rows.append(row)
    fields.attrs = {}
    maps.append(fields.expand_dims(case=[case]))
    print(row)
pd.DataFrame(rows).to_csv(snakemake.output.csv, index=False)
out = xr.concat(maps, dim="case", join="outer", combine_attrs="drop")
out.attrs.update(reference_case=p.reference_case, close_distance_dp=float(p.close_distance))
out.to_netcdf(snakemake.output.nc)
