# report.smk: everything -> results/report/index.html. The report folder is self-contained: the figures it shows
# and the CSV tables it links are copied next to it, the stylesheet is inlined, nothing is fetched from the web.

REPORT_FIGURES = {name: f"{REPORT_DIR}/figures/{Path(path).name}" for name, path in VALIDATION_FIGURES.items()}
ALL_TABLES = {**VALIDATION_TABLES, **CHECK_TABLES}
REPORT_TABLES = {name: f"{REPORT_DIR}/tables/{Path(files['csv']).name}" for name, files in ALL_TABLES.items()}

# Snakemake benchmark records of the jobs that run the solver: the per-run wall times of the provenance table
RUN_BENCHMARKS = (
    [bench_file("simulate", f"validation/{r['scene']}/{r['variant']}/{r['res']}") for r in validation_runs()]
    + ([bench_file("simulate", f"conservation/taylor_green/inviscid/{Path(CONSERVATION_NC).stem}")]
       if config["conservation"]["enabled"] else [])
    + ([bench_file("reversibility")] if config["reversibility"]["enabled"] else [])
    + [bench_file("stability_case", c) for c in STABILITY_CASES]
)


rule build_report:
    input:
        figures=list(VALIDATION_FIGURES.values()),
        tables=[f for files in ALL_TABLES.values() for f in files.values()],
        errors=VALIDATION_ERRORS if SCENES else [],
        orders=VALIDATION_ORDERS if SCENES else [],
        details=VALIDATION_DETAILS if SCENES else [],
        reversibility=REVERSIBILITY_JSON if config["reversibility"]["enabled"] else [],
        conservation=CONSERVATION_JSON if config["conservation"]["enabled"] else [],
        stability=STABILITY_RECORDS,
        benchmarks=RUN_BENCHMARKS,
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
        figures=VALIDATION_FIGURES,
        report_figures=REPORT_FIGURES,
        tables=ALL_TABLES,
        report_tables=REPORT_TABLES,
        scenes=SCENES,
        reference_variant=REFERENCE_VARIANT,
    script:
        "../scripts/build_report.py"
