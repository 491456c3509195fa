"""reversibility: inviscid Taylor-Green with a fixed dt, N steps forward, velocities reversed, N steps again;
records how far the particles end from where they started (thesis Sec. 2.7). The experiment is
solver.checks.reversibility (tested in tests/solver/test_solver_conservation.py); this script only passes the
rule's params and writes its record as JSON."""
import json
import os
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821
# thread pinning before numba is imported
os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # noqa: F821
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

from solver.checks import reversibility  # noqa: E402

overrides = dict(snakemake.params.overrides)  # noqa: F821
overrides["viscosity"] = "none"
record = reversibility(overrides, int(snakemake.params.n_steps), dt=float(snakemake.params.dt))  # noqa: F821
with open(snakemake.output[0], "w") as fh:  # noqa: F821
    json.dump(record, fh, indent=1)
print(json.dumps(record, indent=1))
