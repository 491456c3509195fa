# report.smk: everything -> results/report/index.html. The report folder is self-contained: the figures it shows
# and the CSV tables it links are copied next to it, the stylesheet is inlined, nothing is fetched from the web.


rule build_report:
    input:
        figures=list(ALL_FIGURES.values()),
        tables=[f for files in ALL_TABLES.values() for f in files.values()],
        errors=VALIDATION_ERRORS if SCENES else [],
        orders=VALIDATION_ORDERS if SCENES else [],
        details=VALIDATION_DETAILS if SCENES else [],
        profiles=[channel_profiles_nc(s) for s in CHANNEL_SCENES],
        centreline=CAVITY_CENTRELINE if "lid_driven_cavity" in SCENES else [],
        reversibility=REVERSIBILITY_JSON if config["reversibility"]["enabled"] else [],
        conservation=CONSERVATION_JSON if config["conservation"]["enabled"] else [],
        stability=STABILITY_RECORDS,
        scaling_runs=SCALING_RUNS_CSV if SCALING_ON else [],
        scaling_model=SCALING_MODEL_CSV if SCALING_ON else [],
        scaling_params=SCALING_MODEL_JSON if SCALING_ON else [],
        decaying_ensemble=DECAYING_ENSEMBLE_NC if DECAYING_ON else [],
        decaying_runs=DECAYING_RUNS_CSV if DECAYING_ON else [],
        decaying_fields=DECAYING_FIELDS_NC if DECAYING_ON else [],
        decaying_accuracy=DECAYING_ACCURACY_NC if DECAYING_ON else [],
        decaying_summaries=[r["summary"] for r in decaying_runs("ensemble")],
        decaying_ensembles=[DECAYING_ENSEMBLE.format(method=m) for m in DECAYING_METHODS],
        anticlump=ANTICLUMP_CSV if ANTICLUMP_ON else [],
        forced_summaries=[r["summary"] for r in forced_runs_main_first()],
        spinning_summaries=[r["summary"] for r in spinning_runs()],
        kernel_clumping=[r["clumping"] for r in kernel_runs()],
        kernel_summaries=[r["summary"] for r in kernel_runs()],
        kernel_cost=KERNEL_BENCH_JSON if KERNELS_ON else [],
        mixer_summaries=[r["summary"] for r in mixer_runs(summarised=True)],
        mixer_reference=MIXER_REFERENCE_NC if MIXER_REFERENCE_ON else [],
        same_field=SAME_TABLE_CSV if SAME_ON else [],
        benchmarks=RUN_BENCHMARKS,
        code=REPORTS_CODE,
    output:
        index=REPORT_INDEX,
        figures=list(REPORT_FIGURES.values()),
        tables=list(REPORT_TABLES.values()),
    log:
        log_file("build_report"),
    benchmark:
        bench_file("build_report")
    params:
        repo=str(REPO),
        profile=PROFILE,
        title=config["report"]["title"],
        targets=TARGETS,
        config=config,
        configfiles=[str(f) for f in workflow.configfiles],
        figures=ALL_FIGURES,
        report_figures=REPORT_FIGURES,
        tables=ALL_TABLES,
        report_tables=REPORT_TABLES,
        scenes=SCENES,
        forced_names=[r["name"] for r in forced_runs_main_first()],
        forced_core=[r["name"] for r in forced_runs_main_first(sweeps=False)],
        spinning_names=[r["name"] for r in spinning_runs()],
        kernel_names=[r["name"] for r in kernel_runs()],
        kernel_use=kernel_use(),
        mixer_runs=mixer_runs(summarised=True),
        same_field={"times": SAME["times"], "highlight": SAME["highlight"], "re": SAME["re"]},
        forced_sweeps={sw: [[r["name"], r["label"]] for r in forced_sweep_runs(sw)] for sw in FORCED_SWEEPS},
        reference_variant=REFERENCE_VARIANT,
        profiles={s: channel_profiles_nc(s) for s in CHANNEL_SCENES},
        # the run files behind the report (simulate, simulate_decaying, simulate_scaling outputs): the provenance
        # section counts those made by another solver (their solver_hash attribute). A param, not an input: the
        # report already depends on them through the analysis files.
        run_files=[r["path"] for r in ledger_runs()] + [r["path"] for r in scaling_runs()],
    script:
        "../scripts/build_report.py"
