"""analyse_validation: every validation run -> error table (analysis.validation.validation_table), fitted orders
(analysis.validation.fit_order) and the per-run extras (profile errors, centreline samples) as JSON."""
import json
import os
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402

from analysis.validation import fit_order, validation_table  # noqa: E402
from reports.tables import fit_orders  # noqa: E402

runs = snakemake.params.runs  # noqa: F821
meta = {os.path.normpath(r["path"]): r for r in runs}
df = validation_table([r["path"] for r in runs])
df = df.rename(columns={"variant": "settings"})
df["variant"] = [meta[os.path.normpath(p)]["variant"] for p in df["path"]]

extras = [c for c in df.columns if df[c].map(lambda v: isinstance(v, (list, tuple, dict))).any()]
details = []
for _, row in df.iterrows():
    d = {"path": row["path"], "scene": row["scene"], "variant": row["variant"], "resolution": int(row["resolution"])}
    for c in extras:
        d[c] = row[c]
    details.append(d)

scalar = df.drop(columns=extras)
front = ["scene", "variant", "resolution", "error", "wall_time_s"]
scalar = scalar[front + [c for c in scalar.columns if c not in front]]
scalar.to_csv(snakemake.output.errors, index=False)  # noqa: F821
fit_orders(scalar, fit_order).to_csv(snakemake.output.orders, index=False)  # noqa: F821


def _plain(v):
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    return v


with open(snakemake.output.details, "w") as fh:  # noqa: F821
    json.dump(_plain(details), fh, indent=1)
print(f"{len(df)} runs analysed; extra columns kept in JSON: {extras}")
