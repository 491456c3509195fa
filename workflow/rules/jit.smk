# jit.smk: numba's cache warmed before the runs that would otherwise compile it all at once. A solver variant
# compiles on its first run (10-30 s) and loads from the cache in every later one. Two families start their runs
# together: the twin-cam runs (the longest first, by priority: at the start of the smoke DAG both cores compiled the
# same variant, 24 s each) and the scaling study's timing runs (each holds the whole machine, so its compile held
# both cores for 30-36 s at the end of the smoke DAG). For each distinct compile group of those runs one single-core
# job runs the variant at toy size (one step) first, at top priority; the runs take its flag as ancient() input, so
# warming never makes a finished run out of date. A warm run that fails only writes its log.

# the keys that choose which compiled loops a run needs (the pair loops' features are compile-time constants,
# solver/rates.specialised; the kernel and the viscosity form are run-time codes); the rest only change numbers
JIT_KEYS = ("method", "boundary", "smoothing_length", "anticlump", "shifting", "mean_density", "omega_correction",
            "reinit_every")
JIT_FLAGS = ("anticlump", "shifting", "reinit_every")  # only whether they are on matters
WARM_FLAG = "results/runs/jit/{family}_{index}.done"


def warm_groups(scene, runs, size, env):
    """The distinct compile groups of `runs` (a list of override dicts): [(scene, warm-run overrides, env)]."""
    groups = {}
    for overrides in runs:
        keys = {k: overrides[k] for k in JIT_KEYS if k in overrides}
        key = json.dumps({k: (bool(v) if k in JIT_FLAGS else v) for k, v in keys.items()}, sort_keys=True)
        groups.setdefault(key, (scene, {**keys, **size, "t_end": 1e-9}, env))
    return list(groups.values())


WARM = {
    "mixer": warm_groups("twin_cam", [mixer_overrides(r["name"]) for r in mixer_runs()], {"n_across": 40},
                         SIM_ENV.replace("{threads}", "1")),
    "scaling": warm_groups("taylor_green", [scaling_overrides(r["nx"]) for r in scaling_runs()][:1], {"nx": 12},
                           TIMING_ENV.replace("{params.threads_per_rank}", "1")),
}


def warm_flag(family, overrides):
    """The flag of the warm job of the group a run with these overrides belongs to ([] when none matches)."""
    keys = {k: overrides[k] for k in JIT_KEYS if k in overrides}
    for i, (_, sets, _) in enumerate(WARM[family]):
        if {k: v for k, v in sets.items() if k in JIT_KEYS} == keys:
            return ancient(WARM_FLAG.format(family=family, index=i))
    return []


rule warm_jit:
    output:
        touch(WARM_FLAG),
    log:
        log_file("warm_jit", "{family}_{index}"),
    wildcard_constraints:
        family="mixer|scaling",
        index=r"\d+",
    priority: WARM_PRIORITY
    params:
        env=lambda w: WARM[w.family][int(w.index)][2],
        scene=lambda w: WARM[w.family][int(w.index)][0],
        sets=lambda w: cli_sets(WARM[w.family][int(w.index)][1]),
    shell:
        f"d=$(mktemp -d); {{params.env}} {shlex.quote(SPHMIX)} run {{params.scene}} {{params.sets}} --out $d/warm.nc"
        " --quiet > {log} 2>&1 || echo 'warm run failed: its runs compile for themselves' >> {log}; rm -rf $d"
