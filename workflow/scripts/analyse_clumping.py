"""analyse_clumping: one forced_box run -> its chapter-7 R_rho summary (analysis.clumping.kernel_clumping_summary)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis.clumping import kernel_clumping_summary

p = snakemake.params
with xr.open_dataset(snakemake.input.run) as ds:
    ds.load()
summary = kernel_clumping_summary(ds, from_time=float(p.from_time), n_pairs=int(p.pairs), region=float(p.region),
                                  bins=int(p.bins), seed=int(p.seed))
summary.to_netcdf(snakemake.output[0])
print({k: summary.attrs.get(k) for k in ("kernel", "q0", "h_over_dp", "anticlump", "frames", "pairs_used", "q_peak",
                                         "R_peak", "R_inner")})
