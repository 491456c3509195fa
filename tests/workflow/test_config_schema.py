"""The config is validated before anything runs: a wrong key or value stops Snakemake with exit status 2 and ONE
line naming the key and what is allowed (no traceback); every profile dry-runs."""
import functools
import re
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]

PROFILES = ["config.yaml", "smoke.yaml", "thesis.yaml", "workstation.yaml"]


def load(name="smoke.yaml"):
    return yaml.safe_load((REPO / "config" / name).read_text())


def write(tmp_path, cfg):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


# What Snakemake 9 itself prints when common.smk stops on a config error (measured with 9.27.1 for every case
# below): NOTHING on stderr, since the workflow exits while the Snakefile is parsed, before Snakemake logs anything.
# On stdout it prints one line, and only with --config: "Config file <path> is extended by additional config
# specified via the command line." That exact line is the only one tolerated besides ours; stderr is not filtered.
SNAKEMAKE_STDOUT = [re.compile(r"Config file .+ is extended by additional config specified via the command line\.")]


def assert_one_line_error(res, *needles):
    """Exit status 2, and the WHOLE stderr is one line, ours ("sphmix: config error in <files>: <key>: ..."),
    containing every needle; stdout holds nothing but Snakemake's own known lines."""
    assert res.returncode == 2, (res.returncode, res.stderr[-3000:])
    lines = res.stderr.splitlines()
    assert len(lines) == 1 and res.stderr == lines[0] + "\n", res.stderr
    line = lines[0]
    assert line.startswith("sphmix: config error in "), line
    other = [ln for ln in res.stdout.splitlines() if ln.strip() and not any(p.fullmatch(ln) for p in SNAKEMAKE_STDOUT)]
    assert other == [], res.stdout
    for needle in needles:
        assert needle in line, (needle, line)
    return line


def _wrong_key(cfg):
    cfg["validation"]["scenes"]["taylor_green"]["params"]["ree"] = 100


def _wrong_top_key(cfg):
    cfg["threads"] = 2


def _wrong_enum(cfg):
    cfg["validation"]["variants"]["signal"]["viscosity"] = "moris"


def _wrong_method(cfg):
    cfg["validation"]["variants"]["thesis"]["method"] = "robinson"


def _variant_resolutions_unknown(cfg):
    cfg["validation"]["scenes"]["couette"]["variant_resolutions"] = {"signal": [6]}  # couette runs baseline, thesis


def _budget_unknown_variant(cfg):
    cfg["validation"]["budget"]["variants"] = ["baseline", "nope"]


def _anticlump_reference(cfg):
    cfg["anticlump"]["reference_case"] = "off"


def _anticlump_nx_in_case(cfg):
    cfg["anticlump"]["cases"] = {"none": {"anticlump": 0.0, "nx": 30}}


def _anticlump_bad_form(cfg):
    cfg["anticlump"]["cases"] = {"none": {"anticlump_form": "robinson"}}


def _decaying_same_methods(cfg):
    cfg["decaying"]["compare"]["method"] = "thesis"


def _decaying_method_in_params(cfg):
    cfg["decaying"]["params"] = {"method": "sphmix"}


def _ledger_tolerance(cfg):
    cfg["targets"] = {"energy_residual_rel": 0}


def _wrong_type(cfg):
    cfg["validation"]["scenes"]["couette"]["resolutions"] = [6, "eight"]


def _wrong_range(cfg):
    cfg["threads_per_run"] = 0


def _unknown_variant(cfg):
    cfg["validation"]["scenes"]["lid_driven_cavity"]["variants"] = ["baseline", "nope"]


def _missing_resolutions(cfg):
    del cfg["validation"]["scenes"]["poiseuille"]["resolutions"]


def _resolution_in_params(cfg):
    cfg["validation"]["scenes"]["taylor_green"]["params"]["nx"] = 30


def _bad_expect(cfg):
    cfg["stability"]["cases"]["re_1e6"]["expect"] = "crashed"


