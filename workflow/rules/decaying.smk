# decaying.smk: chapter 5, decaying turbulence in the no-slip box. Every (method, seed, n, h/dp, t_end) is one
# `simulate_decaying` job; each run is summarised on its own (E/E(0), L~ in both conventions, <k^2>, spectra,
# spin-up class, crossing times, fits), then each preset's ensemble; figures come from the decaying.method
# (thesis) ensemble, the comparison table puts both presets side by side. Runs with decaying.ranks > 1 go
# through the `mpi` resource like the other MPI rules.

DECAYING_MPI = DECAYING["ranks"] > 1
_DEC_SPIN = DECAYING["spin_up"]
DECAYING_ANALYSIS_PARAMS = {
    "spectrum_times": DECAYING["spectrum_times"], "strong_level": _DEC_SPIN["strong_level"],
    "strong_by": _DEC_SPIN["strong_by"], "none_level": _DEC_SPIN["none_level"],
    "energy_level": DECAYING["energy_level"],
}


def decaying_summaries(role, method=None):
    return [r["summary"] for r in decaying_runs(role, method)]


rule simulate_decaying:
    output:
        DECAYING_NC,
    log:
        log_file("simulate_decaying", "{method}/{dvariant}/n{n}"),
    benchmark:
        bench_file("simulate_decaying", "{method}/{dvariant}/n{n}")
    priority: lambda w: decaying_priority(w.method, w.dvariant, w.n)
    threads: DECAYING["ranks"] * DECAYING["threads"]
    resources:
        **(mpi_resources(DECAYING["ranks"], DECAYING["threads"]) if DECAYING_MPI else {}),
    params:
        sets=lambda w: cli_sets(decaying_overrides(w.method, w.dvariant, w.n)),
        failed=lambda w, output: output[0][: -len(".nc")] + ".failed.nc",
        threads_per_rank=DECAYING["threads"],
    # as in simulate: a run a guard stopped (exit 3) keeps its last good state and the report says so
    shell:
        sphmix_run_shell(DECAYING_MPI, "decaying_box")


rule analyse_decaying_run:
    input:
        run=DECAYING_NC,
        code=ANALYSIS_CODE,
    output:
        DECAYING_SUMMARY,
    log:
        log_file("analyse_decaying_run", "{method}/{dvariant}/n{n}"),
    benchmark:
        bench_file("analyse_decaying_run", "{method}/{dvariant}/n{n}")
    params:
        **DECAYING_ANALYSIS_PARAMS,
    script:
        "../scripts/analyse_decaying_run.py"


rule analyse_decaying_ensemble:
    input:
        summaries=lambda w: decaying_summaries("ensemble", w.method),
        code=ANALYSIS_CODE,
    output:
        ensemble=DECAYING_ENSEMBLE,
        runs=DECAYING_RUNS,
    log:
        log_file("analyse_decaying_ensemble", "{method}"),
    benchmark:
        bench_file("analyse_decaying_ensemble", "{method}")
    script:
        "../scripts/analyse_decaying_ensemble.py"


rule extract_decaying_fields:
    input:
        runs_csv=DECAYING_RUNS_CSV,
        runs=[r["path"] for r in decaying_runs("ensemble")],
        code=ANALYSIS_CODE,
    output:
        DECAYING_FIELDS_NC,
    log:
        log_file("extract_decaying_fields"),
    benchmark:
        bench_file("extract_decaying_fields")
    params:
        seeds=[r["seed"] for r in decaying_runs("ensemble")],
        figure_times=DECAYING["figure_times"],
    script:
        "../scripts/extract_decaying_fields.py"


rule decaying_spectrum_accuracy:
    input:
        run=spectrum_accuracy_run(),
        code=ANALYSIS_CODE,
    output:
        DECAYING_ACCURACY_NC,
    log:
        log_file("decaying_spectrum_accuracy"),
    benchmark:
        bench_file("decaying_spectrum_accuracy")
    params:
        time=DECAYING["accuracy_time"],
        tol=DECAYING["accuracy_tol"],
    script:
        "../scripts/decaying_spectrum_accuracy.py"


