"""analyse_tg_budget: the Taylor-Green error budget of every budget variant's run (analysis.error_budget): the
run's decay-rate error, the t = 0 viscous operator error (the run's initial state rebuilt with solver.build and
its resolved config), its linear and |w| parts, the analytic lattice floor and the remainder."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
import os
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")
# the solver (imported lazily by analysis.error_budget) gets the job's threads, like a simulate job
os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # the job's threads, not the caller's

import pandas as pd
import xarray as xr

from analysis.error_budget import budget_row, exact_decay_rate, initial_decay_rates, lattice_floor
from analysis.validation_errors import run_error
from analysis.validation_fields import scene_config

rows = []
for r in snakemake.params.runs:
    with xr.open_dataset(r["path"]) as ds:
        ds.load()
    cfg = scene_config(ds)
    err = run_error(ds)
    full, linear, nu = initial_decay_rates(cfg)
    floor = lattice_floor(cfg.get("viscosity"), cfg.get("kernel"), cfg.get("q0", 1.0), cfg.get("h_over_dp"),
                          cfg.get("viscosity_calibration", "continuum"))
    row = {"variant": r["variant"], "nx": int(r["resolution"]), "method": cfg.get("method"),
           "kernel": cfg.get("kernel"), "h_over_dp": cfg.get("h_over_dp"), "viscosity": cfg.get("viscosity"),
           "viscosity_calibration": cfg.get("viscosity_calibration"), "signal_velocity": cfg.get("signal_velocity"),
           "jitter": cfg.get("jitter"), "shifting": cfg.get("shifting"), "decay_rate_exact": exact_decay_rate(nu),
           "initial_rate": full, "initial_rate_linear": linear, "failure": err.get("failure", "")}
    row.update(budget_row(err.get("signed_error", float("nan")), full, linear, exact_decay_rate(nu), floor))
    rows.append(row)
    print(row)
pd.DataFrame(rows).to_csv(snakemake.output[0], index=False)
