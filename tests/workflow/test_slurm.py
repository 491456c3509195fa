"""The SLURM profile on a real scheduler (issue 27): a single-node SLURM on this machine (`bash .ci/slurm start`),
jobs submitted by sbatch through snakemake-executor-plugin-slurm (the `slurm` extra).

Without a scheduler (not root, no apt-get, a daemon that does not start) the tests skip; with
SPHMIX_REQUIRE_SLURM=1 (set by .ci/run where it can start one) they fail. The module starts SLURM only if
`.ci/slurm status` finds none, and stops it at the end if it started it. Runs happen in scratch directories
(-d tmp), never in the repository's results/. The profile used is workflow/profiles/slurm/config.yaml copied
to a tmp dir with the account/partition placeholders filled in and faster status polling (`slurm_test_profile`).
Takes about 6-8 minutes on 2 free cores (about 10 beside two busy processes).
"""
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from solver.runner import PROCESS_ATTRS

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
SCRIPT = REPO / ".ci" / "slurm"
PROFILE = REPO / "workflow" / "profiles" / "slurm" / "config.yaml"
SMOKE = REPO / "config" / "smoke.yaml"
pytestmark = pytest.mark.workflow


def slurm_required():
    return os.environ.get("SPHMIX_REQUIRE_SLURM", "") not in ("", "0")


def _ci_slurm(action, timeout=900):
    return subprocess.run(["bash", str(SCRIPT), action], capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def slurm():
    """A running single-node SLURM: {'partition': default partition}. Started here unless one is running."""
    started = False
    if _ci_slurm("status").returncode != 0:
        res = _ci_slurm("start")
        if res.returncode != 0:
            why = (res.stderr.strip().splitlines() or [f"exit {res.returncode}"])[-1]
            if slurm_required():
                pytest.fail(f"cannot start SLURM although SPHMIX_REQUIRE_SLURM is set: {why}")
            pytest.skip(f"no SLURM: {why} (SPHMIX_REQUIRE_SLURM=1 makes this a failure)")
        started = True
    parts = subprocess.run(["sinfo", "-h", "-o", "%P"], capture_output=True, text=True).stdout.split()
    default = next((p.rstrip("*") for p in parts if p.endswith("*")), parts[0] if parts else "")
    cpus = subprocess.run(["sinfo", "-h", "-o", "%c"], capture_output=True, text=True).stdout.split()
    yield {"partition": default, "cpus": int(cpus[0]) if cpus else 0}
    if started:
        _ci_slurm("stop")


def slurm_test_profile(dest, partition, retries=None, set_resources=None, config=None):
    """workflow/profiles/slurm with the placeholders filled in (account 'sphmix': without accounting any name
    is accepted), job status from squeue (no slurmdbd, so sacct has nothing) polled every 2 s."""
    prof = yaml.safe_load(PROFILE.read_text())
    prof["default-resources"].update(slurm_account="sphmix", slurm_partition=partition)
    prof.update({"slurm-status-command": "squeue", "slurm-init-seconds-before-status-checks": 2,
                 "seconds-between-status-checks": 2})
    if retries is not None:
        prof["retries"] = retries
    for rule, res in (set_resources or {}).items():
        prof["set-resources"].setdefault(rule, {}).update(res)
    prof["config"].update(config or {})
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "config.yaml").write_text(yaml.safe_dump(prof, sort_keys=False))
    return dest




def snakemake(workdir, *args, configfiles=(SMOKE,), timeout=900, wait=True):
    """snakemake -s <repo>/Snakefile -d WORKDIR ...; output to WORKDIR.out (a file: a pipe nobody reads while
    waiting would fill and block Snakemake)."""
    cmd = [str(SNAKEMAKE), "-s", str(REPO / "Snakefile"), "-d", str(workdir),
           "--configfile", *map(str, configfiles), *map(str, args)]
    env = {k: v for k, v in os.environ.items() if k != "SNAKEMAKE_PROFILE"}
    workdir.mkdir(parents=True, exist_ok=True)
    out = open(f"{workdir}.out", "w")
    p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, text=True, cwd=workdir, env=env)
    p.out_path = out.name
    out.close()
    return p if not wait else finish(p, timeout)


