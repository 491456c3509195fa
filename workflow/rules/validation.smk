# validation.smk: chapter 2 validation study. Every (scene, variant, resolution) of config `validation` is one
# `simulate` job; the analysis tables every run's error (analysis.validation_errors.run_error) and fits convergence
# orders; figures and tables are built from those analysis files only.


rule analyse_validation:
    input:
        runs=[r["path"] for r in validation_runs()],
        code=ANALYSIS_CODE,
    output:
        errors=VALIDATION_ERRORS,
        orders=VALIDATION_ORDERS,
        details=VALIDATION_DETAILS,
    log:
        log_file("analyse_validation"),
    benchmark:
        bench_file("analyse_validation")
    params:
        runs=validation_runs(),
    script:
        "../scripts/analyse_validation.py"


rule extract_channel_profiles:
    input:
        run=lambda w: reference_run(w.scene),
        code=ANALYSIS_CODE,
    output:
        analysis_file("{scene}_profiles.nc"),
    log:
        log_file("extract_channel_profiles", "{scene}"),
    benchmark:
        bench_file("extract_channel_profiles", "{scene}")
    wildcard_constraints:
        scene="couette|poiseuille",
    params:
        variant=REFERENCE_VARIANT,
    script:
        "../scripts/extract_channel_profiles.py"


rule extract_cavity_centreline:
    input:
        run=reference_run("lid_driven_cavity") if "lid_driven_cavity" in SCENES else [],
        code=ANALYSIS_CODE,
    output:
        CAVITY_CENTRELINE,
    log:
        log_file("extract_cavity_centreline"),
    benchmark:
        bench_file("extract_cavity_centreline")
    params:
        variant=REFERENCE_VARIANT,
    script:
        "../scripts/extract_cavity_centreline.py"


rule plot_validation_scene:
    input:
        errors=VALIDATION_ERRORS,
        orders=VALIDATION_ORDERS,
        code=REPORTS_CODE,
    output:
        resolution=report(
            figure_file("validation_{scene}_error_vs_resolution"),
            caption="../report/error_vs_resolution.rst",
            category="Validation",
            subcategory="{scene}",
        ),
        runtime=report(
            figure_file("validation_{scene}_error_vs_runtime"),
            caption="../report/error_vs_runtime.rst",
            category="Validation",
            subcategory="{scene}",
        ),
    log:
        log_file("plot_validation_scene", "{scene}"),
    benchmark:
        bench_file("plot_validation_scene", "{scene}")
    script:
        "../scripts/plot_validation_scene.py"


rule plot_runtime_panel:
    input:
        errors=VALIDATION_ERRORS,
        code=REPORTS_CODE,
    output:
        report(
            figure_file("validation_error_vs_runtime_panel"),
            caption="../report/error_vs_runtime_panel.rst",
            category="Validation",
            subcategory="all scenes",
        ),
    log:
        log_file("plot_runtime_panel"),
    benchmark:
        bench_file("plot_runtime_panel")
    params:
        scenes=SCENES,
    script:
        "../scripts/plot_runtime_panel.py"


rule plot_channel_profiles:
    input:
        profiles=analysis_file("{scene}_profiles.nc"),
        code=REPORTS_CODE,
    output:
        report(
            figure_file("validation_{scene}_profiles"),
            caption="../report/channel_profiles.rst",
            category="Validation",
            subcategory="{scene}",
        ),
    log:
        log_file("plot_channel_profiles", "{scene}"),
    benchmark:
        bench_file("plot_channel_profiles", "{scene}")
    wildcard_constraints:
        scene="couette|poiseuille",
    script:
        "../scripts/plot_channel_profiles.py"


rule plot_cavity_centreline:
    input:
        centreline=CAVITY_CENTRELINE,
        code=REPORTS_CODE,
    output:
        report(
            figure_file("validation_cavity_centreline"),
            caption="../report/cavity_centreline.rst",
            category="Validation",
            subcategory="lid_driven_cavity",
        ),
    log:
        log_file("plot_cavity_centreline"),
    benchmark:
        bench_file("plot_cavity_centreline")
    script:
        "../scripts/plot_cavity_centreline.py"


rule tables_validation:
    input:
        errors=VALIDATION_ERRORS,
        orders=VALIDATION_ORDERS,
        details=VALIDATION_DETAILS,
        code=REPORTS_CODE,
    output:
        **{
            f"{name}_{ext}": (
                report(path, caption="../report/validation_table.rst", category="Tables")
                if ext == "csv"
                else path
            )
            for name, files in VALIDATION_TABLES.items()
            if name != "cavity_centreline"
            for ext, path in files.items()
        },
    log:
        log_file("tables_validation"),
    benchmark:
        bench_file("tables_validation")
    params:
        targets=TARGETS,
        reference_variant=REFERENCE_VARIANT,
    script:
        "../scripts/tables_validation.py"


