"""table_tg_budget: the Taylor-Green error budget table (percent) from analysis/taylor_green_budget.csv."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from reports import tables  # noqa: E402

out = snakemake.output  # noqa: F821
budget = pd.read_csv(snakemake.input.budget)  # noqa: F821
tables.write_table(tables.tg_budget_table(budget), out.csv, out.html,
                   formats={f"{c}_pct": "+.2f" for c in tables.BUDGET_COLUMNS}, headers=tables.BUDGET_HEADERS)
