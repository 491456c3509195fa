"""tables_validation: the validation tables (CSV + HTML fragment) from the analysis files."""
import json
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from reports import tables  # noqa: E402

out = snakemake.output  # noqa: F821
targets = snakemake.params.targets  # noqa: F821
ref = snakemake.params.reference_variant  # noqa: F821
errors = pd.read_csv(snakemake.input.errors)  # noqa: F821
orders = pd.read_csv(snakemake.input.orders)  # noqa: F821
with open(snakemake.input.details) as fh:  # noqa: F821
    details = json.load(fh)

tables.write_table(tables.validation_errors_table(errors, ref), out.validation_errors_csv,
                   out.validation_errors_html)
tables.write_table(tables.orders_table(orders, ref), out.validation_orders_csv, out.validation_orders_html,
                   formats={"order": ".2f"})
if hasattr(out, "taylor_green_decay_csv"):
    tables.write_table(tables.decay_table(errors, targets, ref), out.taylor_green_decay_csv,
                       out.taylor_green_decay_html, status_column="meets_target")
if hasattr(out, "channel_profile_errors_csv"):
    tables.write_table(tables.channel_profile_errors_table(details, targets, ref), out.channel_profile_errors_csv,
                       out.channel_profile_errors_html, status_column="meets_target")
if hasattr(out, "validation_presets_csv"):
    tables.write_table(tables.validation_presets_table(errors, ref), out.validation_presets_csv,
                       out.validation_presets_html)
