"""analyse_conservation: the inviscid periodic Taylor-Green run -> analysis.validation_ledger.conservation_summary."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import json
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis.validation_fields import scene_config
from analysis.validation_ledger import conservation_summary

with xr.open_dataset(snakemake.input.run) as ds:
    ds.load()
summary = {k: (v.item() if hasattr(v, "item") else v) for k, v in conservation_summary(ds).items()}
cfg = scene_config(ds)
summary.update({"nx": cfg.get("nx"), "t_end": cfg.get("t_end"), "viscosity": cfg.get("viscosity"),
                "n_steps": int(ds.attrs.get("n_steps", -1)), "wall_time_s": float(ds.attrs.get("wall_time_s", "nan")),
                "run": str(snakemake.input.run)})
with open(snakemake.output[0], "w") as fh:
    json.dump(summary, fh, indent=1)
print(json.dumps(summary, indent=1))
