"""analyse_decaying_ensemble: the ensemble runs' summaries -> ensemble means (Figs. 5.5, 5.6) and a per-run table."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import xarray as xr  # noqa: E402

from analysis.decaying import ensemble_summary, runs_table  # noqa: E402

summaries = []
for path in snakemake.input.summaries:  # noqa: F821
    with xr.open_dataset(path) as s:
        summaries.append(s.load())
ens = ensemble_summary(summaries)
ens.to_netcdf(snakemake.output.ensemble)  # noqa: F821
runs_table(summaries).to_csv(snakemake.output.runs, index=False)  # noqa: F821
print(ens.attrs)
