# SLURM profile (snakemake-executor-plugin-slurm; a cluster user installs it, it is not in the pinned set):
#   .venv/bin/pip install snakemake-executor-plugin-slurm
#   .venv/bin/snakemake --profile workflow/profiles/slurm --configfile config/thesis.yaml
# Set your account and partition below (or on the command line:
#   --default-resources slurm_account=ACC slurm_partition=PART).
# Every job is one sbatch submission: --ntasks from `tasks` (1 unless MPI), --cpus-per-task from cpus_per_task
# (the rule's threads unless the rule sets it), --mem-per-cpu from mem_mb_per_cpu, --time from runtime (min).
# MPI rules run `{resources.mpi} -n {resources.tasks} ...`; here `mpi` is srun, which starts the job's tasks
# (ranks) inside the allocation, each with cpus_per_task numba threads.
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
set-resources:
  simulate:
    mpi: "srun"
    runtime: 720
  simulate_scaling:
    mpi: "srun"
    runtime: 60
  mpi_pingpong:
    mpi: "srun"
    runtime: 10
  stability_case:
    runtime: 60
