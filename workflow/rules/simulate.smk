# simulate.smk: the one rule that turns (study, scene, variant, resolution) into a netCDF run with `sphmix run`.
# Its overrides come from common.smk:run_overrides, which reads the study's entry of the config.
# With ranks_per_run > 1 the run goes through the `mpi` resource (config mpiexec; srun on SLURM) with that many
# tasks; with 1 it is a plain `sphmix run`, no launcher.

SIM_MPI = RANKS > 1


rule simulate:
    output:
        RUN_NC,
    log:
        log_file("simulate", "{study}/{scene}/{variant}/{res}"),
    benchmark:
        bench_file("simulate", "{study}/{scene}/{variant}/{res}")
    threads: RANKS * THREADS
    resources:
        **(mpi_resources(RANKS, THREADS) if SIM_MPI else {}),
    params:
        sets=lambda w: cli_sets(run_overrides(w.study, w.scene, w.variant, w.res)),
        failed=lambda w, output: output[0][: -len(".nc")] + ".failed.nc",
        threads_per_rank=THREADS,
    # a run a guard stopped (exit 3) keeps its last good state as the output (common.smk: sphmix_run_shell)
    shell:
        sphmix_run_shell(SIM_MPI, "{wildcards.scene}")
