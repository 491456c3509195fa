"""stability_case: run one stiff or extreme case with `sphmix run` and record what happened. An expected non-zero
exit (2 refused, 3 stopped by a guard) is a result, not a failure: this job always succeeds if it could run."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import json
import os
import subprocess
import sys
import time
from pathlib import Path

log = open(snakemake.log[0], "w")
sys.stderr = sys.stdout = log

p = snakemake.params
spec = dict(p.spec)
out = Path(p.out)
out.parent.mkdir(parents=True, exist_ok=True)
for stale in (out, out.with_name(out.stem + ".failed.nc")):
    stale.unlink(missing_ok=True)
overrides = dict(p.overrides)
sets = list(p.sets)
if "dt_over_cfl" in spec:  # a fixed dt that many times the solver's own Courant limit (2.7.12) at t = 0
    from solver import build

    courant = build(p.scene, overrides).timestep_limits()["courant (2.7.12)"]
    overrides["dt"] = float(spec["dt_over_cfl"]) * courant
    sets += ["--set", f"dt={overrides['dt']!r}"]
    print(f"dt = {spec['dt_over_cfl']} x the Courant limit {courant:.6g} = {overrides['dt']:.6g}", flush=True)
cmd = [p.sphmix, "run", p.scene, *sets, "--out", str(out), "--quiet"]
env = dict(os.environ, NUMBA_NUM_THREADS=str(snakemake.threads), OPENBLAS_NUM_THREADS="1",
           OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
print("$", " ".join(cmd), flush=True)
t0 = time.perf_counter()
try:
    res = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=float(spec.get("timeout_s", 600)))
    code, stderr = res.returncode, res.stderr
except subprocess.TimeoutExpired as exc:
    code, stderr = None, (exc.stderr.decode() if isinstance(exc.stderr, bytes) else (exc.stderr or ""))
wall = time.perf_counter() - t0
print(stderr)
lines = [ln.strip() for ln in stderr.splitlines() if ln.strip()]
message = lines[-1] if lines else ""
outcome = {0: "ran", 2: "refused", 3: "stopped", None: "timeout"}.get(code, f"failed (exit {code})")
if code == 0 and out.exists():
    import xarray as xr

    with xr.open_dataset(out) as ds:
        steps = int(ds.attrs.get("n_steps", -1))
        drho = float(ds["max_density_error"].max()) if "max_density_error" in ds else float("nan")
        t_end = float(ds["time"].values[-1]) if "time" in ds else float("nan")
    message = message or f"finished: t = {t_end:.4g} in {steps} steps, max |rho/rho0 - 1| = {drho:.3g}"
record = {
    "case": snakemake.wildcards.case,
    "description": spec.get("description", ""),
    "scene": p.scene,
    "overrides": overrides,
    "expect": spec["expect"],
    "exit_code": code,
    "outcome": outcome,
    "message": message,
    "wall_time": wall,
    "failed_state_written": out.with_name(out.stem + ".failed.nc").exists(),
}
with open(snakemake.output[0], "w") as fh:
    json.dump(record, fh, indent=1)
print(json.dumps(record, indent=1))
