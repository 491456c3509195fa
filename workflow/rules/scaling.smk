# scaling.smk: parallel scaling of the periodic Taylor-Green lattice (thesis Sec. 2.12, Fig. 2.5). Each run is
# one `sphmix run` of n_steps fixed steps on r ranks x t numba threads; multi-rank runs go through the `mpi`
# resource (config mpiexec locally, srun on SLURM). A 2-rank mpi4py ping-pong measures latency and bandwidth
# for the cost model that extrapolates past the ranks this machine has.


rule simulate_scaling:
    input:
        jit=lambda w: warm_flag("scaling", scaling_overrides(int(w.n))),
    output:
        SCALING_NC,
    log:
        log_file("simulate_scaling", "r{ranks}t{rank_threads}/nx{n}"),
    benchmark:
        bench_file("simulate_scaling", "r{ranks}t{rank_threads}/nx{n}")
    # all the cores the run uses, and at least job_cores: a timing run has the machine to itself
    threads: lambda w: scaling_job_threads(w.ranks, w.rank_threads)
    resources:
        mpi=MPIEXEC,
        tasks=lambda w: int(w.ranks),
        cpus_per_task=lambda w: int(w.rank_threads),
    params:
        sets=lambda w: cli_sets(scaling_overrides(int(w.n))),
        threads_per_rank=lambda w: int(w.rank_threads),
        # 1 rank: a plain run, no launcher (and no MPI start-up in T(1))
        launch=lambda w, resources: f"{resources.mpi} -n {resources.tasks}" if int(w.ranks) > 1 else "",
    shell:
        f"{TIMING_ENV} {{params.launch}} {shlex.quote(SPHMIX)} run taylor_green {{params.sets}}"
        " --out {output} --quiet > {log} 2>&1"


rule mpi_pingpong:
    input:
        script=PINGPONG_SCRIPT,
    output:
        PINGPONG_JSON,
    log:
        log_file("mpi_pingpong"),
    benchmark:
        bench_file("mpi_pingpong")
    threads: max(2, SCALING["job_cores"])
    resources:
        **mpi_resources(2, 1),
    params:
        sizes=" ".join(str(s) for s in SCALING["pingpong"]["sizes"]),
        repeats=SCALING["pingpong"]["repeats"],
        python=shlex.quote(PYTHON),
    shell:
        "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 {resources.mpi} -n {resources.tasks} {params.python} {input.script}"
        " --out {output} --sizes {params.sizes} --repeats {params.repeats} --launcher {resources.mpi:q}"
        " > {log} 2>&1"


rule analyse_scaling:
    input:
        runs=[r["path"] for r in scaling_runs()],
        # Snakemake's record of each run: cpu_time / s says how many cores it really got on a shared machine
        benchmarks=[scaling_bench(r) for r in scaling_runs()],
        pingpong=PINGPONG_JSON if SCALING_ON and SCALING["pingpong"]["enabled"] else [],
        code=ANALYSIS_CODE,
    output:
        runs=SCALING_RUNS_CSV,
        model=SCALING_MODEL_CSV,
        params=SCALING_MODEL_JSON,
    log:
        log_file("analyse_scaling"),
    benchmark:
        bench_file("analyse_scaling")
    params:
        runs=[{**r, "benchmark": scaling_bench(r)} for r in scaling_runs()],
        strong_nx=SCALING["strong"]["nx"],
        weak=SCALING["weak"],
        extrapolate=SCALING["extrapolate_ranks"],
        network=SCALING["network"],
        h_over_dp=SCALING["params"].get("h_over_dp", 1.95),
    script:
        "../scripts/analyse_scaling.py"


rule plot_scaling:
    input:
        runs=SCALING_RUNS_CSV,
        model=SCALING_MODEL_CSV,
        code=REPORTS_CODE,
    output:
        report(figure_file("scaling_speedup"), caption="../report/scaling_speedup.rst", category="Parallel scaling"),
    log:
        log_file("plot_scaling"),
    benchmark:
        bench_file("plot_scaling")
    params:
        targets=TARGETS,
    script:
        "../scripts/plot_scaling.py"


rule tables_scaling:
    input:
        runs=SCALING_RUNS_CSV,
        model=SCALING_MODEL_CSV,
        code=REPORTS_CODE,
    output:
        **{
            f"{name}_{ext}": (
                report(path, caption="../report/scaling_table.rst", category="Parallel scaling")
                if ext == "csv"
                else path
            )
            for name, files in SCALING_TABLES.items()
            for ext, path in files.items()
        },
    log:
        log_file("tables_scaling"),
    benchmark:
        bench_file("tables_scaling")
    script:
        "../scripts/tables_scaling.py"
