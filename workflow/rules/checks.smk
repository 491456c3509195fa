# checks.smk: properties of the method rather than accuracy: time reversibility of the inviscid leapfrog
# (thesis Sec. 2.7), conservation of momentum and energy (Sec. 2.5.2, 2.9), and how the solver behaves on stiff
# and extreme input (runs, refuses with exit 2, or is stopped by a guard with exit 3).


rule reversibility:
    output:
        REVERSIBILITY_JSON,
    log:
        log_file("reversibility"),
    benchmark:
        bench_file("reversibility")
    threads: THREADS
    params:
        # no viscosity (always) and no particle shifting (unless asked for): the thesis' reversible leapfrog
        overrides={"shifting": 0.0, **config["reversibility"]["params"], "viscosity": "none"},
        dt=config["reversibility"]["dt"],
        n_steps=config["reversibility"]["n_steps"],
    script:
        "../scripts/reversibility.py"


rule analyse_conservation:
    input:
        run=CONSERVATION_NC,
        code=ANALYSIS_CODE,
    output:
        CONSERVATION_JSON,
    log:
        log_file("analyse_conservation"),
    benchmark:
        bench_file("analyse_conservation")
    script:
        "../scripts/analyse_conservation.py"


rule stability_case:
    output:
        STABILITY_JSON,
    log:
        log_file("stability_case", "{case}"),
    benchmark:
        bench_file("stability_case", "{case}")
    threads: THREADS
    params:
        sphmix=SPHMIX,
        scene="taylor_green",
        overrides=lambda w: stability_overrides(w.case),
        sets=lambda w: shlex.split(cli_sets(stability_overrides(w.case))),
        spec=lambda w: STABILITY["cases"][w.case],
        out=lambda w: run_nc("stability", "taylor_green", w.case, res_name("taylor_green", stability_overrides(w.case)["nx"])),
    script:
        "../scripts/stability_case.py"


rule tables_checks:
    input:
        reversibility=REVERSIBILITY_JSON if config["reversibility"]["enabled"] else [],
        conservation=CONSERVATION_JSON if config["conservation"]["enabled"] else [],
        stability=STABILITY_RECORDS,
        code=REPORTS_CODE,
    output:
        **{
            f"{name}_{ext}": (
                report(path, caption="../report/checks_table.rst", category="Checks") if ext == "csv" else path
            )
            for name, files in CHECK_TABLES.items()
            for ext, path in files.items()
        },
    log:
        log_file("tables_checks"),
    benchmark:
        bench_file("tables_checks")
    script:
        "../scripts/tables_checks.py"
