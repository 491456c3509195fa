"""analyse_decaying_ensemble: the ensemble runs' summaries -> ensemble means (Figs. 5.5, 5.6) and a per-run table."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis.decaying import ensemble_summary, runs_table

summaries = []
for path in snakemake.input.summaries:
    with xr.open_dataset(path) as s:
        summaries.append(s.load())
ens = ensemble_summary(summaries)
ens.to_netcdf(snakemake.output.ensemble)
runs_table(summaries).to_csv(snakemake.output.runs, index=False)
print(ens.attrs)