def _cavity_re(cfg):
    cfg["validation"]["scenes"]["lid_driven_cavity"]["params"]["re"] = 400


def _scaling_unknown_key(cfg):
    cfg["scaling"]["strong"]["nxx"] = 700


def _scaling_ranks_zero(cfg):
    cfg["scaling"]["strong"]["runs"] = [{"ranks": 1, "threads": 1}, {"ranks": 0, "threads": 1}]


def _scaling_no_baseline(cfg):
    cfg["scaling"]["strong"]["runs"] = [{"ranks": 1, "threads": 2}]


def _scaling_duplicate_layout(cfg):
    cfg["scaling"]["strong"]["runs"] = [{"ranks": 1}, {"ranks": 1, "threads": 1}]


def _scaling_nx_in_params(cfg):
    cfg["scaling"]["params"] = {"nx": 100}


def _scaling_weak_without_1(cfg):
    cfg["scaling"]["weak"]["ranks"] = [2, 4]


def _scaling_steps(cfg):
    cfg["scaling"]["n_steps"] = 2


def _ranks_per_run(cfg):
    cfg["ranks_per_run"] = 0


def _mpiexec_empty(cfg):
    cfg["mpiexec"] = ""


def _scaling_target(cfg):
    cfg["targets"] = {"scaling_speedup_2ranks": -1}


def _decaying_n_in_params(cfg):
    cfg["decaying"]["params"] = {"n": 30}


def _decaying_bad_key(cfg):
    cfg["decaying"]["seedz"] = [0]


def _decaying_bad_hdp(cfg):
    cfg["decaying"]["convergence"]["h_over_dp"] = [0.2]


def _decaying_tiny_fixed_h(cfg):
    cfg["decaying"]["convergence"]["h"] = 1.0


def _forced_n_in_params(cfg):
    cfg["forced"]["params"] = {"n": 30}


def _forced_t_end_in_overrides(cfg):
    cfg["forced"]["runs"]["periodic"]["overrides"]["t_end"] = 3


def _forced_without_main(cfg):
    del cfg["forced"]["runs"]["main"]


def _forced_window_reversed(cfg):
    cfg["forced"]["window"] = [0.6, 0.2]


def _forced_bad_role(cfg):
    cfg["forced"]["runs"]["main"]["role"] = "primary"


def _forced_bad_key(cfg):
    cfg["forced"]["runs"]["main"]["overrides"] = {"forcing_mode": "full"}