rule plot_decaying_fields:
    input:
        fields=DECAYING_FIELDS_NC,
        code=REPORTS_CODE,
    output:
        initial=report(figure_file("decaying_initial_field"), caption="../report/decaying_figure.rst",
                       category="Decaying turbulence", subcategory="fields"),
        strong=report(figure_file("decaying_vorticity_strong"), caption="../report/decaying_figure.rst",
                      category="Decaying turbulence", subcategory="fields"),
        weak=report(figure_file("decaying_vorticity_weak"), caption="../report/decaying_figure.rst",
                    category="Decaying turbulence", subcategory="fields"),
    log:
        log_file("plot_decaying_fields"),
    benchmark:
        bench_file("plot_decaying_fields")
    script:
        "../scripts/plot_decaying_fields.py"


rule plot_decaying_ensemble:
    input:
        summaries=decaying_summaries("ensemble"),
        ensemble=DECAYING_ENSEMBLE_NC,
        accuracy=DECAYING_ACCURACY_NC,
        code=REPORTS_CODE,
    output:
        angular_momentum=report(figure_file("decaying_angular_momentum"), caption="../report/decaying_figure.rst",
                                category="Decaying turbulence", subcategory="ensemble"),
        energy=report(figure_file("decaying_energy"), caption="../report/decaying_figure.rst",
                      category="Decaying turbulence", subcategory="ensemble"),
        k2=report(figure_file("decaying_k2"), caption="../report/decaying_figure.rst",
                  category="Decaying turbulence", subcategory="ensemble"),
        spectra=report(figure_file("decaying_spectra"), caption="../report/decaying_figure.rst",
                       category="Decaying turbulence", subcategory="ensemble"),
        accuracy=report(figure_file("decaying_spectrum_accuracy"), caption="../report/decaying_figure.rst",
                        category="Decaying turbulence", subcategory="SPH Fourier transform"),
    log:
        log_file("plot_decaying_ensemble"),
    benchmark:
        bench_file("plot_decaying_ensemble")
    script:
        "../scripts/plot_decaying_ensemble.py"


rule plot_decaying_convergence:
    input:
        resolution=decaying_summaries("resolution"),
        h_over_dp=decaying_summaries("h_over_dp"),
        code=REPORTS_CODE,
    output:
        resolution=report(figure_file("decaying_convergence_resolution"), caption="../report/decaying_figure.rst",
                          category="Decaying turbulence", subcategory="convergence"),
        h_over_dp=report(figure_file("decaying_convergence_h_over_dp"), caption="../report/decaying_figure.rst",
                         category="Decaying turbulence", subcategory="convergence"),
    log:
        log_file("plot_decaying_convergence"),
    benchmark:
        bench_file("plot_decaying_convergence")
    script:
        "../scripts/plot_decaying_convergence.py"


rule tables_decaying:
    input:
        ensembles=[DECAYING_ENSEMBLE.format(method=m) for m in DECAYING_METHODS],
        runs=[DECAYING_RUNS.format(method=m) for m in DECAYING_METHODS],
        accuracy=DECAYING_ACCURACY_NC,
        resolution=decaying_summaries("resolution"),
        h_over_dp=decaying_summaries("h_over_dp"),
        code=REPORTS_CODE,
    output:
        **{
            f"{name}_{ext}": (
                report(path, caption="../report/decaying_table.rst", category="Tables") if ext == "csv" else path
            )
            for name, files in DECAYING_TABLES.items()
            for ext, path in files.items()
        },
    log:
        log_file("tables_decaying"),
    benchmark:
        bench_file("tables_decaying")
    params:
        methods=DECAYING_METHODS,
    script:
        "../scripts/tables_decaying.py"
