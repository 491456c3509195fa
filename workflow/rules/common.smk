# common.smk: validate the configuration, then derive every path of the workflow from wildcards, in one place.
#
# The merged config (config/config.yaml, or the files given with --configfile, plus --config key=value) is
# checked against workflow/schemas/config.schema.yaml before any rule exists. A wrong key or value prints ONE
# line naming the key and what is allowed, and Snakemake exits with status 2. Defaults come from the schema.

import copy
import itertools
import json
import math
import os
import re
import shlex
import sys
from pathlib import Path

import jsonschema
import yaml

REPO = Path(workflow.basedir).resolve()
SCHEMA_FILE = REPO / "workflow" / "schemas" / "config.schema.yaml"


# ------------------------------------------------------------------------------------------------ validation
def _dotted(path):
    """['validation', 'scenes', 'couette', 'resolutions', 0] -> 'validation.scenes.couette.resolutions[0]'."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def config_error(path, message):
    """Print one line naming the config key and what is allowed, then stop Snakemake (exit status 2)."""
    def shown(f):
        rel = os.path.relpath(str(f))
        return str(f) if rel.startswith("..") else rel

    files = ", ".join(shown(f) for f in workflow.configfiles) or "the config"
    where = _dotted(path) if isinstance(path, (list, tuple)) else str(path)
    print(f"sphmix: config error in {files}: {where}: {' '.join(str(message).split())}", file=sys.stderr)
    sys.exit(2)


def _short(value, limit=60):
    text = json.dumps(value) if not isinstance(value, str) else repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _explain(err):
    """(path, message) for one jsonschema error, worded for a person editing a YAML file."""
    path = list(err.absolute_path)
    kind, expected, got = err.validator, err.validator_value, err.instance
    if kind == "additionalProperties" and expected is False:
        allowed = sorted(err.schema.get("properties", {}))
        extra = sorted(set(got) - set(allowed))
        return path + extra[:1], f"unknown key; allowed keys here: {', '.join(allowed)}"
    if kind == "required":
        missing = [k for k in expected if k not in got]
        return path, f"missing required key '{missing[0]}'"
    if kind == "enum":
        return path, f"{_short(got)} is not allowed; allowed: {', '.join(map(str, expected))}"
    if kind == "type":
        wanted = expected if isinstance(expected, str) else " or ".join(expected)
        return path, f"expected {wanted}, got {_short(got)}"
    if kind == "pattern":
        return path, f"{_short(got)} is not a valid name (letters, digits and _ . + - only, no spaces)"
    if kind in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        op = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}[kind]
        return path, f"must be {op} {expected}, got {_short(got)}"
    if kind == "uniqueItems":
        return path, f"entries must be unique, got {_short(got)}"
    if kind == "minItems":
        return path, f"needs at least {expected} entr{'y' if expected == 1 else 'ies'}"
    if kind == "oneOf" and path and path[-1] == "snapshot_times":
        return path, f"expected null or a list of times >= 0, got {_short(got)}"
    return path, err.message


def _validator_with_defaults():
    """Draft 7 validator that fills in each property's schema default before validating it."""
    base = jsonschema.Draft7Validator
    check_properties = base.VALIDATORS["properties"]

    def properties_with_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for key, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub and key not in instance:
                    instance[key] = copy.deepcopy(sub["default"])
        yield from check_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(base, {"properties": properties_with_defaults})


def validate_config(cfg):
    """Validate (and fill defaults into) ``cfg`` in place; stop with one line on the first problem."""
    with open(SCHEMA_FILE) as fh:
        schema = yaml.safe_load(fh)
    validator = _validator_with_defaults()(schema)
    errors = list(validator.iter_errors(cfg))  # fills the defaults as it goes
    if errors:
        config_error(*_explain(jsonschema.exceptions.best_match(errors)))
    _check_semantics(cfg)
    return cfg


def _factorial_variants(factorial, variants):
    """Every combination of the factorial lists as a named variant (values joined by '__')."""
    keys = [k for k, vals in factorial.items() if vals]
    out = {}
    seen = [json.dumps(v, sort_keys=True) for v in variants.values()]
    for combo in itertools.product(*(factorial[k] for k in keys)):
        overrides = dict(zip(keys, combo))
        name = "__".join(v if isinstance(v, str) else f"{k}{v}" for k, v in overrides.items())
        if name in variants or json.dumps(overrides, sort_keys=True) in seen:
            continue
        out[name] = overrides
    return out


from analysis.targets import RESOLUTION_KEY, TARGET_SCENES  # scene -> resolution key, defined once


def _check_semantics(cfg):
    """Cross-key checks the schema cannot express."""
    val = cfg["validation"]
    val["variants"].update(_factorial_variants(val["factorial"], val["variants"]))
    names = list(val["variants"])
    if val["reference_variant"] not in val["variants"]:
        config_error(["validation", "reference_variant"],
                     f"{val['reference_variant']!r} is not a variant; variants: {', '.join(names)}")
    for scene, spec in val["scenes"].items():
        spec.setdefault("variants", list(names))
        for i, name in enumerate(spec["variants"]):
            if name not in val["variants"]:
                config_error(["validation", "scenes", scene, "variants", i],
                             f"{name!r} is not a variant; variants: {', '.join(names)}")
        if val["reference_variant"] not in spec["variants"]:
            config_error(["validation", "scenes", scene, "variants"],
                         f"must include the reference variant {val['reference_variant']!r}")
        key = RESOLUTION_KEY[scene]
        if key in spec["params"]:
            config_error(["validation", "scenes", scene, "params", key],
                         f"set the resolution through validation.scenes.{scene}.resolutions, not params")
        spec["resolutions"] = sorted(spec["resolutions"])
        for name, ladder in spec["variant_resolutions"].items():
            if name not in spec["variants"]:
                config_error(["validation", "scenes", scene, "variant_resolutions", name],
                             f"{name!r} is not a variant of this scene; its variants: {', '.join(spec['variants'])}")
            spec["variant_resolutions"][name] = sorted(ladder)
    budget = val["budget"]
    if budget["enabled"] and "taylor_green" in val["scenes"]:
        tg_variants = val["scenes"]["taylor_green"]["variants"]
        if budget["variants"] is None:
            budget["variants"] = list(tg_variants)
        for i, name in enumerate(budget["variants"]):
            if name not in tg_variants:
                config_error(["validation", "budget", "variants", i],
                             f"{name!r} is not a Taylor-Green variant; Taylor-Green variants: {', '.join(tg_variants)}")
    ac = cfg["anticlump"]
    if "nx" in ac["params"]:
        config_error(["anticlump", "params", "nx"], "set by anticlump.nx")
    for case, keys in ac["cases"].items():
        if "nx" in keys:
            config_error(["anticlump", "cases", case, "nx"], "set by anticlump.nx")
    if ac["enabled"] and ac["reference_case"] not in ac["cases"]:
        config_error(["anticlump", "reference_case"],
                     f"{ac['reference_case']!r} is not a case; cases: {', '.join(ac['cases'])}")
    for case, spec in cfg["stability"]["cases"].items():
        if "dt_over_cfl" in spec and "dt" in spec["overrides"]:
            config_error(["stability", "cases", case], "give either dt_over_cfl or overrides.dt, not both")
    sc = cfg["scaling"]
    for key in ("nx", "t_end", "dt"):
        if key in sc["params"]:
            config_error(["scaling", "params", key], "set by the study (strong.nx / weak.nx_per_rank, n_steps, dt)")
    layouts = [(r["ranks"], r["threads"]) for r in sc["strong"]["runs"]]
    if len(set(layouts)) != len(layouts):
        config_error(["scaling", "strong", "runs"], f"(ranks, threads) pairs must be unique, got {layouts}")
    if sc["enabled"] and (1, 1) not in layouts:
        config_error(["scaling", "strong", "runs"], "must include {ranks: 1, threads: 1}, the baseline T(1)")
    if sc["enabled"] and 1 not in sc["weak"]["ranks"]:
        config_error(["scaling", "weak", "ranks"], "must include 1, the baseline")
    sc["weak"]["ranks"] = sorted(sc["weak"]["ranks"])
    sc["extrapolate_ranks"] = sorted(sc["extrapolate_ranks"])
    dec = cfg["decaying"]
    for key in ("n", "seed", "t_end", "h_over_dp", "snapshot_times", "n_snapshots", "method"):
        if key in dec["params"]:
            config_error(["decaying", "params", key],
                         "set by the study (decaying.n, seeds, t_end, snapshot_every / snapshot_extra, convergence, "
                         "method, compare)")
    if dec["compare"]["enabled"] and dec["compare"]["method"] == dec["method"]:
        config_error(["decaying", "compare", "method"],
                     f"must differ from decaying.method ({dec['method']!r}): it is the preset shown beside it")
    fo = cfg["forced"]
    study_keys = ("n", "t_end", "snapshot_times", "n_snapshots", "method")
    for key in study_keys:
        if key in fo["params"]:
            config_error(["forced", "params", key], "set per run (forced.runs.NAME: n, t_end, method) or by the "
                         "study (snapshot_every / snapshot_extra)")
    for name, run in fo["runs"].items():
        for key in study_keys:
            if key in run.get("overrides", {}):
                config_error(["forced", "runs", name, "overrides", key], "set by the run's own keys or the study")
    if fo["enabled"] and not any(r["role"] == "main" for r in fo["runs"].values()):
        config_error(["forced", "runs"], "needs a run with role main (the figures of Sections 6.2-6.4)")
    for key in ("window", "cascade_window"):
        if fo[key][0] >= fo[key][1]:
            config_error(["forced", key], f"must be [start, end] with start < end, got {fo[key]}")
    conv = dec["convergence"]
    conv["resolutions"] = sorted(conv["resolutions"])
    for i, hdp in enumerate(conv["h_over_dp"]):
        if round(2.0 * hdp / conv["h"]) < 8:
            config_error(["decaying", "convergence", "h_over_dp", i],
                         f"h = {conv['h']:g} with h/dp = {hdp:g} gives n = {round(2.0 * hdp / conv['h'])} < 8")


