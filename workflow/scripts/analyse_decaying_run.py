"""analyse_decaying_run: one decaying_box run -> its chapter 5 summary (analysis.decaying.run_summary)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis.decaying import run_summary

p = snakemake.params
with xr.open_dataset(snakemake.input.run) as ds:
    ds.load()
summary = run_summary(ds, spectrum_times=list(p.spectrum_times), strong_level=p.strong_level,
                      strong_by=p.strong_by, none_level=p.none_level, energy_level=p.energy_level)
summary.to_netcdf(snakemake.output[0])
print({k: summary.attrs[k] for k in ("seed", "n", "h_over_dp", "t_end", "spin_up", "t_L", "t_E", "p_clercx")})
