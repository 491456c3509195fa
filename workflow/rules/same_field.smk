# same_field.smk: chapter 5 beyond the thesis. One initial velocity field (config same_field.fields: the thesis'
# random field of Sec. 5.2, or an analytic quiet one) is written to a file; the spectral reference solver
# (solver/spectral.py) and every named SPH run (decaying_box with initial_field = that file) start from it; one
# analysis compares them (E/E0, Z/E and the resolved <k^2>, L~, the error at the report times, the observed order
# in n, cost per step); one rule draws the figures, one writes the tables.


rule make_field:
    output:
        SAME_FIELD_NC,
    log:
        log_file("make_field", "{field}"),
    params:
        args=lambda w: " ".join(f"--{k} {shlex.quote(str(v))}" for k, v in SAME["fields"][w.field].items()
                                if k != "kind"),
        kind=lambda w: SAME["fields"][w.field]["kind"],
    shell:
        f"{shlex.quote(SPHMIX)} field {{params.kind}} {{params.args}} --out {{output}} > {{log}} 2>&1"


rule simulate_spectral:
    input:
        field=SAME_FIELD_NC,
    output:
        SAME_SPECTRAL_NC,
    log:
        log_file("simulate_spectral", "{field}/N{modes}"),
    benchmark:
        bench_file("simulate_spectral", "{field}/N{modes}")
    threads: 1
    params:
        re=SAME["re"],
        cfl=SAME["spectral"]["cfl"],
        t_end=lambda w: max(r["t_end"] for r in same_runs() if r["field"] == w.field),
        times=" ".join(str(float(t)) for t in SAME["times"]),
        grid=SAME["spectral"]["grid"],
    shell:
        "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 " + shlex.quote(SPHMIX) + " spectral --field {input.field} "
        "--modes {wildcards.modes} --re {params.re} --cfl {params.cfl} --t-end {params.t_end} "
        "--snapshot-times {params.times} --grid {params.grid} --out {output} > {log} 2>&1"


rule simulate_same_field:
    input:
        field=lambda w: SAME_FIELD_NC.format(field=SAME["runs"][w.sfrun]["field"]),
    output:
        SAME_NC,
    log:
        log_file("simulate_same_field", "{sfrun}/n{n}"),
    benchmark:
        bench_file("simulate_same_field", "{sfrun}/n{n}")
    threads: THREADS
    priority: lambda w: same_priority(w.sfrun)
    params:
        sets=lambda w: cli_sets(same_overrides(w.sfrun)),
        failed=lambda w, output: output[0][: -len(".nc")] + ".failed.nc",
        threads_per_rank=THREADS,
    shell:
        sphmix_run_shell(False, "decaying_box")


rule analyse_same_field:
    input:
        runs=[r["path"] for r in same_runs()],
        spectral=[p for f in same_fields() for p in [f["reference"], *f["checks"]]],
        code=ANALYSIS_CODE,
    output:
        table=SAME_TABLE_CSV,
        series=SAME_SERIES_NC,
    log:
        log_file("analyse_same_field"),
    benchmark:
        bench_file("analyse_same_field")
    params:
        runs=same_runs(),
        fields=same_fields(),
        options=SAME["options"],
        times=SAME["times"],
    script:
        "../scripts/analyse_same_field.py"


rule plot_same_field:
    input:
        table=SAME_TABLE_CSV,
        series=SAME_SERIES_NC,
        spectral=[f["reference"] for f in same_fields()],
        runs=[r["path"] for r in same_runs()],
        code=REPORTS_CODE,
    output:
        **{name.replace("same_field_", ""): report(path, caption="../report/same_field.rst",
                                                     category="Decaying turbulence", subcategory="same field")
           for name, path in SAME_FIGURES.items()},
    log:
        log_file("plot_same_field"),
    benchmark:
        bench_file("plot_same_field")
    params:
        fields=same_fields(),
        highlight=SAME["highlight"],
        times=SAME["times"],
        paths={r["name"]: r["path"] for r in same_runs()},
    script:
        "../scripts/plot_same_field.py"


rule table_same_field:
    input:
        table=SAME_TABLE_CSV,
        code=REPORTS_CODE,
    output:
        csv=report(table_files("same_field")["csv"], caption="../report/same_field.rst", category="Tables"),
        html=table_files("same_field")["html"],
        orders_csv=report(table_files("same_field_orders")["csv"], caption="../report/same_field.rst",
                          category="Tables"),
        orders_html=table_files("same_field_orders")["html"],
    log:
        log_file("table_same_field"),
    benchmark:
        bench_file("table_same_field")
    params:
        times=SAME["times"],
        options=SAME["options"],
    script:
        "../scripts/table_same_field.py"