def finish(p, timeout=900):
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        pytest.fail(f"snakemake still running after {timeout} s (a job pending forever?):\n"
                    f"{Path(p.out_path).read_text()[-3000:]}")
    return subprocess.CompletedProcess(p.args, p.returncode, Path(p.out_path).read_text(), "")


def failed(res, workdir):
    logs = "\n".join(f"== {p}\n{p.read_text()[-1500:]}" for p in sorted(Path(workdir).rglob("*.log"))
                     if p.stat().st_size and ".snakemake/log" not in str(p))
    return f"snakemake failed (exit {res.returncode}):\n{res.stdout[-5000:]}\n{logs[-5000:]}"


def slurm_jobs(output):
    """SLURM job ids of the submissions a Snakemake run printed."""
    return re.findall(r"submitted with SLURM jobid (\d+)", output)


def job_state(jobid):
    """SLURM's state of a job (squeue keeps finished jobs for MinJobAge = 300 s)."""
    return subprocess.run(["squeue", "-h", "-t", "all", "-j", jobid, "-o", "%T"], capture_output=True,
                          text=True).stdout.strip()


def same_run(a_path, b_path):
    """Two run files hold the same result bit for bit: every variable and coordinate, every attribute except
    the process's clock and traffic (PROCESS_ATTRS) and the git commit."""
    with xr.open_dataset(a_path) as a, xr.open_dataset(b_path) as b:
        a, b = a.load(), b.load()
    assert set(a.variables) == set(b.variables)
    for k in a.variables:
        assert np.array_equal(a[k].values, b[k].values, equal_nan=a[k].dtype.kind == "f"), k
    skip = set(PROCESS_ATTRS) | {"git_commit"}
    assert {k: v for k, v in a.attrs.items() if k not in skip} == {k: v for k, v in b.attrs.items() if k not in skip}
    return True


# ------------------------------------------------------------------ a: smoke targets through sbatch = local
# 17 jobs: 14 submitted (6 simulate, 6 stability_case, reversibility, analyse_tg_budget), 3 localrules (tables,
# analyse_conservation); 11 run files (5 validation, 1 conservation, 5 stability)
TARGETS = ["table_tg_budget", "tables_checks"]


def test_smoke_targets_through_slurm_equal_a_local_run(slurm, tmp_path):
    t0 = time.perf_counter()
    prof = slurm_test_profile(tmp_path / "profile", slurm["partition"])
    local = snakemake(tmp_path / "local", "--cores", "1", *TARGETS, wait=False)  # alongside, on the other core
    res = snakemake(tmp_path / "slurm", "--profile", prof, *TARGETS)
    assert res.returncode == 0, failed(res, tmp_path / "slurm")
    jobs = slurm_jobs(res.stdout)
    states = [job_state(j) for j in jobs]  # now: squeue forgets finished jobs after MinJobAge
    assert len(jobs) == 14 == len(re.findall(r"^rule \w+:", res.stdout, re.M)), jobs
    assert states == ["COMPLETED"] * 14, list(zip(jobs, states))
    loc = finish(local)
    assert loc.returncode == 0, failed(loc, tmp_path / "local")
    a, b = tmp_path / "slurm" / "results", tmp_path / "local" / "results"
    runs = sorted(p.relative_to(a) for p in a.rglob("*.nc"))
    assert len(runs) == 11 and runs == sorted(p.relative_to(b) for p in b.rglob("*.nc"))
    for r in runs:
        assert same_run(a / r, b / r)
    # the tables: equal but for the columns of wall-clock time
    tables = sorted(p.relative_to(a) for p in (a / "tables").rglob("*.csv"))
    assert tables and tables == sorted(p.relative_to(b) for p in (b / "tables").rglob("*.csv"))
    import pandas as pd

    for t in tables + [Path("analysis/taylor_green_budget.csv")]:
        x, y = pd.read_csv(a / t), pd.read_csv(b / t)
        keep = [c for c in x.columns if "time" not in c.lower()]
        pd.testing.assert_frame_equal(x[keep], y[keep], check_exact=True, obj=str(t))
    print(f"\nSLURM smoke targets ({len(jobs)} jobs) and the local run: {time.perf_counter() - t0:.0f} s")


