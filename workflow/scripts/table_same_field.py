"""table_same_field: the same-field comparison table (one row per run) and the observed orders (CSV + HTML)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import tables
from reports.same_field_tables import comparison_table, orders_table

p = snakemake.params
o = snakemake.output
table = pd.read_csv(snakemake.input.table)
times = [float(t) for t in p.times]
tables.write_table(comparison_table(table, times), o.csv, o.html)
tables.write_table(orders_table(table, times), o.orders_csv, o.orders_html)
