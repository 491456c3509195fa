"""tables_scaling: the scaling runs and the cost model's extrapolation as tables (CSV + HTML fragment)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import tables

out = snakemake.output
runs = pd.read_csv(snakemake.input.runs)
model = pd.read_csv(snakemake.input.model)
tables.write_table(tables.scaling_runs_table(runs), out.scaling_runs_csv, out.scaling_runs_html)
tables.write_table(tables.scaling_model_table(model), out.scaling_model_csv, out.scaling_model_html)
