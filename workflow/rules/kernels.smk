# kernels.smk: chapter 7, kernels and particle clumping. The forced-box runs are simulate_forced's (chapter 7's own
# runs have role "kernel"); each run the chapter shows gets an R_rho summary (analysis.clumping), the analytic
# kernel figures need no run, the cost per step of each kernel is measured in one process (bench_kernels).


rule analyse_clumping:
    input:
        run=lambda w: forced_run(w.frun)["path"],
        code=ANALYSIS_CODE,
    output:
        KERNEL_SUMMARY,
    log:
        log_file("analyse_clumping", "{frun}"),
    benchmark:
        bench_file("analyse_clumping", "{frun}")
    params:
        from_time=KERNELS["from_time"],
        pairs=KERNELS["pairs"],
        region=KERNELS["region"],
        bins=KERNELS["bins"],
        seed=KERNELS["seed"],
    script:
        "../scripts/analyse_clumping.py"


rule plot_kernel_shapes:
    input:
        code=REPORTS_CODE,
    output:
        **{name.replace("kernels_", ""): report(path, caption="../report/kernels_figure.rst", category="Kernels")
           for name, path in KERNEL_ANALYTIC_FIGURES.items()},
    log:
        log_file("plot_kernel_shapes"),
    benchmark:
        bench_file("plot_kernel_shapes")
    script:
        "../scripts/plot_kernel_shapes.py"


rule plot_kernels:
    input:
        clumping=[r["clumping"] for r in kernel_runs()],
        summaries=[r["summary"] for r in kernel_runs()],
        code=REPORTS_CODE,
    output:
        **{name.replace("kernels_", ""): report(path, caption="../report/kernels_figure.rst", category="Kernels")
           for name, path in KERNEL_RUN_FIGURES.items()},
    log:
        log_file("plot_kernels"),
    benchmark:
        bench_file("plot_kernels")
    params:
        names=[r["name"] for r in kernel_runs()],
        use=kernel_use(),
    script:
        "../scripts/plot_kernels.py"


rule bench_kernels:
    """The cost per step of every run of the chapter's table at one size, one thread, in one process (medians of
    interleaved rounds); it claims 2 cores, so that on a 2-core machine no other job shares it while it times."""
    output:
        KERNEL_BENCH_JSON,
    log:
        log_file("bench_kernels"),
    benchmark:
        bench_file("bench_kernels")
    threads: 2
    params:
        names=[r["name"] for r in kernel_runs()],
        sets=[forced_overrides(r["name"]) for r in kernel_runs()],
        **KERNELS["bench"],
    script:
        "../scripts/bench_kernels.py"


rule table_kernels:
    input:
        clumping=[r["clumping"] for r in kernel_runs()],
        summaries=[r["summary"] for r in kernel_runs()],
        cost=KERNEL_BENCH_JSON,
        code=REPORTS_CODE,
    output:
        csv=report(table_files("kernels_table")["csv"], caption="../report/kernels_table.rst", category="Kernels"),
        html=table_files("kernels_table")["html"],
    log:
        log_file("table_kernels"),
    benchmark:
        bench_file("table_kernels")
    params:
        names=[r["name"] for r in kernel_runs()],
        paths=[r["path"] for r in kernel_runs()],
    script:
        "../scripts/table_kernels.py"
