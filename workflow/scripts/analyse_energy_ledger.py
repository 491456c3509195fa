"""analyse_energy_ledger: the energy ledger of every run (analysis.validation_ledger.energy_ledger): max |energy_residual|
and each booked term at t_end, relative to the run's energy scale (max kinetic energy; with forcing, the larger of
that and the forcing input)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd
import xarray as xr

from analysis.validation_fields import scene_config
from analysis.validation_ledger import LEDGER_TERMS, energy_ledger

# forcing_energy: a forced run's ledger is relative to the larger of max KE and the forcing input (energy_ledger)
SERIES = ("kinetic_energy", "elastic_energy", "total_energy", "energy_residual", "forcing_energy") + LEDGER_TERMS
rows = []
for r in snakemake.params.runs:
    with xr.open_dataset(r["path"]) as ds:
        keep = [v for v in SERIES if v in ds]
        sub = ds[keep].load()
        sub.attrs = dict(ds.attrs)
    row = {k: r[k] for k in ("study", "scene", "variant", "resolution", "path")}
    row["method"] = scene_config(sub).get("method")
    row.update(energy_ledger(sub))
    rows.append(row)
df = pd.DataFrame(rows)
df.to_csv(snakemake.output[0], index=False)
print(df[["study", "scene", "variant", "resolution", "residual_rel"]].to_string())
