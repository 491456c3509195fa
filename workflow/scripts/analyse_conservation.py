"""analyse_conservation: the inviscid periodic Taylor-Green run -> analysis.validation.conservation_summary."""
import json
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import xarray as xr  # noqa: E402

from analysis.validation import conservation_summary, scene_config  # noqa: E402

with xr.open_dataset(snakemake.input.run) as ds:  # noqa: F821
    ds.load()
summary = {k: (v.item() if hasattr(v, "item") else v) for k, v in conservation_summary(ds).items()}
cfg = scene_config(ds)
summary.update({"nx": cfg.get("nx"), "t_end": cfg.get("t_end"), "viscosity": cfg.get("viscosity"),
                "n_steps": int(ds.attrs.get("n_steps", -1)), "wall_time_s": float(ds.attrs.get("wall_time_s", "nan")),
                "run": str(snakemake.input.run)})  # noqa: F821
with open(snakemake.output[0], "w") as fh:  # noqa: F821
    json.dump(summary, fh, indent=1)
print(json.dumps(summary, indent=1))
