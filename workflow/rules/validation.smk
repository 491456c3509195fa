# validation.smk: chapter 2 validation study. Every (scene, variant, resolution) of config `validation` is one
# `simulate` job; the analysis tables every run's error (analysis.validation.run_error) and fits convergence
# orders; figures and tables are built from those analysis files only.

VALIDATION_ERRORS = analysis_file("validation_errors.csv")
VALIDATION_ORDERS = analysis_file("validation_orders.csv")
VALIDATION_DETAILS = analysis_file("validation_details.json")


def channel_profiles_nc(scene):
    return analysis_file(f"{scene}_profiles.nc")


CAVITY_CENTRELINE = analysis_file("cavity_centreline.csv")

# figure name -> path, and table name -> {csv, html}, for exactly the scenes this profile runs
VALIDATION_FIGURES = {}
for _scene in SCENES:
    VALIDATION_FIGURES[f"validation_{_scene}_error_vs_resolution"] = figure_file(
        f"validation_{_scene}_error_vs_resolution")
    VALIDATION_FIGURES[f"validation_{_scene}_error_vs_runtime"] = figure_file(f"validation_{_scene}_error_vs_runtime")
if SCENES:
    VALIDATION_FIGURES["validation_error_vs_runtime_panel"] = figure_file("validation_error_vs_runtime_panel")
for _scene in CHANNEL_SCENES:
    VALIDATION_FIGURES[f"validation_{_scene}_profiles"] = figure_file(f"validation_{_scene}_profiles")
if "lid_driven_cavity" in SCENES:
    VALIDATION_FIGURES["validation_cavity_centreline"] = figure_file("validation_cavity_centreline")

VALIDATION_TABLES = {}
if SCENES:
    VALIDATION_TABLES["validation_errors"] = table_files("validation_errors")
    VALIDATION_TABLES["validation_orders"] = table_files("validation_orders")
if "taylor_green" in SCENES:
    VALIDATION_TABLES["taylor_green_decay"] = table_files("taylor_green_decay")
if CHANNEL_SCENES:
    VALIDATION_TABLES["channel_profile_errors"] = table_files("channel_profile_errors")
if "lid_driven_cavity" in SCENES:
    VALIDATION_TABLES["cavity_centreline"] = table_files("cavity_centreline")


rule analyse_validation:
    input:
        runs=[r["path"] for r in validation_runs()],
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
    output:
        CAVITY_CENTRELINE,
    log:
        log_file("extract_cavity_centreline"),
    benchmark:
        bench_file("extract_cavity_centreline")
    params:
        variant=REFERENCE_VARIANT,
        re=TARGETS["cavity_re"],
    script:
        "../scripts/extract_cavity_centreline.py"


rule plot_validation_scene:
    input:
        errors=VALIDATION_ERRORS,
        orders=VALIDATION_ORDERS,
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