# ------------------------------------------------------------------ b: MPI under srun
def test_mpi_jobs_start_two_ranks_with_srun(slurm, tmp_path):
    """mpi_pingpong (2 ranks) and a 2-rank `sphmix run` (ranks_per_run 2), both started by `srun --mpi=pmix`
    inside their sbatch allocation; the 2-rank run equals the 1-rank one to round-off."""
    assert slurm["cpus"] >= 2, f"the SLURM node has {slurm['cpus']} CPU(s): a 2-task job would pend forever"
    prof = slurm_test_profile(tmp_path / "profile", slurm["partition"], config={"ranks_per_run": 2})
    run = "results/runs/validation/taylor_green/baseline/nx12.nc"
    ref = snakemake(tmp_path / "serial", "--cores", "1", run, wait=False)
    res = snakemake(tmp_path / "slurm", "--profile", prof, "results/analysis/scaling/mpi_pingpong.json", run)
    assert finish(ref).returncode == 0
    assert res.returncode == 0, failed(res, tmp_path / "slurm")
    assert "srun --mpi=pmix -n 2 " in res.stdout  # the shell commands Snakemake printed
    pp = yaml.safe_load((tmp_path / "slurm" / "results" / "analysis" / "scaling" / "mpi_pingpong.json").read_text())
    assert pp["ranks"] == 2 and pp["launcher"] == "srun --mpi=pmix" and pp["bandwidth_bytes_per_s"] > 0
    assert "Open MPI" in pp["mpi_library"]
    with xr.open_dataset(tmp_path / "slurm" / run) as a, xr.open_dataset(tmp_path / "serial" / run) as b:
        assert int(a.attrs["ranks"]) == 2 and int(b.attrs["ranks"]) == 1
        assert a.attrs["n_steps"] == b.attrs["n_steps"]
        for k in ("x", "y", "u", "v"):
            assert float(np.abs(a[k] - b[k]).max()) <= 1e-9, k


# ------------------------------------------------------------------ c: the time limit, the checkpoint, the retry
LONG = {"validation": {"scenes": {"taylor_green": {"resolutions": [120], "params": {"t_end": 3.0}}}}}
LONG_RUN = "results/runs/validation/taylor_green/baseline/nx120.nc"  # about 2 min on one free core


def test_time_limit_stops_the_run_and_the_retry_resumes_it_bit_for_bit(slurm, tmp_path):
    """simulate with a 1-minute time limit: SLURM's SIGTERM stops it (exit 143, checkpoint beside --out), the
    retry resumes (--resume) and the chain ends in the same file as an uninterrupted local run."""
    long = tmp_path / "long.yaml"
    long.write_text(yaml.safe_dump(LONG))
    # the first job gets 1 minute, its retry 10 (a chain of 1-minute jobs works the same, but every chunk pays
    # the start-up of Snakemake, srun and numba again, so its length depends on the machine)
    prof = slurm_test_profile(tmp_path / "profile", slurm["partition"], retries=1,
                              set_resources={"simulate": {"runtime": "1 if attempt == 1 else 10"}})
    ref = snakemake(tmp_path / "local", "--cores", "1", LONG_RUN, configfiles=(SMOKE, long), wait=False)
    work = tmp_path / "slurm"
    res = snakemake(work, "--profile", prof, LONG_RUN, configfiles=(SMOKE, long), wait=False)
    ckpt = work / (LONG_RUN + ".ckpt.npz")
    seen_ckpt = False
    while res.poll() is None:  # the checkpoint exists between the stopped job and the end of its retry
        seen_ckpt = seen_ckpt or ckpt.exists()
        time.sleep(1)
    res = finish(res)
    assert res.returncode == 0, failed(res, work)
    jobs = slurm_jobs(res.stdout)
    states = [job_state(j) for j in jobs]  # now: squeue forgets finished jobs after MinJobAge
    assert states == ["TIMEOUT", "COMPLETED"], (
        f"expected the first job stopped at its 1-minute limit, its retry completing: {list(zip(jobs, states))} "
        "(a run that ends within a minute needs a larger LONG)")
    # SLURM said why it stopped the first job, and the solver wrote its checkpoint before SIGKILL
    first = next((work / ".snakemake" / "slurm_logs").rglob(f"{jobs[0]}.log")).read_text()
    assert "DUE TO TIME LIMIT" in first, first[-2000:]
    assert seen_ckpt and not ckpt.exists()  # a finished run removes its checkpoint
    assert finish(ref).returncode == 0
    assert same_run(work / LONG_RUN, tmp_path / "local" / LONG_RUN)
