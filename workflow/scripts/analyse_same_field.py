"""analyse_same_field: every same-field SPH run against the spectral run from its field (analysis.same_field).

Writes the comparison table (one row per SPH run, plus one per coarser spectral run: the reference's own error)
and one netCDF of every series the figures draw (variables <run>__<name> on dims <run>__time / <run>__snapshot,
the spectral reference's under spectral_<field>__...)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd
import xarray as xr
import yaml

from analysis import same_field as sf

p = snakemake.params
times = [float(t) for t in p.times]
OPTION_KEYS = ("method", "kernel", "h_over_dp", "viscosity", "shifting", "mean_density", "anticlump", "wall_order")


def prefixed(ds, prefix):
    """ds's variables and coordinates renamed <prefix>__<name>, its dims likewise (one file holds every run)."""
    names = {k: f"{prefix}__{k}" for k in list(ds.variables) + list(ds.dims)}
    out = ds.rename(names)
    out.attrs = {}
    return out


tables, series = [], []
for f in p.fields:
    with xr.open_dataset(f["reference"]) as d:
        ref = sf.spectral_series(d.load())
    series.append(prefixed(ref, f"spectral_{f['field']}"))
    runs = []
    for r in p.runs:
        if r["field"] != f["field"]:
            continue
        ds = xr.open_dataset(r["path"]).load()
        cfg = yaml.safe_load(ds.attrs.get("config", "")) or {}
        ser = sf.sph_series(ds)
        series.append(prefixed(ser, r["name"]))
        runs.append({"label": r["label"], "option": r["option"], "n": r["n"], "ds": ds, "series": ser,
                     "name": r["name"], "cfg": cfg})
    table = sf.comparison_table(runs, ref, times=times)
    table.insert(0, "name", [r["name"] for r in runs])
    table.insert(1, "field", f["field"])
    for key in OPTION_KEYS:
        table[f"cfg_{key}"] = [r["cfg"].get(key) for r in runs]
    table["failure"] = [str(r["ds"].attrs.get("failure", "")) for r in runs]
    for path in f["checks"]:  # the reference's own convergence: a coarser spectral run against it
        with xr.open_dataset(path) as d:
            chk = sf.spectral_series(d.load())
        err = sf.relative_errors(chk["time"].values, chk["energy_norm"].values, ref["time"].values,
                                 ref["energy_norm"].values, times)
        row = {"name": f"spectral_N{int(chk.attrs['n_modes'])}", "field": f["field"], "option": "spectral",
               "label": f"spectral N = {int(chk.attrs['n_modes'])}", "method": "spectral",
               "n": int(chk.attrs["n_modes"]), "cost_cpu_s": float(chk.attrs["wall_seconds"]),
               "n_steps": int(chk.attrs["steps"])}
        row.update({f"err_E_t{sf._label(t)}": e for t, e in err.items()})
        table = pd.concat([table, pd.DataFrame([row])], ignore_index=True)
    table["spectral_modes"] = int(ref.attrs["n_modes"])
    table["spectral_cost_cpu_s"] = float(ref.attrs["wall_seconds"])
    table["spectral_dt"] = float(ref.attrs["dt"])
    tables.append(table)
    for r in runs:
        r["ds"].close()

pd.concat(tables, ignore_index=True).to_csv(snakemake.output.table, index=False)
xr.merge(series, compat="override", combine_attrs="drop").to_netcdf(snakemake.output.series)
out = pd.concat(tables, ignore_index=True)
print(out[["name", "n"] + [c for c in out.columns if c.startswith("err_E_t")] + ["step_time_ms"]].to_string())
