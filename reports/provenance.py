"""Provenance of a report: git commit, package versions, per-job wall times from Snakemake benchmark files, and
the run files made by another solver than the current one (stale runs: their `solver_hash` attribute differs)."""
from __future__ import annotations

import platform
import shlex
import subprocess
from importlib import metadata
from pathlib import Path


PACKAGES = ["sphmix", "numpy", "numba", "llvmlite", "scipy", "xarray", "netCDF4", "pandas", "matplotlib",
            "PyYAML", "jsonschema", "snakemake"]


def git_info(repo):
    """{'commit': sha or 'none', 'dirty': bool or None, 'describe': one line} for the repository at ``repo``."""
    def git(*args):
        try:
            res = subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True, timeout=20)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return res.stdout.strip() if res.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    status = git("status", "--porcelain", "--untracked-files=no")
    dirty = None if status is None else bool(status)
    if commit is None:
        describe = "no git commit (not a repository, or no commit yet)"
    else:
        describe = commit + (" with uncommitted changes" if dirty else "")
    return {"commit": commit or "none", "dirty": dirty, "describe": describe}


def package_versions(packages=PACKAGES):
    out = {"python": platform.python_version()}
    for name in packages:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def read_benchmarks(paths):
    """Snakemake benchmark TSVs (.../benchmarks/<rule>/<job>.tsv) -> DataFrame: rule, job (the wildcard part of
    the path), s (wall seconds), max_rss_mb."""
    import pandas as pd  # here, not at the top: `snakemake` imports this module at every start

    rows = []
    for p in paths:
        p = Path(p)
        try:
            df = pd.read_csv(p, sep="\t")
        except (OSError, pd.errors.EmptyDataError):
            continue
        if df.empty or "s" not in df.columns:
            continue
        parts = p.with_suffix("").parts
        at = max((i for i, part in enumerate(parts) if part == "benchmarks"), default=None)
        if at is not None and len(parts) > at + 2:
            rule, job = parts[at + 1], "/".join(parts[at + 2:])
        else:
            rule, job = p.parent.name, p.stem
        rss = pd.to_numeric(df["max_rss"], errors="coerce").iloc[-1] if "max_rss" in df.columns else float("nan")
        rows.append({"rule": rule, "job": job, "s": float(df["s"].iloc[-1]), "max_rss_mb": rss})
    return pd.DataFrame(rows, columns=["rule", "job", "s", "max_rss_mb"])


RERUN_RULES = ("simulate", "simulate_decaying")


def current_solver_hash():
    """solver.output.solver_hash() of the solver as it is now, from solver.source_hash (standard library only:
    no xarray import at every `snakemake` start)."""
    from solver.source_hash import solver_hash

    return solver_hash()


def read_solver_hash(path):
    """The `solver_hash` global attribute of one run file, or None when it has none (made before the hash
    existed). Reads the attribute only (netCDF4 opens the header, no variable is read)."""
    import netCDF4

    with netCDF4.Dataset(path) as ds:
        return str(ds.getncattr("solver_hash")) if "solver_hash" in ds.ncattrs() else None


def stale_runs(paths, current=None):
    """The run files among ``paths`` made by another solver than ``current`` (default: the solver as it is now,
    solver.output.solver_hash()): a list of {path, solver_hash, current}, in the order given. solver_hash is
    None when the file has no such attribute and "unreadable" when it cannot be opened; files that do not exist
    are left out (they are not runs yet)."""
    if current is None:
        current = current_solver_hash()
    out = []
    for path in paths:
        path = str(path)
        if not Path(path).exists():
            continue
        try:
            h = read_solver_hash(path)
        except (OSError, RuntimeError, ValueError):
            h = "unreadable"
        if h != current:
            out.append({"path": path, "solver_hash": h, "current": current})
    return out


def rerun_rules(stale):
    """The rules that made the stale files: simulate and simulate_decaying, plus simulate_scaling / simulate_forced
    when a scaling (results/runs/scaling/...) / chapter 6 (results/runs/forced/...) run is among them."""
    rules = list(RERUN_RULES)
    for study, rule in (("scaling", "simulate_scaling"), ("forced", "simulate_forced")):
        if any(f"/runs/{study}/" in "/" + Path(r["path"]).as_posix() for r in stale):
            rules.append(rule)
    return rules


def rerun_commands(stale):
    """(every job of the rules that made them, exactly these files) as two shell commands."""
    rules = " ".join(rerun_rules(stale))
    files = " ".join(shlex.quote(r["path"]) for r in stale)
    return (f"snakemake --cores 2 --forcerun {rules}", f"snakemake --cores 2 --force {files}")


def stale_hashes(stale):
    """The distinct solver hashes of the stale files, 'none' for files without one, sorted."""
    return sorted({r["solver_hash"] or "none" for r in stale})


def stale_warning(stale):
    """The one line `snakemake` prints at start when existing run files were made by another solver."""
    n = len(stale)
    return (f"sphmix: {n} run file{'s' if n != 1 else ''} {'were' if n != 1 else 'was'} made by another solver "
            f"version (solver_hash {', '.join(stale_hashes(stale))}; now {stale[0]['current']}); rerun "
            f"{'them' if n != 1 else 'it'} with: {rerun_commands(stale)[0]}")
