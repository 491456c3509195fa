"""table_anticlump: the anti-clumping comparison table (one row per case)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from reports import tables  # noqa: E402

out = snakemake.output  # noqa: F821
tables.write_table(tables.anticlump_table(pd.read_csv(snakemake.input.csv)), out.csv, out.html,  # noqa: F821
                   formats=tables.ANTICLUMP_FORMATS, headers=tables.ANTICLUMP_HEADERS)
