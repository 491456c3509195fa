"""table_anticlump: the anti-clumping comparison table (one row per case)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import tables

out = snakemake.output
tables.write_table(tables.anticlump_table(pd.read_csv(snakemake.input.csv)), out.csv, out.html,
                   formats=tables.ANTICLUMP_FORMATS, headers=tables.ANTICLUMP_HEADERS)
