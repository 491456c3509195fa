"""table_forced: Table 6.1 (effective viscosity, power budget) of every chapter 6 run (CSV + HTML fragment)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc as load
from reports import tables
from reports.forced_tables import forced_table

p = snakemake.params
rows = [(n, r, load(s), path) for n, r, s, path in zip(p.names, p.roles, snakemake.input.summaries, p.paths)]
tables.write_table(forced_table(rows, p.ladder), snakemake.output.csv, snakemake.output.html)
