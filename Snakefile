# sphmix: every study of M. Robinson's thesis "Turbulence and Viscous Mixing using SPH" (Monash 2009) as one DAG.
#
#   snakemake --cores 2                                   # default profile (config/config.yaml)
#   snakemake --cores 2 --configfile config/smoke.yaml    # CI-sized run of the whole DAG
#   snakemake -n                                          # dry run: what would run, and why
#   open results/report/index.html                        # the report (works offline)
#
# A --configfile REPLACES config/config.yaml (it is not merged with it), so each profile is complete on its own;
# --config key=value still overrides single keys on top of whichever profile is in use.

import os
import sys

from snakemake.utils import min_version

min_version("9.0")


if not workflow.overwrite_configfiles:

    configfile: os.path.join(workflow.basedir, "config", "config.yaml")


def _config_error(message):
    files = ", ".join(os.path.relpath(str(f)) for f in workflow.configfiles) or "the config"
    print(f"sphmix: config error in {files}: {message}", file=sys.stderr)
    sys.exit(2)


# YAML keeps the last of two equal keys in one mapping without a word (a run's settings split over two entries
# lose the first); a profile file with one is refused instead.
def _strict_yaml(path):
    import yaml

    class Strict(yaml.SafeLoader):
        pass

    def mapping(loader, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = loader.construct_object(key_node, deep=deep)
            if key in seen:
                _config_error(f"{os.path.relpath(str(path))} line {key_node.start_mark.line + 1}: key {key!r} "
                              f"appears twice in one mapping (YAML would keep only the last); merge the two")
            seen.add(key)
        return loader.construct_mapping(node, deep=deep)

    Strict.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    with open(path) as f:
        return yaml.load(f, Loader=Strict)


for _f in workflow.configfiles or [os.path.join(workflow.basedir, "config", "config.yaml")]:
    if os.path.isfile(str(_f)):
        _strict_yaml(_f)


# A profile may start from another: `extends: config.yaml` (a file in config/) takes that profile and lays this one
# over it, mappings merged key by key, anything else (lists, numbers) replaced (config/workstation.yaml does).
def _extended(cfg, seen=()):
    base_name = cfg.pop("extends", None)
    if not base_name:
        return cfg
    path = os.path.join(workflow.basedir, "config", str(base_name))
    if base_name in seen or not os.path.isfile(path):
        _config_error(f"extends: {base_name!r} is not a profile in config/ (or extends itself)")
    base = _extended(_strict_yaml(path) or {}, seen + (base_name,))

    def merge(a, b):
        out = dict(a)
        for k, v in b.items():
            out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
        return out

    return merge(base, cfg)


_merged = _extended(dict(config))
config.clear()
config.update(_merged)


include: "workflow/rules/common.smk"
include: "workflow/rules/jit.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/checks.smk"
include: "workflow/rules/scaling.smk"
include: "workflow/rules/decaying.smk"
include: "workflow/rules/forced.smk"
include: "workflow/rules/kernels.smk"
include: "workflow/rules/mixer.smk"
include: "workflow/rules/same_field.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        REPORT_INDEX,


# After a solver edit, say in one line which existing run files came from another solver and how to rerun them.
# The solver sources are deliberately not rule inputs (an edit must not silently rerun hours of simulations), so
# this is a warning, never a failure; it reads only the solver_hash attribute of each file.
def _warn_stale_runs():
    import glob
    import sys

    try:
        paths = sorted(p for p in glob.glob("results/runs/**/*.nc", recursive=True)
                       if not p.endswith(".failed.nc") and not os.path.basename(p).startswith("."))
        if not paths:
            return
        from reports.provenance import stale_runs, stale_warning

        stale = stale_runs(paths)
        if stale:
            print(stale_warning(stale), file=sys.stderr)
    except Exception as exc:  # a check that cannot run must not stop the workflow
        print(f"sphmix: could not check the run files' solver_hash ({type(exc).__name__}: {exc})",
              file=sys.stderr)


# Short jobs hand themselves to a warm interpreter that has imported numpy, xarray, numba, scipy, matplotlib and our
# packages once (solver/warm.py, config `warm_scripts`): one for the Python scripts, one for `sphmix run` with the
# simulation jobs' environment; in a local run only, never in a cluster's jobs. Loaded by path: the Snakemake
# process does not import the solver (whose import sets numba's cache folder for the jit mode it sees).
def _warm_module():
    import importlib.util

    spec = importlib.util.spec_from_file_location("_sphmix_warm", os.path.join(workflow.basedir, "solver", "warm.py"))
    warm = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(warm)
    return warm


_WARM = []


def _start_warm_servers():
    if not (config["warm_scripts"] and workflow.local_exec and workflow.is_main_process):
        return
    try:
        warm = _warm_module()
        _WARM.append(warm.start_server(warm.SCRIPTS, WARM_SCRIPT_MODULES, env={**os.environ, **WARM_JOB_ENV}))
        _WARM.append(warm.start_server(warm.SOLVER, WARM_SOLVER_MODULES,
                                       env={**os.environ, **WARM_JOB_ENV, **SIM_ENV_VARS}))
    except Exception as exc:  # no server: every job runs in its own Python, as it would anyway
        print(f"sphmix: no warm interpreter ({type(exc).__name__}: {exc})", file=sys.stderr)


def _stop_warm_servers():
    while _WARM:
        _warm_module().stop_server(_WARM.pop())


onstart:
    _warn_stale_runs()
    _start_warm_servers()


onsuccess:
    _stop_warm_servers()


onerror:
    _stop_warm_servers()
