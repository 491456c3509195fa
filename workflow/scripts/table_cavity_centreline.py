"""table_cavity_centreline: SPH against Ghia et al. (1982) at the tabulated points."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import tables

cl = pd.read_csv(snakemake.input.centreline)
tables.write_table(tables.cavity_centreline_table(cl, snakemake.params.targets["cavity_rel"]),
                   snakemake.output.csv, snakemake.output.html, status_column="meets_target")
