"""analyse_decaying_run: one decaying_box run -> its chapter 5 summary (analysis.decaying.run_summary)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import xarray as xr  # noqa: E402

from analysis.decaying import run_summary  # noqa: E402

p = snakemake.params  # noqa: F821
with xr.open_dataset(snakemake.input.run) as ds:  # noqa: F821
    ds.load()
summary = run_summary(ds, spectrum_times=list(p.spectrum_times), strong_level=p.strong_level,
                      strong_by=p.strong_by, none_level=p.none_level, energy_level=p.energy_level)
summary.to_netcdf(snakemake.output[0])  # noqa: F821
print({k: summary.attrs[k] for k in ("seed", "n", "h_over_dp", "t_end", "spin_up", "t_L", "t_E", "p_clercx")})
