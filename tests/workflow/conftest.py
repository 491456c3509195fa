"""Helpers for the workflow tests: run Snakemake on the repository's Snakefile in a scratch directory."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "workflow: runs the real Snakemake workflow (smoke profile) end to end; part of the default "
        "`pytest` run, select alone with `pytest -m workflow`")


def run_snakemake(workdir, *args, timeout=600):
    """snakemake -s <repo>/Snakefile -d <workdir> ARGS; returns CompletedProcess (text)."""
    cmd = [str(SNAKEMAKE), "-s", str(REPO / "Snakefile"), "-d", str(workdir), *map(str, args)]
    env = dict(os.environ)
    env.pop("SNAKEMAKE_PROFILE", None)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env, cwd=workdir)


@pytest.fixture
def snakemake_in(tmp_path):
    def run(*args, **kw):
        return run_snakemake(tmp_path, *args, **kw)

    run.workdir = tmp_path
    return run
