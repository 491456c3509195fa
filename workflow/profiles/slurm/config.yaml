# SLURM profile (snakemake-executor-plugin-slurm, the optional extra `slurm`: pip install -e '.[slurm]'):
#   .venv/bin/snakemake --profile workflow/profiles/slurm --configfile config/thesis.yaml
# Set your account and partition below. (--default-resources on the command line REPLACES this whole list, so
# pass every entry: --default-resources slurm_account=ACC slurm_partition=PART runtime=120 mem_mb_per_cpu=2000
# cpus_per_task=threads.)
# Every job is one sbatch submission: --ntasks from `tasks` (1 unless MPI), --cpus-per-task from cpus_per_task
# (the rule's threads unless the rule sets it), --mem-per-cpu from mem_mb_per_cpu, --time from runtime (min).
# MPI rules run `{resources.mpi} -n {resources.tasks} ...`; here `mpi` is srun (config mpiexec below), which
# starts the job's tasks (ranks) inside the allocation, each with cpus_per_task numba threads. --mpi=pmix: the
# pinned Open MPI 5 (PyPI) speaks PMIx only. A --config on the command line replaces the one below: repeat
# mpiexec="srun --mpi=pmix" there.
# Long runs: a job stopped at its time limit (SIGTERM, then SIGKILL after the cluster's KillWait) checkpoints,
# and the retry (`retries`) resumes it (--resume); so `runtime` is the chunk and retries + 1 the chunk count.
executor: slurm
jobs: 100
latency-wait: 60
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
rerun-triggers: [mtime, params, input, code]  # no software-env: a pinned venv, no conda/container
retries: 1
default-resources:
  slurm_account: "<your_account>"
  slurm_partition: "<your_partition>"
  runtime: 120            # minutes
  mem_mb_per_cpu: 2000
  cpus_per_task: threads  # a Python expression: the job's threads
# the `mpi` resource of every MPI rule (simulate* only when its ranks > 1: a 1-rank run has no `mpi` resource,
# and the plugin would refuse an `mpi` job without `tasks`)
config:
  mpiexec: "srun --mpi=pmix"
set-resources:
  simulate:
    runtime: 720
  simulate_scaling:
    runtime: 60
  mpi_pingpong:
    runtime: 10
  stability_case:
    runtime: 60
