"""tables_scaling: the scaling runs and the cost model's extrapolation as tables (CSV + HTML fragment)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from reports import tables  # noqa: E402

out = snakemake.output  # noqa: F821
runs = pd.read_csv(snakemake.input.runs)  # noqa: F821
model = pd.read_csv(snakemake.input.model)  # noqa: F821
tables.write_table(tables.scaling_runs_table(runs), out.scaling_runs_csv, out.scaling_runs_html)
tables.write_table(tables.scaling_model_table(model), out.scaling_model_csv, out.scaling_model_html)
