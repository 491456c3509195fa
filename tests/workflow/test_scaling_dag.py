"""The dry-run DAG of the smoke and default profiles holds the scaling study: every MPI job declares the `mpi`
resource and a task count equal to its ranks, reserves ranks x threads (at least job_cores) threads, and starts
its ranks through the launcher only when it has more than one."""
import re
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]


def jobs(text):
    """Dry-run (-p) output -> list of dicts: rule, wildcards, threads, resources, shell."""
    out = []
    for block in re.split(r"\n(?=\[[^\]]+\]\n(?:local)?rule )", text):
        m = re.search(r"^(?:local)?rule (\w+):", block, re.M)
        if not m:
            continue
        job = {"rule": m.group(1), "block": block}
        for key in ("wildcards", "threads", "resources"):
            k = re.search(rf"^\s+{key}: (.*)$", block, re.M)
            job[key] = k.group(1) if k else ""
        s = re.search(r"^Shell command: (.*)$", block, re.M)
        job["shell"] = s.group(1) if s else ""
        job["res"] = dict(kv.split("=", 1) for kv in re.split(r", (?=\w+=)", job["resources"]) if "=" in kv)
        job["wc"] = dict(kv.split("=", 1) for kv in job["wildcards"].split(", ") if "=" in kv)
        out.append(job)
    return out


def expected_layouts(profile):
    cfg = yaml.safe_load((REPO / "config" / profile).read_text())["scaling"]
    strong = {(r["ranks"], r.get("threads", 1), cfg["strong"]["nx"]) for r in cfg["strong"]["runs"]}
    weak = cfg.get("weak", {})
    n1, t = weak.get("nx_per_rank", 495), weak.get("threads", 1)
    weak_runs = {(p, t, int(round(n1 * p ** 0.5))) for p in weak.get("ranks", [1])}
    return strong | weak_runs, cfg.get("job_cores", 0)


@pytest.mark.parametrize("profile", ["smoke.yaml", "config.yaml"])
def test_scaling_jobs_in_the_dag(profile, snakemake_in):
    res = snakemake_in("-n", "-p", "--cores", "2", "--configfile", REPO / "config" / profile)
    assert res.returncode == 0, res.stderr[-3000:]
    all_jobs = jobs(res.stdout)
    runs = [j for j in all_jobs if j["rule"] == "simulate_scaling"]
    layouts, job_cores = expected_layouts(profile)
    got = {(int(j["wc"]["ranks"]), int(j["wc"]["rank_threads"]), int(j["wc"]["n"])) for j in runs}
    assert got == layouts
    for j in runs:
        ranks, threads = int(j["wc"]["ranks"]), int(j["wc"]["rank_threads"])
        assert "mpiexec" in j["res"]["mpi"], j["resources"]
        assert int(j["res"]["tasks"]) == ranks and int(j["res"]["cpus_per_task"]) == threads
        assert int(j["threads"]) == min(2, max(ranks * threads, job_cores))  # --cores 2 caps threads
        assert f"NUMBA_NUM_THREADS={threads} " in j["shell"]
        if ranks > 1:
            assert f"mpiexec --oversubscribe --allow-run-as-root -n {ranks} " in j["shell"]
        else:
            assert "mpiexec" not in j["shell"]
    pp = [j for j in all_jobs if j["rule"] == "mpi_pingpong"]
    assert len(pp) == 1 and pp[0]["res"]["tasks"] == "2" and "-n 2 " in pp[0]["shell"]
    names = {j["rule"] for j in all_jobs}
    assert {"analyse_scaling", "plot_scaling", "tables_scaling", "build_report"} <= names


def test_ranks_per_run_puts_simulate_under_mpi(snakemake_in):
    res = snakemake_in("-n", "-p", "--cores", "2", "--configfile", REPO / "config" / "smoke.yaml",
                       "--config", "ranks_per_run=2")
    assert res.returncode == 0, res.stderr[-3000:]
    sims = [j for j in jobs(res.stdout) if j["rule"] == "simulate"]
    assert sims
    for j in sims:
        assert j["res"]["tasks"] == "2" and "mpiexec" in j["res"]["mpi"] and j["threads"] == "2"
        assert " -n 2 " in j["shell"] and "NUMBA_NUM_THREADS=1 " in j["shell"]


def test_simulate_without_mpi_by_default(snakemake_in):
    res = snakemake_in("-n", "-p", "--cores", "2", "--configfile", REPO / "config" / "smoke.yaml")
    sims = [j for j in jobs(res.stdout) if j["rule"] == "simulate"]
    assert sims and all("mpi" not in j["res"] and "mpiexec" not in j["shell"] for j in sims)


def test_slurm_profile_replaces_the_launcher_with_srun(tmp_path):
    """The profile's keys: executor slurm, srun (with PMIx, which the PyPI Open MPI 5 needs) as the launcher of
    every MPI rule through the config key mpiexec, and no `mpi` resource forced onto a rule: on a 1-rank
    simulate the plugin would refuse an `mpi` job without `tasks` (a real submission: tests/workflow/test_slurm.py)."""
    prof = yaml.safe_load((REPO / "workflow" / "profiles" / "slurm" / "config.yaml").read_text())
    assert prof["executor"] == "slurm"
    assert {"slurm_account", "slurm_partition", "runtime", "mem_mb_per_cpu", "cpus_per_task"} <= set(
        prof["default-resources"])
    assert prof["config"]["mpiexec"] == "srun --mpi=pmix"
    assert all("mpi" not in res for res in prof["set-resources"].values())


def test_slurm_profile_resources_resolve(snakemake_in):
    """The slurm profile's resources, run with the local executor in a dry run: srun -n <ranks>."""
    res = snakemake_in("--profile", REPO / "workflow" / "profiles" / "slurm", "--executor", "local", "--cores", "2",
                       "-n", "-p", "--configfile", REPO / "config" / "smoke.yaml")
    assert res.returncode == 0, res.stderr[-3000:]
    runs = [j for j in jobs(res.stdout) if j["rule"] in ("simulate_scaling", "mpi_pingpong")]
    assert runs
    for j in runs:
        assert j["res"]["mpi"] == "srun --mpi=pmix" and "slurm_partition" in j["res"]
        if int(j["res"]["tasks"]) > 1:
            assert f"srun --mpi=pmix -n {j['res']['tasks']} " in j["shell"]
    sims = [j for j in jobs(res.stdout) if j["rule"] == "simulate"]
    assert sims and all("mpi" not in j["res"] and "srun" not in j["shell"] for j in sims)
