"""table_energy_ledger: the energy ledger table of every run, flagged against the tolerance."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from reports import tables  # noqa: E402

out = snakemake.output  # noqa: F821
ledger = pd.read_csv(snakemake.input.ledger)  # noqa: F821
tables.write_table(tables.energy_ledger_table(ledger, snakemake.params.tolerance), out.csv, out.html,  # noqa: F821
                   formats={c: ".1e" for c in tables.LEDGER_COLUMNS},
                   status_column="within_tolerance", headers=tables.LEDGER_HEADERS)
