"""analyse_validation: every validation run -> error table, fitted orders and the per-run extras (profile errors,
centreline samples) as JSON (analysis.validation_tables: validation_table, split_details, fit_orders)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import json
import os
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.validation_tables import fit_orders, split_details, validation_table

runs = snakemake.params.runs
variant_of = {os.path.normpath(r["path"]): r["variant"] for r in runs}
df = validation_table([r["path"] for r in runs]).rename(columns={"variant": "settings"})
df["variant"] = [variant_of[os.path.normpath(p)] for p in df["path"]]
scalar, details, extras = split_details(df)
scalar.to_csv(snakemake.output.errors, index=False)
fit_orders(scalar).to_csv(snakemake.output.orders, index=False)
with open(snakemake.output.details, "w") as fh:
    json.dump(details, fh, indent=1)
print(f"{len(df)} runs analysed; extra columns kept in JSON: {extras}")
