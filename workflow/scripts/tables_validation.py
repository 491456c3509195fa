"""tables_validation: the validation tables (CSV + HTML fragment) from the analysis files."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import json
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import tables

out = snakemake.output
targets = snakemake.params.targets
ref = snakemake.params.reference_variant
errors = pd.read_csv(snakemake.input.errors)
orders = pd.read_csv(snakemake.input.orders)
with open(snakemake.input.details) as fh:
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
