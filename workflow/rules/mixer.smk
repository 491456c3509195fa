# mixer.smk: chapter 3, viscous mixing in the twin-cam mixer. Each named run (config mixer.runs) is one twin_cam
# simulation; its summary holds the t = 0 colourings, the positions at the figure times, the FTLE fields and their
# ridges, and the mixing measure (analysis.twin_cam.mixer_summary); one rule draws every figure, one the table.


rule simulate_mixer:
    input:
        jit=lambda w: warm_flag("mixer", mixer_overrides(w.mrun)),
    output:
        MIXER_NC,
    log:
        log_file("simulate_mixer", "{mrun}/n{n}"),
    benchmark:
        bench_file("simulate_mixer", "{mrun}/n{n}")
    threads: THREADS
    priority: lambda w: mixer_priority(w.mrun)
    params:
        sets=lambda w: cli_sets(mixer_overrides(w.mrun)),
        failed=lambda w, output: output[0][: -len(".nc")] + ".failed.nc",
        threads_per_rank=THREADS,
    shell:
        sphmix_run_shell(False, "twin_cam")


rule analyse_mixer:
    input:
        run=lambda w: mixer_run(w.mrun)["path"],
        code=ANALYSIS_CODE,
    output:
        MIXER_SUMMARY,
    log:
        log_file("analyse_mixer", "{mrun}"),
    benchmark:
        bench_file("analyse_mixer", "{mrun}")
    params:
        role=lambda w: mixer_run(w.mrun)["role"],
        figure_times=MIXER["figure_times"],
        ftle=MIXER["ftle"],
        colourings=MIXER["colourings"],
        mixing_lengths=MIXER["mixing_lengths"],
        map_length=MIXER["map_length"],
        map_time=MIXER["map_time"],
        counter_time=MIXER["counter_time"],
        plateau_fraction=MIXER["plateau_fraction"],
        slope_window=MIXER["slope_window"],
        ceiling_seed=MIXER["ceiling_seed"],
        min_length_dp=MIXER["min_length_dp"],
    script:
        "../scripts/analyse_mixer.py"


rule mixer_reference:
    input:
        runs=[mixer_run(n)["path"] for n in MIXER_REFERENCE.get("runs", [])],
        main=[r["path"] for r in mixer_runs("main")],
        code=ANALYSIS_CODE,
    output:
        MIXER_REFERENCE_NC,
    log:
        log_file("mixer_reference"),
    benchmark:
        bench_file("mixer_reference")
    params:
        names=MIXER_REFERENCE.get("runs", []),
        pairs=MIXER_REFERENCE.get("pairs", []),
        settings={k: MIXER_REFERENCE.get(k) for k in ("h", "n_angles", "dt", "background_every")},
        poincare={"n_periods": MIXER_REFERENCE.get("poincare_periods"),
                  "spacing": MIXER_REFERENCE.get("poincare_spacing")},
        colourings=MIXER["colourings"],
        figure_times=MIXER["figure_times"],
        manifold_times=MIXER["ftle"]["times"],
    script:
        "../scripts/mixer_reference.py"


rule plot_mixer:
    input:
        summaries=[r["summary"] for r in mixer_runs(summarised=True)],
        reference=MIXER_REFERENCE_NC if MIXER_REFERENCE_ON else [],
        code=REPORTS_CODE,
    output:
        **{name.replace("mixer_", ""): report(path, caption="../report/mixer_figure.rst", category="Twin-cam mixer")
           for name, path in MIXER_FIGURES.items()},
    log:
        log_file("plot_mixer"),
    benchmark:
        bench_file("plot_mixer")
    params:
        runs=mixer_runs(summarised=True),
    script:
        "../scripts/plot_mixer.py"


rule table_mixer:
    input:
        summaries=[r["summary"] for r in mixer_runs(summarised=True)],
        reference=MIXER_REFERENCE_NC if MIXER_REFERENCE_ON else [],
        code=REPORTS_CODE,
    output:
        csv=report(table_files("mixer_table")["csv"], caption="../report/mixer_table.rst", category="Twin-cam mixer"),
        html=table_files("mixer_table")["html"],
        mixing_csv=report(table_files("mixer_mixing")["csv"], caption="../report/mixer_table.rst",
                          category="Twin-cam mixer"),
        mixing_html=table_files("mixer_mixing")["html"],
        verdicts_csv=report(table_files("mixer_verdicts")["csv"], caption="../report/mixer_table.rst",
                            category="Twin-cam mixer"),
        verdicts_html=table_files("mixer_verdicts")["html"],
        settings_csv=report(table_files("mixer_settings")["csv"], caption="../report/mixer_table.rst",
                            category="Twin-cam mixer"),
        settings_html=table_files("mixer_settings")["html"],
        **({"transport_csv": report(table_files("mixer_transport")["csv"], caption="../report/mixer_table.rst",
                                    category="Twin-cam mixer"),
            "transport_html": table_files("mixer_transport")["html"]} if MIXER_REFERENCE_ON else {}),
    log:
        log_file("table_mixer"),
    benchmark:
        bench_file("table_mixer")
    params:
        runs=mixer_runs(summarised=True),
    script:
        "../scripts/table_mixer.py"