CASES = {
    "forced n in params": (_forced_n_in_params, ["forced.params.n", "set per run"]),
    "forced t_end in a run's overrides": (_forced_t_end_in_overrides, ["forced.runs.periodic.overrides.t_end",
                                                                      "set by the run's own keys"]),
    "forced without a main run": (_forced_without_main, ["forced.runs", "role main"]),
    "forced window reversed": (_forced_window_reversed, ["forced.window", "start < end"]),
    "forced role": (_forced_bad_role, ["forced.runs.main.role", "'primary'", "main, compare, periodic"]),
    "forced unknown scene key": (_forced_bad_key, ["forced.runs.main.overrides.forcing_mode", "unknown key",
                                                   "forcing_modes"]),
    "scaling unknown key": (_scaling_unknown_key, ["scaling.strong.nxx", "unknown key", "nx, runs"]),
    "scaling ranks 0": (_scaling_ranks_zero, ["scaling.strong.runs[1].ranks", ">= 1"]),
    "scaling without baseline": (_scaling_no_baseline, ["scaling.strong.runs", "ranks: 1, threads: 1"]),
    "scaling duplicate layout": (_scaling_duplicate_layout, ["scaling.strong.runs", "unique"]),
    "scaling nx in params": (_scaling_nx_in_params, ["scaling.params.nx", "set by the study"]),
    "scaling weak without 1": (_scaling_weak_without_1, ["scaling.weak.ranks", "must include 1"]),
    "scaling too few steps": (_scaling_steps, ["scaling.n_steps", ">= 3"]),
    "ranks_per_run 0": (_ranks_per_run, ["ranks_per_run", ">= 1"]),
    "mpiexec empty": (_mpiexec_empty, ["mpiexec"]),
    "scaling target": (_scaling_target, ["targets.scaling_speedup_2ranks", "> 0"]),
    "wrong key": (_wrong_key, ["validation.scenes.taylor_green.params.ree", "unknown key", "re,"]),
    "wrong top-level key": (_wrong_top_key, ["threads:", "unknown key", "threads_per_run"]),
    "wrong value": (_wrong_enum, ["validation.variants.signal.viscosity", "'moris'", "morris"]),
    "wrong method": (_wrong_method, ["validation.variants.thesis.method", "'robinson'", "sphmix, thesis"]),
    "variant_resolutions of a variant not run": (_variant_resolutions_unknown, [
        "validation.scenes.couette.variant_resolutions.signal", "baseline, thesis"]),
    "budget variant": (_budget_unknown_variant, ["validation.budget.variants[1]", "'nope'", "Taylor-Green"]),
    "anticlump reference case": (_anticlump_reference, ["anticlump.reference_case", "'off'", "none, thesis, monaghan"]),
    "anticlump nx in a case": (_anticlump_nx_in_case, ["anticlump.cases.none.nx", "anticlump.nx"]),
    "anticlump form": (_anticlump_bad_form, ["anticlump.cases.none.anticlump_form", "thesis, monaghan"]),
    "decaying compare method": (_decaying_same_methods, ["decaying.compare.method", "must differ"]),
    "decaying method in params": (_decaying_method_in_params, ["decaying.params.method", "set by the study"]),
    "ledger tolerance": (_ledger_tolerance, ["targets.energy_residual_rel", "> 0"]),
    "wrong type": (_wrong_type, ["validation.scenes.couette.resolutions[1]", "expected integer", "'eight'"]),
    "out of range": (_wrong_range, ["threads_per_run", ">= 1", "0"]),
    "unknown variant": (_unknown_variant, ["validation.scenes.lid_driven_cavity.variants[1]", "'nope'",
                                           "baseline"]),
    "missing key": (_missing_resolutions, ["validation.scenes.poiseuille", "resolutions"]),
    "resolution in params": (_resolution_in_params, ["validation.scenes.taylor_green.params.nx", "resolutions"]),
    "stability expect": (_bad_expect, ["stability.cases.re_1e6.expect", "ran, refused, stopped"]),
    "cavity re without Ghia data": (_cavity_re, ["lid_driven_cavity.params.re", "100, 1000"]),
    "decaying n in params": (_decaying_n_in_params, ["decaying.params.n", "set by the study"]),
    "decaying unknown key": (_decaying_bad_key, ["decaying.seedz", "unknown key", "seeds"]),
    "decaying h/dp range": (_decaying_bad_hdp, ["decaying.convergence.h_over_dp[0]", ">= 0.5"]),
    "decaying fixed h too large": (_decaying_tiny_fixed_h, ["decaying.convergence.h_over_dp[0]", "< 8"]),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_config_stops_with_one_line(case, snakemake_in, tmp_path):
    mutate, needles = CASES[case]
    cfg = load()
    mutate(cfg)
    res = snakemake_in("-n", "--configfile", write(tmp_path, cfg))
    line = assert_one_line_error(res, *needles)
    assert "bad.yaml" in line  # names the file too


def test_bad_value_from_command_line(snakemake_in):
    res = snakemake_in("-n", "--config", "profile=has space")
    assert_one_line_error(res, "profile", "not a valid name")


@pytest.mark.parametrize("profile", PROFILES)
def test_profile_dry_run(profile, snakemake_in):
    args = ["-n", "--quiet", "rules"]
    if profile != "config.yaml":
        args += ["--configfile", REPO / "config" / profile]
    res = snakemake_in(*args)
    assert res.returncode == 0, res.stderr[-3000:]
    assert "simulate" in res.stdout + res.stderr and "build_report" in res.stdout + res.stderr


def test_default_profile_is_loaded_without_configfile(snakemake_in):
    res = snakemake_in("-n")
    assert res.returncode == 0, res.stderr[-3000:]
    # the default profile runs the cavity with the two presets only
    assert re.search(r"results/runs/validation/lid_driven_cavity/thesis/nx\d+\.nc", res.stdout)
    assert "lid_driven_cavity/cubic_spline" not in res.stdout
    # every validation scene runs both presets; Taylor-Green at nx 20, 30, 50, 80 for both
    for scene in ("taylor_green", "couette", "poiseuille", "lid_driven_cavity"):
        for variant in ("baseline", "thesis"):
            assert f"results/runs/validation/{scene}/{variant}/" in res.stdout, (scene, variant)
    for variant in ("baseline", "thesis"):
        for nx in (20, 30, 50, 80):
            assert f"results/runs/validation/taylor_green/{variant}/nx{nx}.nc" in res.stdout
    # chapter 5: the thesis preset's ensemble and convergence runs, and the sphmix ensemble beside it
    assert "results/runs/decaying/decaying_box/thesis/s11_hdp1.95_t30/n40.nc" in res.stdout
    assert "results/runs/decaying/decaying_box/sphmix/s0_hdp1.95_t30/n40.nc" in res.stdout
    assert "results/runs/decaying/decaying_box/sphmix/s0_hdp1.95_t10" not in res.stdout


def test_the_workstation_profile_extends_the_default_one(snakemake_in, tmp_path):
    """config/workstation.yaml lays its keys over config.yaml (extends): the default's runs stay, the ladder and the
    128^2 kernel runs are added or moved, lists replace; a profile that extends a missing one is one line, exit 2."""
    res = snakemake_in("-n", "--configfile", REPO / "config" / "workstation.yaml")
    assert res.returncode == 0, res.stderr[-3000:]
    out = res.stdout
    for path in ("forced/forced_box/res192/n192.nc", "forced/forced_box/res192_literal/n192.nc",
                 "forced/forced_box/main_literal/n96.nc", "forced/forced_box/tuned/n128.nc",
                 "forced/forced_box/q150/n128.nc", "same_field/decaying_box/thesis_n300/n300.nc",
                 "forced/forced_box/main/n96.nc", "validation/taylor_green/baseline/nx80.nc"):
        assert path in out, path
    assert "forced/forced_box/tuned/n64.nc" not in out
    cfg = write(tmp_path, {"extends": "no_such.yaml", "profile": "x"})
    assert_one_line_error(snakemake_in("-n", "--configfile", cfg), "extends", "no_such.yaml")


def test_a_key_twice_in_one_mapping_is_refused(snakemake_in, tmp_path):
    """YAML keeps the last of two equal keys silently (a run split over two entries loses the first's settings):
    a profile file with one stops with one line naming the file, the line and the key; so does a base it extends."""
    cfg = tmp_path / "twice.yaml"
    cfg.write_text("extends: config.yaml\nprofile: twice\nforced:\n  runs:\n    res48: {t_end: 60}\n"
                   "    res48: {sweeps: [resolution]}\n")
    assert_one_line_error(snakemake_in("-n", "--configfile", cfg), "twice.yaml line 6", "'res48'", "appears twice")


def test_configfile_replaces_the_default_profile(snakemake_in):
    """A --configfile replaces config/config.yaml instead of merging into it (else smoke would inherit the
    default profile's variants)."""
    res = snakemake_in("-n", "--configfile", REPO / "config" / "smoke.yaml")
    assert res.returncode == 0, res.stderr[-3000:]
    assert "validation/taylor_green/thesis/nx12.nc" in res.stdout
    assert "validation/taylor_green/signal/nx16.nc" in res.stdout  # variant_resolutions: signal runs nx 16 only
    assert "validation/taylor_green/signal/nx12.nc" not in res.stdout
    assert "validation/taylor_green/cubic_spline/" not in res.stdout and "h1.3" not in res.stdout


def test_schema_defaults_fill_a_minimal_config(snakemake_in, tmp_path):
    cfg = {"validation": {"scenes": {"taylor_green": {"resolutions": [12]}}}, "stability": {"enabled": False},
           "reversibility": {"enabled": False}, "conservation": {"enabled": False}}
    res = snakemake_in("-n", "--configfile", write(tmp_path, cfg))
    assert res.returncode == 0, res.stderr[-3000:]
    assert "results/runs/validation/taylor_green/baseline/nx12.nc" in res.stdout
    assert "stability_case" not in res.stdout and "reversibility" not in res.stdout


def test_schema_matches_the_solver_keys():
    """Every key a scene takes is allowed in that scene's params, and the schema allows nothing else."""
    from solver.scenes import SCENES
    from solver.scenes.params import COMMON, specs_for

    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    defs = schema["definitions"]
    for name, scene in SCENES.items():
        solver_keys = {p.name for p in specs_for(scene.params)}
        schema_keys = set(defs[f"{name}_params"]["properties"])
        assert schema_keys == solver_keys, (name, "schema only:", schema_keys - solver_keys,
                                            "solver only:", solver_keys - schema_keys)
    # the numerical settings a variant may set (solver_overrides) are exactly the keys every scene takes
    assert set(defs["solver_overrides"]["properties"]) == {p.name for p in COMMON}


def test_schema_fills_scaling_defaults(snakemake_in, tmp_path):
    """A profile without a scaling section gets the schema's: 700^2 on 1 rank x 1 thread, 30 steps."""
    cfg = {"validation": {"scenes": {"taylor_green": {"resolutions": [12]}}}, "stability": {"enabled": False},
           "reversibility": {"enabled": False}, "conservation": {"enabled": False},
           "scaling": {"pingpong": {"enabled": False}}}
    res = snakemake_in("-n", "--configfile", write(tmp_path, cfg))
    assert res.returncode == 0, res.stderr[-3000:]
    assert "results/runs/scaling/taylor_green/r1t1/nx700.nc" in res.stdout
    assert "results/runs/scaling/taylor_green/r1t1/nx495.nc" in res.stdout
    assert "mpi_pingpong" not in res.stdout


def test_scaling_can_be_disabled(snakemake_in, tmp_path):
    cfg = load()
    cfg["scaling"]["enabled"] = False
    res = snakemake_in("-n", "--configfile", write(tmp_path, cfg))
    assert res.returncode == 0, res.stderr[-3000:]
    assert "simulate_scaling" not in res.stdout and "mpi_pingpong" not in res.stdout
    assert "build_report" in res.stdout


def test_decaying_defaults_and_dag(snakemake_in, tmp_path):
    """The chapter 5 section is filled from the schema defaults; its runs are named s<seed>_hdp<h/dp>_t<t_end>/n<n>,
    the Fig. 5.8 runs get n = round(2 h_over_dp / h), and the DAG holds every chapter 5 rule."""
    cfg = {"validation": {"scenes": {}}, "stability": {"enabled": False}, "reversibility": {"enabled": False},
           "conservation": {"enabled": False}, "scaling": {"enabled": False},
           "decaying": {"n": 20, "t_end": 2, "seeds": [3, 4], "convergence": {"t_end": 1, "resolutions": [16],
                                                                               "h_over_dp": [1.3, 1.95], "h": 0.13}}}
    res = snakemake_in("-n", "-p", "--configfile", write(tmp_path, cfg))
    assert res.returncode == 0, res.stderr[-3000:]
    out = res.stdout
    for path in ("decaying_box/thesis/s3_hdp1.95_t2/n20.nc", "decaying_box/thesis/s4_hdp1.95_t2/n20.nc",
                 "decaying_box/thesis/s0_hdp1.95_t1/n16.nc", "decaying_box/thesis/s0_hdp1.3_t1/n20.nc",
                 "decaying_box/thesis/s0_hdp1.95_t1/n30.nc",
                 # the schema's compare ensemble: the sphmix preset, seeds 0-3, ensemble runs only
                 "decaying_box/sphmix/s0_hdp1.95_t2/n20.nc", "decaying_box/sphmix/s3_hdp1.95_t2/n20.nc"):
        assert path in out, path
    assert "decaying_box/sphmix/s0_hdp1.95_t1/" not in out
    assert "--set method=thesis" in out and "--set method=sphmix" in out
    for rule in ("simulate_decaying", "analyse_decaying_run", "analyse_decaying_ensemble", "extract_decaying_fields",
                 "decaying_spectrum_accuracy", "plot_decaying_fields", "plot_decaying_ensemble",
                 "plot_decaying_convergence", "tables_decaying"):
        assert f"rule {rule}:" in out, rule
    # snapshots: every 1.0 plus the schema's early extras, up to t_end
    assert "snapshot_times=[0.25, 0.5, 0.7, 1.0, 1.5, 2.0]" in out


@pytest.mark.parametrize("section,simulate,scene,table", [("decaying", "simulate_decaying", "decaying_box",
                                                             "tables_decaying"),
                                                            ("forced", "simulate_forced", "forced_box", "plot_forced")])
def test_a_disabled_chapter_leaves_no_rule(section, simulate, scene, table, snakemake_in, tmp_path):
    cfg = load()
    cfg[section]["enabled"] = False
    cfg["same_field"]["enabled"] = False  # the same-field study runs decaying_box too (rule simulate_same_field)
    res = snakemake_in("-n", "--configfile", write(tmp_path, cfg))
    assert res.returncode == 0, res.stderr[-3000:]
    assert f"rule {simulate}" not in res.stdout and f"{scene}/" not in res.stdout
    assert f"rule {table}" not in res.stdout


def test_forced_runs_and_dag(snakemake_in, tmp_path):
    """Each forced run is results/runs/forced/forced_box/NAME/n<n>.nc with the study's keys (n, t_end, method,
    snapshot times) and its overrides; the DAG holds every chapter 6 rule."""
    cfg = {"validation": {"scenes": {}}, "stability": {"enabled": False}, "reversibility": {"enabled": False},
           "conservation": {"enabled": False}, "scaling": {"enabled": False}, "decaying": {"enabled": False},
           "forced": {"runs": {"main": {"role": "main", "n": 20, "t_end": 2},
                               "flat": {"role": "periodic", "n": 24, "t_end": 1.5, "method": "sphmix",
                                        "overrides": {"boundary": "periodic", "forcing_modes": "half_plane"}}},
                      "snapshot_extra": [0.2], "tracks": {"start": 0.5, "end": 1.5}}}
    res = snakemake_in("-n", "-p", "--configfile", write(tmp_path, cfg))
    assert res.returncode == 0, res.stderr[-3000:]
    out = res.stdout
    assert "results/runs/forced/forced_box/main/n20.nc" in out and "results/runs/forced/forced_box/flat/n24.nc" in out
    assert "--set n=20" in out and "--set t_end=2.0" in out and "--set method=thesis" in out
    assert "--set method=sphmix" in out and "--set boundary=periodic" in out and "--set forcing_modes=half_plane" in out
    assert "snapshot_times=[0.2, 1.0, 2.0]" in out and "snapshot_times=[0.2, 1.0, 1.5]" in out
    # the main run's tracks: frames every 0.026 time units = 7 steps of dt = 1.95 x 2/20 / 50 = 0.0039
    assert "--set tracks_every=7" in out and "--set tracks_start=0.5" in out and "--set tracks_end=1.5" in out
    assert out.count("--set tracks_every=") == 1 and "--set snapshot_accelerations=true" in out
    for rule in ("simulate_forced", "analyse_forced_run", "table_forced", "plot_forced"):
        assert f"rule {rule}:" in out, rule


# ------------------------------------------------------------------ schema bounds vs the solver's Param fields
# workflow/schemas/config.schema.yaml repeats the type, choices and bounds of every solver key (so a bad value
# stops Snakemake before any job); solver/scenes/params.py `Param` is the solver's own check. They must agree.
SCHEMA_TYPE = {float: "number", int: "integer", bool: "boolean", str: "string", list: "array of number"}
BOUND_KEYS = ("enum", "minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum")
# where the workflow deliberately allows less than the solver, and why; checked: every value the schema allows
# the solver accepts too
WORKFLOW_NARROWER = {
    ("lid_driven_cavity_params", "re"): "Ghia et al. (1982) tabulate Re 100 and 1000 only; the solver runs any Re > 0",
}
# (a drift, the schema letting through what the solver refuses, would stop every such job with exit 2 after the DAG
# was built instead of Snakemake saying so in one line at the start; wall_speed and body_force were, and are fixed)


@functools.lru_cache(maxsize=1)
def config_schema():
    return yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())


