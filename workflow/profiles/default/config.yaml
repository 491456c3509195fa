# Local execution profile for a 2-core laptop, a CI runner or a workstation:
#   snakemake --profile workflow/profiles/default [--configfile config/smoke.yaml] [--cores N]
# (the Snakefile sits at the repository root, so Snakemake does not pick this profile up on its own).
# Simulation jobs take `threads_per_run` (config) numba threads each; with cores: 2 and threads_per_run: 1 two
# runs go at once. Scaling jobs reserve scaling.job_cores (2) threads, so each timing run has the machine alone.
# MPI rules (simulate_scaling, mpi_pingpong, and simulate when ranks_per_run > 1) start their ranks with the
# `mpi` resource, which comes from the config key `mpiexec`: by default the pinned install's Open MPI,
#   .venv/bin/mpiexec --oversubscribe --allow-run-as-root
# (--oversubscribe: more ranks than cores is allowed; --allow-run-as-root: Open MPI refuses root otherwise, the
# same as OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1). Another MPI: --config mpiexec="mpirun"
# or, per rule, --set-resources simulate_scaling:mpi="mpirun -host localhost:4".
# rerun-triggers: no software-env (the workflow uses the pinned venv, no conda/container environments).
executor: local
cores: 2
# jobs selected greedily by priority: the default ILP scheduler solves a CBC problem per selection, which held the
# smoke profile's first job back 10 s (145 jobs) and takes CPU from the jobs (fresh clone, 2 cores: 163 s against 181)
scheduler: greedy
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
rerun-triggers: [mtime, params, input, code]
latency-wait: 5