validate_config(config)

PROFILE = config["profile"]
THREADS = config["threads_per_run"]
RANKS = config["ranks_per_run"]
TARGETS = config["targets"]
VALIDATION = config["validation"]
VARIANTS = VALIDATION["variants"]
REFERENCE_VARIANT = VALIDATION["reference_variant"]
SCENES = list(VALIDATION["scenes"])
CHANNEL_SCENES = [s for s in SCENES if s in ("couette", "poiseuille")]
STABILITY = config["stability"]
STABILITY_CASES = list(STABILITY["cases"]) if STABILITY["enabled"] else []

# The solver CLI that belongs to the Python running Snakemake (the venv's), else whatever is on PATH.
_SPHMIX = Path(sys.executable).parent / "sphmix"
SPHMIX = str(_SPHMIX) if _SPHMIX.exists() else "sphmix"
# How the solver compiles its parallel loops (config `jit`, solver/jit.py): every job inherits it, the script jobs
# that run the solver in-process too; the scaling study's timing runs always compile them parallel.
JIT = config["jit"]
os.environ["SPHMIX_JIT"] = JIT
# Thread pinning of every simulation job: numba gets the job's threads, BLAS/OpenMP one each (no fighting).
_SIM_ENV = {"SPHMIX_JIT": JIT, "NUMBA_NUM_THREADS": "{threads}", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1"}
SIM_ENV = " ".join(f"{k}={v}" for k, v in _SIM_ENV.items())
# the warm solver server's (Snakefile): jobs with another thread count run in their own Python
SIM_ENV_VARS = dict(_SIM_ENV, NUMBA_NUM_THREADS=str(config["threads_per_run"]))
# ... and for MPI jobs, whose Snakemake threads cover all ranks: numba threads per rank from params.
MPI_SIM_ENV = SIM_ENV.replace("{threads}", "{params.threads_per_rank}")
TIMING_ENV = MPI_SIM_ENV.replace(f"SPHMIX_JIT={JIT}", "SPHMIX_JIT=parallel")
# What the warm interpreters import once (Snakefile, solver/warm.py): the scripts' server and `sphmix run`'s; and
# the thread variables Snakemake gives every 1-thread job, which both servers start with (a job with another
# thread count runs in its own Python)
WARM_JOB_ENV = {f"{lib}_{'MAXIMUM_THREADS' if lib == 'VECLIB' else 'NUM_THREADS'}": "1"
                for lib in ("OMP", "GOTO", "OPENBLAS", "MKL", "VECLIB", "NUMEXPR")}
WARM_SCRIPT_MODULES = ("analysis.*", "reports.*", "numpy", "pandas", "xarray", "netCDF4", "scipy.optimize",
                       "scipy.interpolate", "scipy.signal", "scipy.spatial", "scipy.ndimage", "scipy.special",
                       "scipy.stats", "scipy.fft", "scipy.integrate", "scipy.linalg", "matplotlib.pyplot",
                       "snakemake.iocontainers", "snakemake.logging")
WARM_SOLVER_MODULES = ("solver.*", "numpy", "xarray", "netCDF4")


def sphmix_run_shell(mpi, scene):
    """The shell of a simulation rule: `sphmix run SCENE` (under the `mpi` resource when ``mpi``). A run a guard
    stopped (exit 3) is a result of the study, not a broken DAG: its last good state (attribute `failure` names
    the cause) becomes the output, and the report shows it as stopped. A job that was stopped (Ctrl-C, a wall-time
    limit: the solver checkpoints on SIGTERM and every checkpoint_interval) continues from its checkpoint when rerun
    (--resume; without a checkpoint it starts afresh). The job's log has a progress line (simulated time, step,
    rate, ETA) every 30 s of wall time. ``scene``: shell text (may be a {wildcards...} placeholder)."""
    launch = "{resources.mpi} -n {resources.tasks} " if mpi else ""
    return (f"{MPI_SIM_ENV} {launch}{shlex.quote(SPHMIX)} run {scene} {{params.sets}} --out {{output}}"
            " --progress-every 30"
            " --resume"
            " > {log} 2>&1 || {{ rc=$?; if [ $rc -eq 3 ] && [ -f {params.failed} ]; then"
            " mv {params.failed} {output}; else exit $rc; fi; }}")



def mpi_launcher(text):
    """config `mpiexec` with a leading `mpiexec` resolved to the pinned install's (.venv/bin/mpiexec)."""
    words = shlex.split(text)
    local = Path(sys.executable).parent / "mpiexec"
    if words and words[0] == "mpiexec" and local.exists():
        words[0] = str(local)
    return shlex.join(words)


# The `mpi` resource of every MPI rule; a profile replaces it per rule (SLURM: srun) with set-resources.
MPIEXEC = mpi_launcher(config["mpiexec"])
PYTHON = sys.executable


def mpi_resources(ranks, threads_per_rank):
    """Snakemake resources of a job of `ranks` MPI ranks: the `mpi` launcher, tasks, and (SLURM) cpus per task."""
    return {"mpi": MPIEXEC, "tasks": ranks, "cpus_per_task": threads_per_rank}


# Package code as rule input: editing reports/ or analysis/ reruns the figures, tables and analyses that use it
# (Snakemake's code trigger only sees the rule's own script). The solver is deliberately not listed: rerun
# simulations after a solver change with `--forcerun simulate` (every run file records its solver_hash, and the
# report marks what comes from a stale run). reports imports analysis (targets, literature), so REPORTS_CODE
# includes the analysis package.
def package_files(package, patterns=("*.py",)):
    root = REPO / package
    return sorted(str(p) for pat in patterns for p in root.rglob(pat) if "__pycache__" not in p.parts)


ANALYSIS_CODE = package_files("analysis", ("*.py", "*.csv"))
REPORTS_CODE = package_files("reports", ("*.py", "*.css", "*.html")) + ANALYSIS_CODE


# ------------------------------------------------------------------------------------------------ paths
# Every file the workflow writes is named here and nowhere else.
RUN_NC = "results/runs/{study}/{scene}/{variant}/{res}.nc"
ANALYSIS = "results/analysis/{name}"
FIGURE = "results/figures/{name}.png"
TABLE = "results/tables/{name}.{ext}"
STABILITY_JSON = "results/analysis/stability/{case}.json"
REPORT_DIR = "results/report"
REPORT_INDEX = f"{REPORT_DIR}/index.html"


def log_file(rule, pattern="all"):
    return f"logs/{rule}/{pattern}.log"


def bench_file(rule, pattern="all"):
    # Snakemake benchmark records live under results/benchmarks/, apart from the repository's benchmarks/ package
    return f"results/benchmarks/{rule}/{pattern}.tsv"


def res_name(scene, n):
    return f"{RESOLUTION_KEY[scene]}{int(n)}"


def run_nc(study, scene, variant, res):
    return RUN_NC.format(study=study, scene=scene, variant=variant, res=res)


def analysis_file(name):
    return ANALYSIS.format(name=name)


def channel_profiles_nc(scene):
    return analysis_file(f"{scene}_profiles.nc")


def figure_file(name):
    return FIGURE.format(name=name)


def table_files(name):
    return {"csv": TABLE.format(name=name, ext="csv"), "html": TABLE.format(name=name, ext="html")}


def validation_runs(scene=None, variant=None):
    """Every validation run as a list of dicts: scene, variant, resolution, res (wildcard), path; a variant runs
    the scene's `resolutions` unless `variant_resolutions` gives it its own ladder."""
    out = []
    for sc in SCENES if scene is None else [scene]:
        spec = VALIDATION["scenes"][sc]
        for var in spec["variants"] if variant is None else [variant]:
            for n in spec["variant_resolutions"].get(var, spec["resolutions"]):
                res = res_name(sc, n)
                out.append({"scene": sc, "variant": var, "resolution": n, "res": res,
                            "path": run_nc("validation", sc, var, res)})
    return out


def reference_run(scene):
    """The finest run of the reference variant: the one the profile and centreline figures show."""
    return validation_runs(scene, REFERENCE_VARIANT)[-1]["path"]


CONSERVATION_NC = run_nc("conservation", "taylor_green", "inviscid",
                         res_name("taylor_green", config["conservation"]["params"].get("nx", 50)))


# ---- validation study: analysis files, and the figures and tables of exactly the scenes this profile runs
VALIDATION_ERRORS = analysis_file("validation_errors.csv")
VALIDATION_ORDERS = analysis_file("validation_orders.csv")
VALIDATION_DETAILS = analysis_file("validation_details.json")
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
if SCENES:
    VALIDATION_TABLES["validation_presets"] = table_files("validation_presets")

# ---- Taylor-Green error budget: the t = 0 operator error (linear and |w| parts), lattice floor, remainder
BUDGET = VALIDATION["budget"]
BUDGET_ON = BUDGET["enabled"] and "taylor_green" in SCENES
BUDGET_VARIANTS = BUDGET["variants"] if BUDGET_ON else []
TG_BUDGET_CSV = analysis_file("taylor_green_budget.csv")
BUDGET_TABLES = {"taylor_green_budget": table_files("taylor_green_budget")} if BUDGET_ON else {}

# ---- anti-clumping comparison (Sec. 2.10): one Taylor-Green run per case, clumping of the final snapshot
ANTICLUMP = config["anticlump"]
ANTICLUMP_ON = ANTICLUMP["enabled"]
ANTICLUMP_CASES = list(ANTICLUMP["cases"]) if ANTICLUMP_ON else []
ANTICLUMP_CSV = analysis_file("anticlump.csv")
ANTICLUMP_NC = analysis_file("anticlump.nc")


def anticlump_runs():
    """Every anti-clumping run: dicts case, path (results/runs/anticlump/taylor_green/<case>/nx<N>.nc)."""
    res = res_name("taylor_green", ANTICLUMP["nx"])
    return [{"case": c, "res": res, "path": run_nc("anticlump", "taylor_green", c, res)} for c in ANTICLUMP_CASES]


ANTICLUMP_FIGURES = {"anticlump_particles": figure_file("anticlump_particles")} if ANTICLUMP_ON else {}
ANTICLUMP_TABLES = {"anticlump": table_files("anticlump")} if ANTICLUMP_ON else {}


# ---- method checks: reversibility, conservation, stability cases
REVERSIBILITY_JSON = analysis_file("reversibility.json")
CONSERVATION_JSON = analysis_file("conservation.json")
STABILITY_RECORDS = [STABILITY_JSON.format(case=c) for c in STABILITY_CASES]

CHECK_TABLES = {}
if config["reversibility"]["enabled"] or config["conservation"]["enabled"]:
    CHECK_TABLES["method_checks"] = table_files("method_checks")
if STABILITY_CASES:
    CHECK_TABLES["stability"] = table_files("stability")


# ---- parallel scaling (thesis Sec. 2.12): runs named by layout r<ranks>t<threads> and lattice nx<N>
SCALING = config["scaling"]
SCALING_ON = SCALING["enabled"]
SCALING_NC = "results/runs/scaling/taylor_green/r{ranks}t{rank_threads}/nx{n}.nc"
PINGPONG_JSON = analysis_file("scaling/mpi_pingpong.json")
PINGPONG_SCRIPT = str(REPO / "workflow" / "scripts" / "mpi_pingpong.py")
SCALING_RUNS_CSV = analysis_file("scaling_runs.csv")
SCALING_MODEL_CSV = analysis_file("scaling_model.csv")
SCALING_MODEL_JSON = analysis_file("scaling_model.json")


def weak_nx(n1, ranks):
    return int(round(n1 * math.sqrt(ranks)))


def scaling_runs():
    """Every scaling run once: dicts ranks, threads, nx, studies (strong / weak), path."""
    if not SCALING_ON:
        return []
    runs = {}
    for r in SCALING["strong"]["runs"]:
        key = (r["ranks"], r["threads"], SCALING["strong"]["nx"])
        runs.setdefault(key, set()).add("strong")
    weak = SCALING["weak"]
    for p in weak["ranks"]:
        runs.setdefault((p, weak["threads"], weak_nx(weak["nx_per_rank"], p)), set()).add("weak")
    return [{"ranks": p, "threads": t, "nx": n, "studies": sorted(st),
             "path": SCALING_NC.format(ranks=p, rank_threads=t, n=n)} for (p, t, n), st in sorted(runs.items())]


def scaling_bench(run):
    return bench_file("simulate_scaling", f"r{run['ranks']}t{run['threads']}/nx{run['nx']}")


def scaling_dt(nx):
    """The fixed step of a scaling run: config dt, or half the smaller of 0.4 h/c and 0.125 h^2/nu."""
    if SCALING["dt"] > 0:
        return float(SCALING["dt"])
    p = SCALING["params"]
    h = p.get("h_over_dp", 1.95) / nx
    nu = 1.0 / p.get("re", 100.0)
    return 0.5 * min(0.4 * h / p.get("sound_speed", 10.0), 0.125 * h * h / nu)


def scaling_overrides(nx):
    dt = scaling_dt(nx)
    # the runner clips the last step onto t_end (with a tolerance): exactly n_steps steps of dt
    return {**SCALING["params"], "nx": int(nx), "dt": dt, "t_end": SCALING["n_steps"] * dt}


def scaling_job_threads(ranks, threads):
    return max(int(ranks) * int(threads), SCALING["job_cores"])


SCALING_FIGURES = {"scaling_speedup": figure_file("scaling_speedup")} if SCALING_ON else {}
SCALING_TABLES = ({"scaling_runs": table_files("scaling_runs"), "scaling_model": table_files("scaling_model")}
                  if SCALING_ON else {})


# ---- decaying turbulence (thesis Ch. 5): a run is (method, seed, n, h/dp, t_end), named
# <method>/s<seed>_hdp<h/dp>_t<t_end>/n<n>. decaying.method (thesis by default) runs the ensemble, its figures and
# the convergence runs; decaying.compare runs an ensemble of the other preset for the comparison table.
DECAYING = config["decaying"]
DECAYING_ON = DECAYING["enabled"]
DECAYING_CONV = DECAYING["convergence"]
DECAYING_CONV_ON = DECAYING_ON and DECAYING_CONV["enabled"]
DECAYING_METHOD = DECAYING["method"]
DECAYING_COMPARE = DECAYING["compare"]
DECAYING_COMPARE_ON = DECAYING_ON and DECAYING_COMPARE["enabled"]
DECAYING_METHODS = ([DECAYING_METHOD] + ([DECAYING_COMPARE["method"]] if DECAYING_COMPARE_ON else [])
                    if DECAYING_ON else [])
DECAYING_NC = "results/runs/decaying/decaying_box/{method}/{dvariant}/n{n}.nc"
DECAYING_SUMMARY = "results/analysis/decaying/{method}/{dvariant}/n{n}.nc"
DECAYING_ENSEMBLE = "results/analysis/decaying_ensemble_{method}.nc"
DECAYING_RUNS = "results/analysis/decaying_runs_{method}.csv"
DECAYING_ENSEMBLE_NC = DECAYING_ENSEMBLE.format(method=DECAYING_METHOD)
DECAYING_RUNS_CSV = DECAYING_RUNS.format(method=DECAYING_METHOD)
DECAYING_CONVERGENCE_CSV = analysis_file("decaying_convergence.csv")
DECAYING_FIELDS_NC = analysis_file("decaying_fields.nc")
DECAYING_ACCURACY_NC = analysis_file("decaying_spectrum_accuracy.nc")


def _num(x):
    return f"{float(x):g}"


def decaying_run(seed, n, h_over_dp, t_end, role, method=None, cfl=0):
    method = method or DECAYING_METHOD
    variant = f"s{int(seed)}_hdp{_num(h_over_dp)}_t{_num(t_end)}" + (f"_cfl{_num(cfl)}" if cfl else "")
    return {"seed": int(seed), "n": int(n), "h_over_dp": float(h_over_dp), "t_end": float(t_end), "role": role,
            "method": method, "variant": variant,
            "path": DECAYING_NC.format(method=method, dvariant=variant, n=int(n)),
            "summary": DECAYING_SUMMARY.format(method=method, dvariant=variant, n=int(n))}


def decaying_priority(method, dvariant, n):
    run = next((r for r in decaying_unique_runs() if (r["method"], r["variant"], r["n"]) == (method, dvariant, int(n))),
               None)
    return expected_seconds("decaying", run["n"] ** 3 * run["t_end"]) if run else 0


def fixed_h_n(h_over_dp, h):
    """(Fig. 5.8) n = round(2 h_over_dp / h): particles per side that keep h = h_over_dp * 2 / n at h."""
    return int(round(2.0 * float(h_over_dp) / float(h)))


def decaying_runs(role=None, method=None):
    """Chapter 5 runs of one preset (default decaying.method; "all" = both) as dicts (seed, n, h_over_dp, t_end,
    role, method, variant, path, summary); role is ensemble, resolution (Fig. 5.7) or h_over_dp (Fig. 5.8). The
    compare preset has ensemble runs only. A run two roles share appears in both lists."""
    if not DECAYING_ON:
        return []
    method = method or DECAYING_METHOD
    hdp0 = DECAYING["params"].get("h_over_dp", 1.95)
    runs = []
    if method in (DECAYING_METHOD, "all"):
        runs += [decaying_run(s, DECAYING["n"], hdp0, DECAYING["t_end"], "ensemble") for s in DECAYING["seeds"]]
        if DECAYING_CONV_ON:
            c = DECAYING_CONV
            runs += [decaying_run(c["seed"], n, hdp0, c["t_end"], "resolution", cfl=c["cfl"])
                     for n in c["resolutions"]]
            runs += [decaying_run(c["seed"], fixed_h_n(hdp, c["h"]), hdp, c["t_end"], "h_over_dp", cfl=c["cfl"])
                     for hdp in c["h_over_dp"]]
    if DECAYING_COMPARE_ON and method in (DECAYING_COMPARE["method"], "all"):
        runs += [decaying_run(s, DECAYING["n"], hdp0, DECAYING["t_end"], "ensemble", DECAYING_COMPARE["method"])
                 for s in DECAYING_COMPARE["seeds"]]
    return [r for r in runs if role is None or r["role"] == role]


def decaying_unique_runs():
    return list({r["path"]: r for r in decaying_runs(method="all")}.values())


def snapshot_grid(every, extra, t_end):
    """Snapshot times every `every` plus `extra`, up to and including t_end (t = 0 is always stored by the
    solver; the final state is always the last snapshot)."""
    grid = [round(i * float(every), 9) for i in range(int(math.floor(t_end / float(every) + 1e-9)) + 1)]
    return sorted({float(t) for t in grid + list(extra) if 0 < t <= t_end} | {float(t_end)})


def decaying_snapshot_times(t_end):
    return snapshot_grid(DECAYING["snapshot_every"], DECAYING["snapshot_extra"], t_end)


def decaying_overrides(method, dvariant, n):
    m = re.fullmatch(r"s(\d+)_hdp([0-9.]+)_t([0-9.e+-]+?)(?:_cfl([0-9.]+))?", dvariant)
    if m is None:
        raise ValueError(f"decaying run name {dvariant!r} is not s<seed>_hdp<h/dp>_t<t_end>[_cfl<cfl>]")
    t_end = float(m.group(3))
    out = {**DECAYING["params"], "method": method, "seed": int(m.group(1)), "h_over_dp": float(m.group(2)),
           "t_end": t_end, "n": int(n), "snapshot_times": decaying_snapshot_times(t_end)}
    if m.group(4):
        out["cfl"] = float(m.group(4))
    return out


DECAYING_FIGURE_NAMES = (
    ["decaying_initial_field", "decaying_vorticity_strong", "decaying_vorticity_weak", "decaying_angular_momentum",
     "decaying_energy", "decaying_k2", "decaying_spectra", "decaying_spectrum_accuracy"]
    if DECAYING_ON else [])
if DECAYING_CONV_ON:
    DECAYING_FIGURE_NAMES += ["decaying_convergence_resolution", "decaying_convergence_h_over_dp"]
DECAYING_FIGURES = {name: figure_file(name) for name in DECAYING_FIGURE_NAMES}
DECAYING_TABLES = ({"decaying_comparison": table_files("decaying_comparison"),
                    "decaying_runs": table_files("decaying_runs")} if DECAYING_ON else {})
if DECAYING_CONV_ON:
    DECAYING_TABLES["decaying_convergence"] = table_files("decaying_convergence")


# ---- chapter 5 beyond the thesis: SPH and the spectral solver from one initial field (config same_field)
SAME = config["same_field"]
SAME_ON = SAME["enabled"] and bool(SAME["runs"])
SAME_FIELD_NC = "results/fields/{field}.nc"
SAME_SPECTRAL_NC = "results/runs/same_field/spectral/{field}/N{modes}.nc"
SAME_NC = "results/runs/same_field/decaying_box/{sfrun}/n{n}.nc"
SAME_TABLE_CSV = analysis_file("same_field.csv")
SAME_SERIES_NC = analysis_file("same_field_series.nc")
if SAME_ON:
    for _name, _r in SAME["runs"].items():
        if _r["field"] not in SAME["fields"]:
            config_error(["same_field", "runs", _name, "field"], f"{_r['field']!r} is not one of same_field.fields "
                         f"({', '.join(SAME['fields'])})")
        if _r["option"] not in SAME["options"]:
            config_error(["same_field", "runs", _name, "option"], f"{_r['option']!r} is not one of same_field.options "
                         f"({', '.join(SAME['options'])})")


def same_runs():
    """The same-field SPH runs as dicts (name, field, n, t_end, option, label, path)."""
    if not SAME_ON:
        return []
    return [{"name": name, "field": r["field"], "n": int(r["n"]), "t_end": float(r["t_end"]), "option": r["option"],
             "label": r.get("label", f"{r['option']}, n = {int(r['n'])}"),
             "path": SAME_NC.format(sfrun=name, n=int(r["n"]))} for name, r in SAME["runs"].items()]


def same_run(name):
    return next(r for r in same_runs() if r["name"] == name)


def same_fields():
    """Fields some run uses, each with its reference (finest) and check spectral runs."""
    if not SAME_ON:
        return []
    used = [f for f in SAME["fields"] if any(r["field"] == f for r in same_runs())]  # config order: main first
    sp = SAME["spectral"]
    return [{"field": f, "reference": SAME_SPECTRAL_NC.format(field=f, modes=int(sp["modes"])),
             "checks": [SAME_SPECTRAL_NC.format(field=f, modes=int(m)) for m in sp["check_modes"]]} for f in used]


def same_snapshot_times(t_end):
    return sorted({float(t) for t in SAME["times"] if 0 < t <= t_end} | {float(t_end)})


def same_overrides(name):
    r = SAME["runs"][name]
    t_end = float(r["t_end"])
    return {**SAME["options"][r["option"]], "n": int(r["n"]), "t_end": t_end, "re": float(SAME["re"]),
            "initial_field": SAME_FIELD_NC.format(field=r["field"]), "snapshot_times": same_snapshot_times(t_end)}


# ---- scheduling: the longest simulations first, across all studies (Snakemake's schedulers, ILP and greedy, take
# the highest priorities among the jobs that are ready). A run's priority is its expected seconds on
# one core: particles x steps, times a constant per scene family measured once on the reference 2-core machine
# (fresh clone of the default profile, 2026-12-24): the twin cam at 160 across to t = 400 took 371 s, the forced
# box at 64^2 to t = 15 with dt_factor 100 300 s, the decaying box at 48^2 to t = 30 125 s. Only the order matters:
# a long run that starts last ends the DAG alone on one core.
SECONDS_PER_UNIT = {"mixer": 371.0 / (160**3 * 400), "forced": 300.0 / (64**3 * 15 * 4),
                    "decaying": 125.0 / (48**3 * 30)}
WARM_PRIORITY = 10**9   # above every run's (workflow/rules/jit.smk)


def expected_seconds(family, units):
    return int(round(SECONDS_PER_UNIT[family] * float(units)))


def fixed_step_units(n, t_end, keys):
    """n^2 particles x steps for a scene with the fixed step dt = h / (dt_factor v_m) (dt_factor 25 is 1 unit; 0,
    the adaptive step, counts as 25): n^3 t_end dt_factor / 25."""
    factor = float(keys.get("dt_factor", 25.0) or 25.0) / 25.0
    return float(n) ** 3 * float(t_end) * factor


def same_cost(name):
    """Relative cost of a run for the scheduling priority: n^3 t_end (particles x steps)."""
    r = SAME["runs"][name]
    return int(r["n"]) ** 3 * float(r["t_end"])


def same_priority(name):
    return expected_seconds("decaying", same_cost(name))


SAME_FIGURE_NAMES = ["same_field_energy", "same_field_k2", "same_field_angular_momentum", "same_field_errors",
                     "same_field_vorticity"] if SAME_ON else []
SAME_FIGURES = {name: figure_file(name) for name in SAME_FIGURE_NAMES}
SAME_TABLES = ({"same_field": table_files("same_field"), "same_field_orders": table_files("same_field_orders")}
               if SAME_ON else {})


# ---- chapter 6: forced turbulence, named runs (config forced.runs), each summarised on its own
FORCED = config["forced"]
FORCED_ON = FORCED["enabled"]
FORCED_NC = "results/runs/forced/forced_box/{frun}/n{n}.nc"
FORCED_SUMMARY = "results/analysis/forced/{frun}.nc"
FORCED_TABLE_CSV = table_files("forced_table")["csv"]


# ---- chapter 7 (config kernels:) adds its own forced-box runs (role "kernel"), simulated and summarised by the
# chapter-6 rules with chapter 6's shared keys; a name may not be both a chapter-6 and a chapter-7 run
KERNELS = config["kernels"]
KERNELS_ON = FORCED_ON and KERNELS["enabled"] and bool(KERNELS["use"])  # no figure named: off
_clash = sorted(set(FORCED["runs"]) & set(KERNELS["runs"])) if KERNELS_ON else []
if _clash:
    raise ValueError(f"config kernels.runs: {', '.join(_clash)} already named in forced.runs; rename them")
FORCED_RUN_CONFIGS = {**FORCED["runs"],
                      **({name: {"role": "kernel", "method": KERNELS["method"], **r}
                          for name, r in KERNELS["runs"].items()} if KERNELS_ON else {})}


def forced_runs(role=None):
    """The forced-box runs of chapters 6 and 7 as dicts: name, role, n, t_end, method, path, summary (config
    order; chapter 7's own runs have role "kernel")."""
    if not FORCED_ON:
        return []
    out = []
    for name, r in FORCED_RUN_CONFIGS.items():
        if role is not None and r["role"] != role:
            continue
        out.append({"name": name, "role": r["role"], "n": int(r["n"]), "t_end": float(r["t_end"]),
                    "method": r.get("method", FORCED["method"]), "sweeps": list(r.get("sweeps", [])),
                    "label": r.get("label", name),
                    "path": FORCED_NC.format(frun=name, n=int(r["n"])), "summary": FORCED_SUMMARY.format(frun=name)})
    return out


def forced_runs_main_first(sweeps=True):
    """The runs in the order the figures and the report use: the main run first (sweeps=False: only the main,
    compare and periodic runs, which the figures of Sections 6.1-6.2 overlay)."""
    others = [r for r in chapter6_runs() if r["role"] != "main" and (sweeps or r["role"] != "sweep")]
    return forced_runs("main") + others


def chapter6_runs():
    """The runs of config forced.runs (Table 6.1 and the chapter-6 figures), without chapter 7's own."""
    return [r for r in forced_runs() if r["role"] != "kernel"]


def forced_run(name):
    return next(r for r in forced_runs() if r["name"] == name)


def forced_snapshot_times(t_end):
    return snapshot_grid(FORCED["snapshot_every"], FORCED["snapshot_extra"], t_end)


def forced_sweep_runs(sweep):
    return [r for r in forced_runs() if sweep in r["sweeps"]]


FORCED_SWEEPS = sorted({s_ for r in forced_runs() for s_ in r["sweeps"]
                        if len(forced_sweep_runs(s_)) >= FORCED["sweep_min_runs"]})


def forced_spectrum_times(name):
    """The configured spectrum times, plus every chapter-6 run's end time (the sweep figures, and chapter 7's,
    compare spectra at the common end time of their runs) and this run's own end (chapter 7's own runs do not
    change the chapter-6 summaries)."""
    ends = [r["t_end"] for r in chapter6_runs()]
    t_end = float(FORCED_RUN_CONFIGS[name]["t_end"])
    return sorted({float(t) for t in list(FORCED["spectrum_times"]) + ends if t <= t_end} | {t_end})


def forced_tracks(run):
    """The solver's tracks keys of a run from forced.tracks: frames every `interval` time units, as steps of the
    run's fixed dt = h / (dt_factor v_m) (the scene's defaults where the run does not set them)."""
    tr = FORCED["tracks"]
    if tr["start"] >= float(run["t_end"]):
        return {}
    keys = {**FORCED["params"], **run.get("overrides", {})}
    h = float(keys.get("h_over_dp", 1.95)) * 2.0 / int(run["n"])
    dt = h / (float(keys.get("dt_factor", 25.0) or 25.0) * float(keys.get("v_m", 2.0)))
    return {"tracks_every": max(1, int(round(tr["interval"] / dt))), "tracks_start": float(tr["start"]),
            "tracks_end": min(float(tr["end"]), float(run["t_end"])), "tracks_particles": int(tr["particles"])}


def spectrum_accuracy_run():
    """The run whose particle positions the Fourier-transform accuracy test (Figs. 4.4-4.5) uses: as the thesis,
    the forced periodic run (at t ~ 31) when chapter 6 has one that reaches the accuracy time, else the first run
    of the chapter-5 ensemble (a list of at most one path)."""
    t = float(DECAYING["accuracy_time"])
    periodic = [r["path"] for r in forced_runs("periodic") if r["t_end"] >= t]
    return (periodic or [r["path"] for r in decaying_runs("ensemble")])[:1]


def forced_overrides(name):
    """The run's --set keys; the main run also stores the accelerations in its snapshots (Fig. 6.8)."""
    r = FORCED_RUN_CONFIGS[name]
    t_end = float(r["t_end"])
    main = {"snapshot_accelerations": True, **forced_tracks(r)} if r["role"] == "main" else {}
    return {**main, **FORCED["params"], **r.get("overrides", {}), "n": int(r["n"]), "t_end": t_end,
            "method": r.get("method", FORCED["method"]), "snapshot_times": forced_snapshot_times(t_end)}


def forced_priority(name):
    r = FORCED_RUN_CONFIGS[name]
    keys = {**FORCED["params"], **r.get("overrides", {})}
    return expected_seconds("forced", fixed_step_units(r["n"], r["t_end"], keys))


# ---- Section 6.6: the oscillating box (scene spinning_box), thesis method first, each run one simulation
SPINNING = FORCED["spinning"]
SPINNING_ON = FORCED_ON and SPINNING["enabled"]
SPINNING_NC = "results/runs/forced/spinning_box/{srun}/n{n}.nc"
SPINNING_SUMMARY = "results/analysis/spinning/{srun}.nc"


def spinning_runs():
    """The oscillating-box runs as dicts (config order): name, n, t_end, method, path, summary."""
    if not SPINNING_ON:
        return []
    return [{"name": name, "n": int(r["n"]), "t_end": float(r["t_end"]), "method": r.get("method", SPINNING["method"]),
             "path": SPINNING_NC.format(srun=name, n=int(r["n"])), "summary": SPINNING_SUMMARY.format(srun=name)}
            for name, r in SPINNING["runs"].items()]


def spinning_priority(name):
    r = SPINNING["runs"][name]
    keys = {**SPINNING["params"], **r.get("overrides", {})}
    return expected_seconds("forced", fixed_step_units(r["n"], r["t_end"], keys))


def spinning_overrides(name):
    r = SPINNING["runs"][name]
    t_end = float(r["t_end"])
    return {**SPINNING["params"], **r.get("overrides", {}), "n": int(r["n"]), "t_end": t_end,
            "method": r.get("method", SPINNING["method"]),
            "snapshot_times": snapshot_grid(SPINNING["snapshot_every"], [], t_end)}


SPINNING_FIGURES = ({name: figure_file(name) for name in ("spinning_vorticity", "spinning_measures")}
                    if SPINNING_ON and spinning_runs() else {})


# the figures of the main runs (rule plot_forced writes them all), and one per sweep (plot_forced_sweep)
FORCED_MAIN_FIGURES = {name: figure_file(name) for name in (
    ["forced_forcing_field", "forced_power", "forced_energy", "forced_angular_momentum", "forced_vorticity",
     "forced_spectra", "forced_structure", "forced_pressure", "forced_viscous_power", "forced_exit_time"]
    + (["forced_periodic_vorticity", "forced_periodic_energy", "forced_periodic_spectra"]
       if forced_runs("periodic") else []))}
FORCED_FIGURES = ({**FORCED_MAIN_FIGURES, **{f"forced_sweep_{s_}": figure_file(f"forced_sweep_{s_}")
                                           for s_ in FORCED_SWEEPS}} if FORCED_ON else {})
FORCED_TABLES = {"forced_table": table_files("forced_table")} if FORCED_ON else {}


# ---- chapter 7: kernels and clumping, on forced-box runs named in kernels.use (its own or chapter 6's)
KERNEL_SUMMARY = "results/analysis/kernels/{frun}.nc"
KERNEL_BENCH_JSON = analysis_file("kernel_cost.json")
KERNEL_ANALYTIC_FIGURES = ({name: figure_file(name) for name in
                            ("kernels_fig7_5", "kernels_fig7_8", "kernels_fig7_10", "kernels_fig7_11")}
                           if KERNELS_ON else {})
KERNEL_RUN_FIGURES = ({name: figure_file(name) for name in
                       ("kernels_fig7_1", "kernels_fig7_2", "kernels_fig7_3", "kernels_fig7_4", "kernels_fig7_6",
                        "kernels_fig7_7", "kernels_fig7_9", "kernels_anticlump", "kernels_tensile", "kernels_beyond")}
                      if KERNELS_ON else {})
KERNEL_FIGURES = {**KERNEL_ANALYTIC_FIGURES, **KERNEL_RUN_FIGURES}
KERNEL_TABLES = {"kernels_table": table_files("kernels_table")} if KERNELS_ON else {}


def kernel_use():
    """kernels.use with every entry a list of run names (config order of the figures)."""
    return {k: ([v] if isinstance(v, str) else list(v)) for k, v in KERNELS["use"].items()} if KERNELS_ON else {}


def kernel_run_names():
    """Every run the chapter shows, once, in order of first use (the rows of its table)."""
    out = []
    for names in kernel_use().values():
        out += [n for n in names if n not in out]
    return out


KERNEL_USE_KEYS = ("fig_7_1", "fig_7_3", "fig_7_4", "fig_7_6", "fig_7_7", "fig_7_9", "anticlump", "tensile", "beyond")
if KERNELS_ON:
    _unset = [k for k in KERNEL_USE_KEYS if k not in KERNELS["use"]]
    if _unset:
        raise ValueError(f"config kernels.use: no run named for {', '.join(_unset)} (name one each, or leave "
                         f"kernels.use empty to turn chapter 7 off)")
    _missing = [n for n in kernel_run_names() if n not in FORCED_RUN_CONFIGS]
    if _missing:
        raise ValueError(f"config kernels.use: {', '.join(_missing)} not a run of forced.runs or kernels.runs")


def kernel_runs():
    """The chapter's runs as forced_runs() dicts plus `clumping`, the R_rho summary (table order)."""
    by_name = {r["name"]: r for r in forced_runs()}
    return [{**by_name[n], "clumping": KERNEL_SUMMARY.format(frun=n)} for n in kernel_run_names()]



# ---- chapter 3: the twin-cam mixer (scene twin_cam), named runs (config mixer.runs), each one simulation and one
# summary (colourings, FTLE, ridges, mixing measure: analysis.ftle, analysis.ridges, analysis.mixing)
MIXER = config["mixer"]
MIXER_ON = MIXER["enabled"] and bool(MIXER["runs"])
MIXER_NC = "results/runs/mixer/twin_cam/{mrun}/n{n}.nc"
MIXER_SUMMARY = "results/analysis/mixer/{mrun}.nc"
MIXER_ROLES_NEEDED = ("main",)
if MIXER_ON:
    _roles = {r["role"] for r in MIXER["runs"].values()}
    _lack = [r for r in MIXER_ROLES_NEEDED if r not in _roles]
    if _lack:
        raise ValueError(f"config mixer.runs: no run with role {_lack[0]} (the chapter's figures need one; or set "
                         f"mixer.enabled: false)")
    if sum(r["role"] == "main" for r in MIXER["runs"].values()) > 1:
        raise ValueError("config mixer.runs: more than one run with role main")


def mixer_runs(role=None, summarised=False):
    """The twin-cam runs as dicts (config order): name, role, n, t_end, method, label, path, summary. Every run has
    a chapter summary (summarised: the same list; the transport runs' summaries serve the verdict table)."""
    if not MIXER_ON:
        return []
    out = [{"name": name, "role": r["role"], "n": int(r["n_across"]), "t_end": float(r["t_end"]),
            "method": r.get("method", MIXER["method"]), "label": r.get("label", name),
            "path": MIXER_NC.format(mrun=name, n=int(r["n_across"])), "summary": MIXER_SUMMARY.format(mrun=name)}
           for name, r in MIXER["runs"].items()]
    return [r for r in out if role is None or r["role"] == role]


# ---- the Stokes reference beside the SPH transport (analysis.mixer_reference): one job for every listed run
MIXER_REFERENCE = MIXER.get("reference", {})
MIXER_REFERENCE_ON = MIXER_ON and bool(MIXER_REFERENCE.get("enabled"))
MIXER_REFERENCE_NC = "results/analysis/mixer/reference.nc"
if MIXER_REFERENCE_ON:
    for _name in list(MIXER_REFERENCE["runs"]) + [n for pair in MIXER_REFERENCE["pairs"] for n in pair]:
        if _name not in MIXER["runs"]:
            raise ValueError(f"config mixer.reference: no run named {_name} in mixer.runs")


def mixer_run(name):
    return next(r for r in mixer_runs() if r["name"] == name)


def mixer_snapshot_times(t_end):
    """Every snapshot_every s, the figure times, and t0 - T, t0, t0 + T of each FTLE time (within the run)."""
    T = float(MIXER["ftle"]["horizon"])
    extra = list(MIXER["figure_times"]) + [MIXER["map_time"], MIXER["counter_time"]]
    if MIXER.get("reference", {}).get("enabled"):  # the Stokes comparison reads every run at one flow period
        extra.append(20.0 / float(MIXER["params"].get("rpm", 0.5)))
    for t0 in [0.0] + list(MIXER["ftle"]["times"]):
        extra += [t0 - T, t0, t0 + T]
    return snapshot_grid(MIXER["snapshot_every"], [round(float(t), 6) for t in extra if t >= 0], t_end)


def mixer_cost(name):
    """A run's relative cost: fluid particles (n_across^2) x steps (t_end n_across, times the sound speed's ratio to
    the scene's 30 tip speeds) -- for the scheduling priority of its simulation (the longest first)."""
    r = MIXER["runs"][name]
    keys = {**MIXER["params"], **r.get("overrides", {})}
    return float(r["n_across"]) ** 3 * float(r["t_end"]) * max(1.0, float(keys.get("sound_speed", 30.0)) / 30.0)


def mixer_priority(name):
    return expected_seconds("mixer", mixer_cost(name))


def mixer_overrides(name):
    r = MIXER["runs"][name]
    t_end = float(r["t_end"])
    return {**MIXER["params"], **r.get("overrides", {}), "n_across": int(r["n_across"]), "t_end": t_end,
            "method": r.get("method", MIXER["method"]), "snapshot_times": mixer_snapshot_times(t_end)}


MIXER_FIGURE_NAMES = (["mixer_geometry", "mixer_blob", "mixer_rectangle", "mixer_ftle", "mixer_manifolds",
                       "mixer_mixing_maps", "mixer_mixing_curves"]
                      + (["mixer_resolution"] if mixer_runs("resolution") else [])
                      + (["mixer_viscosity"] if mixer_runs("viscosity") else [])
                      + (["mixer_counter"] if mixer_runs("counter") else [])
                      + (["mixer_compare"] if mixer_runs("compare") else [])
                      + (["mixer_poincare"] if MIXER_REFERENCE_ON and MIXER_REFERENCE.get("poincare_periods") else [])
                      if MIXER_ON else [])
MIXER_FIGURES = {name: figure_file(name) for name in MIXER_FIGURE_NAMES}
MIXER_TABLES = ({"mixer_table": table_files("mixer_table"), "mixer_mixing": table_files("mixer_mixing")}
                | {"mixer_verdicts": table_files("mixer_verdicts"), "mixer_settings": table_files("mixer_settings")}
                | ({"mixer_transport": table_files("mixer_transport")} if MIXER_REFERENCE_ON else {})
                if MIXER_ON else {})

# ---- energy ledger (Sec. 2.9): every validation, conservation, anti-clumping and chapter 5 and 6 run
ENERGY_LEDGER_CSV = analysis_file("energy_ledger.csv")


def ledger_runs():
    """Every run whose ledger is tabled: dicts study, scene, variant, resolution, path."""
    out = [{"study": "validation", "scene": r["scene"], "variant": r["variant"], "resolution": r["resolution"],
            "path": r["path"]} for r in validation_runs()]
    if config["conservation"]["enabled"]:
        out.append({"study": "conservation", "scene": "taylor_green", "variant": "inviscid",
                    "resolution": int(config["conservation"]["params"].get("nx", 50)), "path": CONSERVATION_NC})
    out += [{"study": "anticlump", "scene": "taylor_green", "variant": r["case"], "resolution": int(ANTICLUMP["nx"]),
             "path": r["path"]} for r in anticlump_runs()]
    out += [{"study": "decaying", "scene": "decaying_box", "variant": f"{r['method']}/{r['variant']}",
             "resolution": r["n"], "path": r["path"]} for r in decaying_unique_runs()]
    out += [{"study": "forced", "scene": "forced_box", "variant": r["name"], "resolution": r["n"], "path": r["path"]}
            for r in forced_runs()]
    out += [{"study": "spinning", "scene": "spinning_box", "variant": r["name"], "resolution": r["n"],
             "path": r["path"]} for r in spinning_runs()]
    out += [{"study": "mixer", "scene": "twin_cam", "variant": r["name"], "resolution": r["n"], "path": r["path"]}
            for r in mixer_runs()]
    out += [{"study": "same_field", "scene": "decaying_box", "variant": r["name"], "resolution": r["n"],
             "path": r["path"]} for r in same_runs()]
    return out


LEDGER_ON = bool(SCENES) or ANTICLUMP_ON or DECAYING_ON or FORCED_ON or MIXER_ON or SAME_ON
LEDGER_TABLES = {"energy_ledger": table_files("energy_ledger")} if LEDGER_ON else {}


# ---- the report folder: copies of the figures and CSV tables it shows, and the benchmark records it reads
ALL_FIGURES = {**VALIDATION_FIGURES, **ANTICLUMP_FIGURES, **SCALING_FIGURES, **DECAYING_FIGURES, **FORCED_FIGURES,
               **SPINNING_FIGURES, **KERNEL_FIGURES, **MIXER_FIGURES, **SAME_FIGURES}
REPORT_FIGURES = {name: f"{REPORT_DIR}/figures/{Path(path).name}" for name, path in ALL_FIGURES.items()}
ALL_TABLES = {**VALIDATION_TABLES, **BUDGET_TABLES, **ANTICLUMP_TABLES, **LEDGER_TABLES, **CHECK_TABLES,
              **SCALING_TABLES, **DECAYING_TABLES, **FORCED_TABLES, **KERNEL_TABLES, **MIXER_TABLES, **SAME_TABLES}
REPORT_TABLES = {name: f"{REPORT_DIR}/tables/{Path(files['csv']).name}" for name, files in ALL_TABLES.items()}

# Snakemake benchmark records of the jobs that run the solver: the per-run wall times of the provenance table
RUN_BENCHMARKS = (
    [bench_file("simulate", f"validation/{r['scene']}/{r['variant']}/{r['res']}") for r in validation_runs()]
    + ([bench_file("simulate", f"conservation/taylor_green/inviscid/{Path(CONSERVATION_NC).stem}")]
       if config["conservation"]["enabled"] else [])
    + ([bench_file("reversibility")] if config["reversibility"]["enabled"] else [])
    + [bench_file("simulate", f"anticlump/taylor_green/{r['case']}/{r['res']}") for r in anticlump_runs()]
    + [bench_file("stability_case", c) for c in STABILITY_CASES]
    + [scaling_bench(r) for r in scaling_runs()]
    + ([bench_file("mpi_pingpong")] if SCALING_ON and SCALING["pingpong"]["enabled"] else [])
    + [bench_file("simulate_decaying", f"{r['method']}/{r['variant']}/n{r['n']}") for r in decaying_unique_runs()]
    + [bench_file("simulate_forced", f"{r['name']}/n{r['n']}") for r in forced_runs()]
    + [bench_file("simulate_spinning", f"{r['name']}/n{r['n']}") for r in spinning_runs()]
    + [bench_file("simulate_mixer", f"{r['name']}/n{r['n']}") for r in mixer_runs()]
    + [bench_file("simulate_same_field", f"{r['name']}/n{r['n']}") for r in same_runs()]
    + [bench_file("simulate_spectral", f"{f['field']}/N{int(m)}") for f in same_fields()
       for m in [SAME["spectral"]["modes"], *SAME["spectral"]["check_modes"]]]
)


# ------------------------------------------------------------------------------------------------ overrides
def run_overrides(study, scene, variant, res):
    """The full --set mapping of one simulation, resolved from the study's config entry."""
    if study == "validation":
        spec = VALIDATION["scenes"][scene]
        key = RESOLUTION_KEY[scene]
        if not res.startswith(key) or not res[len(key):].isdigit():
            raise ValueError(f"resolution wildcard {res!r} does not match {key}<N> for {scene}")
        out = dict(VALIDATION["baseline"])
        out.update(spec["params"])
        out.update(VARIANTS[variant])
        out[key] = int(res[len(key):])
        return out
    if study == "anticlump":
        if variant not in ANTICLUMP["cases"]:
            raise ValueError(f"{variant!r} is not an anti-clumping case")
        out = dict(ANTICLUMP["params"])
        out.update(ANTICLUMP["cases"][variant])
        out["nx"] = int(res[2:])
        return out
    if study == "conservation":
        # the thesis' method without extras: no particle shifting (it moves particles outside the Hamiltonian
        # dynamics) unless the config asks for it; no viscosity, always
        out = {"shifting": 0.0, **config["conservation"]["params"]}
        out["viscosity"] = "none"
        out["nx"] = int(res[2:])
        return out
    raise ValueError(f"no simulations for study {study!r}")


def stability_overrides(case):
    """Overrides of one stability case: base, then the case's own keys. A case's dt_over_cfl is applied by the
    job itself (workflow/scripts/stability_case.py), from the solver's own Courant limit of the built scene."""
    spec = STABILITY["cases"][case]
    out = dict(STABILITY["base"])
    out.update(spec["overrides"])
    return out


def _yaml_value(value):
    """A value as the CLI's YAML-scalar parser reads it back exactly (1e-06 -> 1.0e-06, True -> true)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, float):
        text = repr(value)
        mantissa, _, exponent = text.partition("e")
        if exponent and "." not in mantissa:
            text = f"{mantissa}.0e{exponent if exponent[0] in '+-' else '+' + exponent}"
        return text
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    return str(value)


def cli_sets(overrides):
    """--set arguments for `sphmix run`, shell-quoted, in a stable order."""
    return " ".join(f"--set {shlex.quote(f'{k}={_yaml_value(v)}')}" for k, v in sorted(overrides.items()))


wildcard_constraints:
    study="validation|conservation|anticlump",
    scene="|".join(TARGET_SCENES),
    variant="|".join(re.escape(v) for v in sorted(set(VARIANTS) | {"inviscid"} | set(ANTICLUMP_CASES), key=len,
                                                  reverse=True)),
    method="thesis|sphmix",
    res=r"n[xy]\d+",
    case="|".join(re.escape(c) for c in STABILITY_CASES) or "NO_CASES",
    ranks=r"\d+",
    rank_threads=r"\d+",
    n=r"\d+",
    dvariant=r"s\d+_hdp[0-9.]+_t[0-9.e+-]+?(_cfl[0-9.]+)?",
    frun="|".join(re.escape(r) for r in sorted(FORCED_RUN_CONFIGS, key=len, reverse=True)) or "NO_RUNS",
    srun="|".join(re.escape(r) for r in sorted(SPINNING["runs"], key=len, reverse=True)) or "NO_RUNS",
    mrun="|".join(re.escape(r) for r in sorted(MIXER["runs"], key=len, reverse=True)) or "NO_RUNS",
    sfrun="|".join(re.escape(r) for r in sorted(SAME["runs"], key=len, reverse=True)) or "NO_RUNS",
    field="|".join(re.escape(f) for f in sorted(SAME["fields"], key=len, reverse=True)) or "NO_FIELDS",
    modes=r"\d+",
    sweep="sound_speed|resolution|h_over_dp|viscosity|smoothing|kernel|smoothing_length",


# Small analysis, plot, table and report jobs run on the submitting node (a cluster profile submits only the
# simulations, the timing runs and the checks that run the solver).
localrules:
    all,
    analyse_anticlump,
    analyse_conservation,
    analyse_decaying_ensemble,
    analyse_decaying_run,
    analyse_energy_ledger,
    analyse_scaling,
    analyse_validation,
    build_report,
    decaying_spectrum_accuracy,
    extract_cavity_centreline,
    extract_channel_profiles,
    extract_decaying_fields,
    plot_anticlump,
    plot_cavity_centreline,
    plot_channel_profiles,
    plot_decaying_convergence,
    plot_decaying_ensemble,
    plot_decaying_fields,
    plot_forced,
    plot_forced_sweep,
    analyse_forced_run,
    table_forced,
    analyse_spinning,
    plot_spinning,
    analyse_clumping,
    plot_kernels,
    plot_kernel_shapes,
    table_kernels,
    analyse_mixer,
    plot_mixer,
    table_mixer,
    make_field,
    analyse_same_field,
    plot_same_field,
    table_same_field,
    plot_runtime_panel,
    plot_scaling,
    plot_validation_scene,
    table_anticlump,
    table_cavity_centreline,
    table_energy_ledger,
    table_tg_budget,
    tables_checks,
    tables_decaying,
    tables_scaling,
    tables_validation,
