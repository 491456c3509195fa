"""plot_spinning: Fig. 6.30 (lab-frame vorticity of the oscillating box) and its measures against Section 6.6."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc
from reports import spinning_figures as sf
from reports.style import save_figure

runs = list(zip(snakemake.params.names, [load_nc(p) for p in snakemake.input.summaries]))
save_figure(sf.spinning_vorticity(runs[0][1]), snakemake.output.vorticity)
save_figure(sf.spinning_measures(runs), snakemake.output.measures)
