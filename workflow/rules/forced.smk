# forced.smk: chapter 6, forced turbulence in the box (scene forced_box). Each named run of config forced.runs is
# one `simulate_forced` job and one summary (analysis.forced_summary.run_summary: energies, powers, nu_eff, L~,
# spectra, S2, vorticity fields); Table 6.1 and the figures come from the summaries, the main run first.

FORCED_MPI = FORCED["ranks"] > 1
FORCED_ANALYSIS_PARAMS = {k: FORCED[k] for k in ("window", "cascade_window", "spectrum_average", "structure_time",
                                                  "pressure_time")}


def forced_field_times(name):
    """The configured vorticity-field times and the run's own end (the sweep figures show each run's last field)."""
    return sorted({float(t) for t in FORCED["figure_times"]} | {float(FORCED_RUN_CONFIGS[name]["t_end"])})


rule simulate_forced:
    output:
        FORCED_NC,
    log:
        log_file("simulate_forced", "{frun}/n{n}"),
    benchmark:
        bench_file("simulate_forced", "{frun}/n{n}")
    priority: lambda w: forced_priority(w.frun)
    threads: FORCED["ranks"] * FORCED["threads"]
    resources:
        **(mpi_resources(FORCED["ranks"], FORCED["threads"]) if FORCED_MPI else {}),
    params:
        sets=lambda w: cli_sets(forced_overrides(w.frun)),
        failed=lambda w, output: output[0][: -len(".nc")] + ".failed.nc",
        threads_per_rank=FORCED["threads"],
    shell:
        sphmix_run_shell(FORCED_MPI, "forced_box")


rule analyse_forced_run:
    input:
        run=lambda w: forced_run(w.frun)["path"],
        code=ANALYSIS_CODE,
    output:
        FORCED_SUMMARY,
    log:
        log_file("analyse_forced_run", "{frun}"),
    benchmark:
        bench_file("analyse_forced_run", "{frun}")
    params:
        **FORCED_ANALYSIS_PARAMS,
        spectrum_times=lambda w: forced_spectrum_times(w.frun),
        figure_times=lambda w: forced_field_times(w.frun),
        exit_pairs=FORCED["tracks"]["pairs"],
        exit_region=FORCED["tracks"]["region"],
        exit_p=FORCED["tracks"]["p"],
    script:
        "../scripts/analyse_forced_run.py"


rule table_forced:
    input:
        summaries=[r["summary"] for r in chapter6_runs()],
        code=REPORTS_CODE,
    output:
        csv=report(table_files("forced_table")["csv"],
                   caption="../report/forced_table.rst", category="Forced turbulence"),
        html=table_files("forced_table")["html"],
    log:
        log_file("table_forced"),
    benchmark:
        bench_file("table_forced")
    params:
        names=[r["name"] for r in chapter6_runs()],
        roles=[r["role"] for r in chapter6_runs()],
        paths=[r["path"] for r in chapter6_runs()],
        ladder=[r["name"] for r in chapter6_runs() if r["role"] == "main" or "resolution" in r["sweeps"]],
    script:
        "../scripts/table_forced.py"


rule plot_forced:
    input:
        summaries=[r["summary"] for r in forced_runs_main_first(sweeps=False)],
        code=REPORTS_CODE,
    output:
        **{name.replace("forced_", ""): report(path, caption="../report/forced_figure.rst",
                                                category="Forced turbulence")
           for name, path in FORCED_MAIN_FIGURES.items()},
    log:
        log_file("plot_forced"),
    benchmark:
        bench_file("plot_forced")
    params:
        names=[r["name"] for r in forced_runs_main_first(sweeps=False)],
        periodic=[r["name"] for r in forced_runs("periodic")][:1],
    script:
        "../scripts/plot_forced.py"


rule plot_forced_sweep:
    input:
        summaries=lambda w: [r["summary"] for r in forced_sweep_runs(w.sweep)],
        code=REPORTS_CODE,
    output:
        report(figure_file("forced_sweep_{sweep}"), caption="../report/forced_figure.rst",
               category="Forced turbulence", subcategory="sweeps"),
    log:
        log_file("plot_forced_sweep", "{sweep}"),
    benchmark:
        bench_file("plot_forced_sweep", "{sweep}")
    params:
        labels=lambda w: [r["label"] for r in forced_sweep_runs(w.sweep)],
    script:
        "../scripts/plot_forced_sweep.py"


# ---- Section 6.6: the oscillating box
rule simulate_spinning:
    output:
        SPINNING_NC,
    log:
        log_file("simulate_spinning", "{srun}/n{n}"),
    benchmark:
        bench_file("simulate_spinning", "{srun}/n{n}")
    priority: lambda w: spinning_priority(w.srun)
    threads: FORCED["ranks"] * FORCED["threads"]
    resources:
        **(mpi_resources(FORCED["ranks"], FORCED["threads"]) if FORCED_MPI else {}),
    params:
        sets=lambda w: cli_sets(spinning_overrides(w.srun)),
        failed=lambda w, output: output[0][: -len(".nc")] + ".failed.nc",
        threads_per_rank=FORCED["threads"],
    shell:
        sphmix_run_shell(FORCED_MPI, "spinning_box")


rule analyse_spinning:
    input:
        run=lambda w: next(r["path"] for r in spinning_runs() if r["name"] == w.srun),
        code=ANALYSIS_CODE,
    output:
        SPINNING_SUMMARY,
    log:
        log_file("analyse_spinning", "{srun}"),
    benchmark:
        bench_file("analyse_spinning", "{srun}")
    params:
        window=SPINNING["window"],
        figure_times=SPINNING["figure_times"],
    script:
        "../scripts/analyse_spinning.py"


rule plot_spinning:
    input:
        summaries=[r["summary"] for r in spinning_runs()],
        code=REPORTS_CODE,
    output:
        **{name.replace("spinning_", ""): report(path, caption="../report/forced_figure.rst",
                                                 category="Forced turbulence", subcategory="spinning box")
           for name, path in SPINNING_FIGURES.items()},
    log:
        log_file("plot_spinning"),
    benchmark:
        bench_file("plot_spinning")
    params:
        names=[r["name"] for r in spinning_runs()],
    script:
        "../scripts/plot_spinning.py"
