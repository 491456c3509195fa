"""table_energy_ledger: the energy ledger table of every run, flagged against the tolerance."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import tables

out = snakemake.output
ledger = pd.read_csv(snakemake.input.ledger)
tables.write_table(tables.energy_ledger_table(ledger, snakemake.params.tolerance,
                                                         snakemake.params.non_physical), out.csv, out.html,
                   formats={c: ".1e" for c in tables.LEDGER_COLUMNS},
                   status_column="within_tolerance", headers=tables.LEDGER_HEADERS)
