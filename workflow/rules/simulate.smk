# simulate.smk: the one rule that turns (study, scene, variant, resolution) into a netCDF run with `sphmix run`.
# Its overrides come from common.smk:run_overrides, which reads the study's entry of the config.


rule simulate:
    output:
        RUN_NC,
    log:
        log_file("simulate", "{study}/{scene}/{variant}/{res}"),
    benchmark:
        bench_file("simulate", "{study}/{scene}/{variant}/{res}")
    threads: THREADS
    params:
        sets=lambda w: cli_sets(run_overrides(w.study, w.scene, w.variant, w.res)),
    shell:
        f"{SIM_ENV} {shlex.quote(SPHMIX)} run {{wildcards.scene}} {{params.sets}} --out {{output}} --quiet"
        " > {log} 2>&1"
