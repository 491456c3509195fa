"""Provenance of a report: git commit, package versions, and per-job wall times from Snakemake benchmark files."""
from __future__ import annotations

import platform
import subprocess
from importlib import metadata
from pathlib import Path

import pandas as pd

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
