# Local execution profile (a 2-core laptop, CI runner or workstation):
#   snakemake --profile workflow/profiles/local [--configfile config/smoke.yaml]
# MPI rules (simulate_scaling, mpi_pingpong, and simulate when ranks_per_run > 1) start their ranks with the
# `mpi` resource, which comes from the config key `mpiexec`: by default the pinned install's Open MPI,
#   .venv/bin/mpiexec --oversubscribe --allow-run-as-root
# (--oversubscribe: more ranks than cores is allowed; --allow-run-as-root: Open MPI refuses root otherwise, the
# same as OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1). Another MPI: --config mpiexec="mpirun"
# or, per rule, --set-resources simulate_scaling:mpi="mpirun -host localhost:4".
# Scaling jobs reserve scaling.job_cores (2) threads, so with cores: 2 each timing run has the machine alone.
executor: local
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
rerun-triggers: [mtime, params, input, software-env, code]
latency-wait: 5
