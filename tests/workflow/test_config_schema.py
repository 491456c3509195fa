"""The config is validated before anything runs: a wrong key or value stops Snakemake with exit status 2 and ONE
line naming the key and what is allowed (no traceback); every profile dry-runs."""
import re
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]

PROFILES = ["config.yaml", "smoke.yaml", "thesis.yaml"]


def load(name="smoke.yaml"):
    return yaml.safe_load((REPO / "config" / name).read_text())


def write(tmp_path, cfg):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def assert_one_line_error(res, *needles):
    assert res.returncode == 2, (res.returncode, res.stderr[-3000:])
    err_lines = [ln for ln in res.stderr.splitlines() if "config error" in ln]
    assert len(err_lines) == 1, res.stderr
    assert "Traceback" not in res.stderr and "Traceback" not in res.stdout
    for needle in needles:
        assert needle in err_lines[0], (needle, err_lines[0])
    return err_lines[0]


def _wrong_key(cfg):
    cfg["validation"]["scenes"]["taylor_green"]["params"]["ree"] = 100


def _wrong_top_key(cfg):
    cfg["threads"] = 2


def _wrong_enum(cfg):
    cfg["validation"]["variants"]["morris"]["viscosity"] = "moris"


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


CASES = {
    "wrong key": (_wrong_key, ["validation.scenes.taylor_green.params.ree", "unknown key", "re,"]),
    "wrong top-level key": (_wrong_top_key, ["threads:", "unknown key", "threads_per_run"]),
    "wrong value": (_wrong_enum, ["validation.variants.morris.viscosity", "'moris'", "morris"]),
    "wrong type": (_wrong_type, ["validation.scenes.couette.resolutions[1]", "expected integer", "'eight'"]),
    "out of range": (_wrong_range, ["threads_per_run", ">= 1", "0"]),
    "unknown variant": (_unknown_variant, ["validation.scenes.lid_driven_cavity.variants[1]", "'nope'",
                                           "baseline"]),
    "missing key": (_missing_resolutions, ["validation.scenes.poiseuille", "resolutions"]),
    "resolution in params": (_resolution_in_params, ["validation.scenes.taylor_green.params.nx", "resolutions"]),
    "stability expect": (_bad_expect, ["stability.cases.re_1e6.expect", "ran, refused, stopped"]),
    "cavity re without Ghia data": (_cavity_re, ["lid_driven_cavity.params.re", "100, 1000"]),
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
    # the default profile runs the cavity with two variants only
    assert re.search(r"results/runs/validation/lid_driven_cavity/morris/nx\d+\.nc", res.stdout)
    assert "lid_driven_cavity/cubic_spline" not in res.stdout


def test_configfile_replaces_the_default_profile(snakemake_in):
    """A --configfile replaces config/config.yaml instead of merging into it (else smoke would inherit the
    default profile's variants)."""
    res = snakemake_in("-n", "--configfile", REPO / "config" / "smoke.yaml")
    assert res.returncode == 0, res.stderr[-3000:]
    assert "validation/taylor_green/morris/nx12.nc" in res.stdout
    assert "cubic_spline" not in res.stdout and "h1.3" not in res.stdout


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
    from solver.scenes.params import specs_for

    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    defs = schema["definitions"]
    for name, scene in SCENES.items():
        solver_keys = {p.name for p in specs_for(scene.params)}
        schema_keys = set(defs[f"{name}_params"]["properties"])
        assert schema_keys == solver_keys, (name, "schema only:", schema_keys - solver_keys,
                                            "solver only:", solver_keys - schema_keys)
