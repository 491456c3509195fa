"""analyse_forced_run: one forced_box run -> its chapter 6 summary (analysis.forced_summary.run_summary)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis.forced_summary import run_summary

p = snakemake.params
with xr.open_dataset(snakemake.input.run) as ds:
    ds.load()
summary = run_summary(ds, window=tuple(p.window), cascade_window=tuple(p.cascade_window),
                      spectrum_times=list(p.spectrum_times), spectrum_average=float(p.spectrum_average),
                      structure_time=float(p.structure_time), figure_times=list(p.figure_times),
                      pressure_time=float(p.pressure_time), exit_pairs=int(p.exit_pairs),
                      exit_region=float(p.exit_region), exit_p=float(p.exit_p))
summary.to_netcdf(snakemake.output[0])
print({k: summary.attrs.get(k) for k in ("n_side", "method", "periodic", "nu_eff_over_nu", "fFv_mean",
                                         "forcing_power_bound", "cascade_r", "residual_over_forcing")})
