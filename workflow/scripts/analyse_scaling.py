"""analyse_scaling: scaling runs (+ ping-pong) -> per-run table, cost model and its extrapolation."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import json
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis import scaling

inp, out, p = snakemake.input, snakemake.output, snakemake.params
records = []
for run in p.runs:
    with xr.open_dataset(run["path"]) as ds:
        rec = scaling.run_record(ds.attrs, nx=run["nx"])
    if (rec["ranks"], rec["threads"]) != (run["ranks"], run["threads"]):
        print(f"warning: {run['path']} says ranks={rec['ranks']} threads={rec['threads']}, the workflow asked for "
              f"ranks={run['ranks']} threads={run['threads']}")
    rec["studies"] = list(run["studies"])
    rec["cpu_cores_used"] = scaling.cores_used(run["benchmark"])
    records.append(rec)

pingpong = None
if inp.pingpong:
    with open(inp.pingpong if isinstance(inp.pingpong, str) else inp.pingpong[0]) as fh:
        pingpong = json.load(fh)
net = pingpong or p.network
table = scaling.scaling_table(records, p.strong_nx, p.weak["nx_per_rank"], p.weak["threads"])
params = scaling.fit_model(table, net["latency_s"], net["bandwidth_bytes_per_s"], p.h_over_dp)
params["network_source"] = ("2-rank ping-pong on this machine" if pingpong
                            else "config scaling.network (ping-pong disabled)")
params["weak_n1"] = p.weak["nx_per_rank"]
model = scaling.model_table(params, table, p.extrapolate, p.weak["nx_per_rank"])
table.to_csv(out.runs, index=False)
model.to_csv(out.model, index=False)
with open(out.params, "w") as fh:
    json.dump({"model": params, "pingpong": pingpong}, fh, indent=1)
print(table.to_string())
print(model.to_string())
print(json.dumps(params, indent=1))