def solver_constraints(p):
    """Type, nullability, choices and bounds of one solver Param, in the schema's words."""
    out = {"type": SCHEMA_TYPE[p.kind], "nullable": p.nullable}
    if p.choices:
        out["enum"] = sorted(p.choices, key=str)
    if p.minimum is not None:  # for a list: every entry (Param.check)
        out["exclusiveMinimum" if p.exclusive_minimum else "minimum"] = p.minimum
    if p.maximum is not None:
        out["maximum"] = p.maximum
    return out


def schema_constraints(prop):
    """The same from one schema property ({type: null} in a oneOf = nullable; an array's bounds are its items')."""
    alts = prop.get("oneOf", [prop])
    nullable = any(a.get("type") == "null" for a in alts)
    (value,) = [a for a in alts if a.get("type") != "null"]
    kind = value.get("type")
    if kind == "array":
        value = value.get("items", {})
        kind = f"array of {value.get('type')}"
    out = {"type": kind, "nullable": nullable}
    for key in BOUND_KEYS:
        if key in value:
            out[key] = sorted(value[key], key=str) if key == "enum" else value[key]
    return out


def _solver_param_cases():
    """(schema definition, Param) for every key of every scene's params, and the common keys (solver_overrides)."""
    from solver.scenes import SCENES
    from solver.scenes.params import COMMON, specs_for

    cases = [("solver_overrides", p) for p in COMMON]
    for name, scene in SCENES.items():
        cases += [(f"{name}_params", p) for p in specs_for(scene.params)]
    return [pytest.param(d, p, id=f"{d}.{p.name}") for d, p in cases]


@pytest.mark.parametrize("definition,param", _solver_param_cases())
def test_schema_bounds_match_the_solver_params(definition, param):
    """For every solver key the schema lists: the schema's type, enum, minimum / exclusiveMinimum / maximum equal
    the solver Param's (kind, choices, minimum with exclusive_minimum, maximum, nullable), and the solver's default
    passes the schema. (The schema's `pattern` of decomposition has no Param field to compare with.)"""
    import jsonschema

    prop = config_schema()["definitions"][definition]["properties"][param.name]
    ours, theirs = schema_constraints(prop), solver_constraints(param)
    if (definition, param.name) in WORKFLOW_NARROWER:
        assert ours["type"] == theirs["type"] and "enum" in ours and "enum" not in theirs, (ours, theirs)
        for value in prop["enum"]:
            assert param.check(value) == value  # the solver accepts every value the schema allows
    else:
        assert ours == theirs, (f"{definition}.{param.name}", "schema:", ours, "solver:", theirs)
    if param.default is not None or param.nullable:
        jsonschema.validate(param.default, prop)
