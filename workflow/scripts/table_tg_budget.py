"""table_tg_budget: the Taylor-Green error budget table (percent) from analysis/taylor_green_budget.csv."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import tables

out = snakemake.output
budget = pd.read_csv(snakemake.input.budget)
tables.write_table(tables.tg_budget_table(budget), out.csv, out.html,
                   formats={f"{c}_pct": "+.2f" for c in tables.BUDGET_COLUMNS}, headers=tables.BUDGET_HEADERS)
