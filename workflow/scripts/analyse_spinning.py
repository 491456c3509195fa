"""analyse_spinning: the Section 6.6 summary of one oscillating-box run (analysis.spinning.spinning_summary)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc
from analysis.spinning import spinning_summary

p = snakemake.params
s = spinning_summary(load_nc(snakemake.input.run), window=tuple(p.window), figure_times=list(p.figure_times))
s.to_netcdf(snakemake.output[0])
print({k: s.attrs[k] for k in ("boundary_layer", "omega_max_window", "vortex_radius_window") if k in s.attrs})
