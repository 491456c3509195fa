"""analyse_validation: every validation run -> error table, fitted orders and the per-run extras (profile errors,
centreline samples) as JSON (analysis.validation: validation_table, split_details, fit_orders)."""
import json
import os
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

from analysis.validation import fit_orders, split_details, validation_table  # noqa: E402

runs = snakemake.params.runs  # noqa: F821
variant_of = {os.path.normpath(r["path"]): r["variant"] for r in runs}
df = validation_table([r["path"] for r in runs]).rename(columns={"variant": "settings"})
df["variant"] = [variant_of[os.path.normpath(p)] for p in df["path"]]
scalar, details, extras = split_details(df)
scalar.to_csv(snakemake.output.errors, index=False)  # noqa: F821
fit_orders(scalar).to_csv(snakemake.output.orders, index=False)  # noqa: F821
with open(snakemake.output.details, "w") as fh:  # noqa: F821
    json.dump(details, fh, indent=1)
print(f"{len(df)} runs analysed; extra columns kept in JSON: {extras}")