rule table_cavity_centreline:
    input:
        centreline=CAVITY_CENTRELINE,
        code=REPORTS_CODE,
    output:
        csv=report(
            table_files("cavity_centreline")["csv"], caption="../report/validation_table.rst", category="Tables"
        ),
        html=table_files("cavity_centreline")["html"],
    log:
        log_file("table_cavity_centreline"),
    benchmark:
        bench_file("table_cavity_centreline")
    params:
        targets=TARGETS,
    script:
        "../scripts/table_cavity_centreline.py"



# ---- Taylor-Green error budget: each budget variant's runs rebuilt at t = 0 (solver.build with the run's
# resolved config) for the instantaneous viscous decay rate, full and with the linear signal velocity
rule analyse_tg_budget:
    input:
        runs=[r["path"] for v in BUDGET_VARIANTS for r in validation_runs("taylor_green", v)],
        code=ANALYSIS_CODE,
    output:
        TG_BUDGET_CSV,
    log:
        log_file("analyse_tg_budget"),
    benchmark:
        bench_file("analyse_tg_budget")
    threads: THREADS
    params:
        runs=[r for v in BUDGET_VARIANTS for r in validation_runs("taylor_green", v)],
    script:
        "../scripts/analyse_tg_budget.py"


rule table_tg_budget:
    input:
        budget=TG_BUDGET_CSV,
        code=REPORTS_CODE,
    output:
        csv=report(table_files("taylor_green_budget")["csv"], caption="../report/validation_table.rst",
                   category="Tables"),
        html=table_files("taylor_green_budget")["html"],
    log:
        log_file("table_tg_budget"),
    benchmark:
        bench_file("table_tg_budget")
    script:
        "../scripts/table_tg_budget.py"


# ---- anti-clumping comparison (Sec. 2.10): clumping of the final snapshot of each case
rule analyse_anticlump:
    input:
        runs=[r["path"] for r in anticlump_runs()],
        code=ANALYSIS_CODE,
    output:
        csv=ANTICLUMP_CSV,
        nc=ANTICLUMP_NC,
    log:
        log_file("analyse_anticlump"),
    benchmark:
        bench_file("analyse_anticlump")
    params:
        cases=ANTICLUMP_CASES,
        reference_case=ANTICLUMP["reference_case"],
        close_distance=ANTICLUMP["close_distance"],
    script:
        "../scripts/analyse_anticlump.py"


rule plot_anticlump:
    input:
        nc=ANTICLUMP_NC,
        csv=ANTICLUMP_CSV,
        code=REPORTS_CODE,
    output:
        report(figure_file("anticlump_particles"), caption="../report/anticlump.rst", category="Validation",
               subcategory="anti-clumping"),
    log:
        log_file("plot_anticlump"),
    benchmark:
        bench_file("plot_anticlump")
    script:
        "../scripts/plot_anticlump.py"


rule table_anticlump:
    input:
        csv=ANTICLUMP_CSV,
        code=REPORTS_CODE,
    output:
        csv=report(table_files("anticlump")["csv"], caption="../report/anticlump.rst", category="Tables"),
        html=table_files("anticlump")["html"],
    log:
        log_file("table_anticlump"),
    benchmark:
        bench_file("table_anticlump")
    script:
        "../scripts/table_anticlump.py"


# ---- energy ledger (Sec. 2.9) of every run: validation, conservation, anti-clumping and chapter 5
rule analyse_energy_ledger:
    input:
        runs=[r["path"] for r in ledger_runs()],
        code=ANALYSIS_CODE,
    output:
        ENERGY_LEDGER_CSV,
    log:
        log_file("analyse_energy_ledger"),
    benchmark:
        bench_file("analyse_energy_ledger")
    params:
        runs=ledger_runs(),
    script:
        "../scripts/analyse_energy_ledger.py"


rule table_energy_ledger:
    input:
        ledger=ENERGY_LEDGER_CSV,
        code=REPORTS_CODE,
    output:
        csv=report(table_files("energy_ledger")["csv"], caption="../report/energy_ledger.rst", category="Tables"),
        html=table_files("energy_ledger")["html"],
    log:
        log_file("table_energy_ledger"),
    benchmark:
        bench_file("table_energy_ledger")
    params:
        tolerance=TARGETS["energy_residual_rel"],
        non_physical=TARGETS["non_physical_rel"],
    script:
        "../scripts/table_energy_ledger.py"
