# Local execution profile for a 2-core laptop or CI runner:
#   snakemake --profile workflow/profiles/default [--configfile config/smoke.yaml]
# (the Snakefile sits at the repository root, so Snakemake does not pick this profile up on its own).
# Simulation jobs take `threads_per_run` (config) numba threads each; with cores: 2 and threads_per_run: 1 two
# runs go at once.
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
rerun-triggers: [mtime, params, input, software-env, code]
latency-wait: 5
