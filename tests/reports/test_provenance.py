"""Provenance of the report (reports.provenance): the git state of a repository, the per-job benchmark table, and
the exit status of the static report check (`python -m reports.check index.html`)."""
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from reports.check import references
from reports.provenance import git_info, read_benchmarks

REPO = Path(__file__).resolve().parents[2]
HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


# ------------------------------------------------------------------------------------------------ git_info
@pytest.fixture
def isolated_git(monkeypatch, tmp_path):
    """git sees only tmp_path: no repository above it is found, and no GIT_DIR from outside applies."""
    for var in ("GIT_DIR", "GIT_WORK_TREE", "GIT_INDEX_FILE"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path))
    return tmp_path


def git(repo, *args):
    return subprocess.run(["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@example.org",
                           "-c", "commit.gpgsign=false", *args], check=True, capture_output=True,
                          text=True).stdout.strip()


@pytest.fixture
def repo(isolated_git):
    root = isolated_git / "repo"
    root.mkdir()
    git(root, "init", "-q")
    (root / "a.txt").write_text("one\n")
    git(root, "add", "a.txt")
    git(root, "commit", "-q", "-m", "first")
    return root


def test_clean_repository(repo):
    info = git_info(repo)
    head = git(repo, "rev-parse", "HEAD")
    assert re.fullmatch("[0-9a-f]{40}", head)
    assert info == {"commit": head, "dirty": False, "describe": head}


def test_untracked_file_is_not_dirty(repo):
    (repo / "new.txt").write_text("x\n")  # git status --untracked-files=no
    assert git_info(repo)["dirty"] is False


def test_modified_tracked_file_is_dirty(repo):
    (repo / "a.txt").write_text("two\n")
    info = git_info(repo)
    head = git(repo, "rev-parse", "HEAD")
    assert info == {"commit": head, "dirty": True, "describe": f"{head} with uncommitted changes"}
    git(repo, "add", "a.txt")  # staged but not committed: still dirty
    assert git_info(repo)["dirty"] is True


def test_not_a_repository(isolated_git):
    plain = isolated_git / "plain"
    plain.mkdir()
    info = git_info(plain)
    assert info["commit"] == "none" and info["dirty"] is None
    assert info["describe"].startswith("no git commit")


def test_repository_without_a_commit(isolated_git):
    root = isolated_git / "empty"
    root.mkdir()
    git(root, "init", "-q")
    info = git_info(root)
    assert info["commit"] == "none" and info["dirty"] is False and info["describe"].startswith("no git commit")


# ------------------------------------------------------------------------------------------ read_benchmarks
def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_benchmarks_rule_and_job_from_a_nested_path(tmp_path):
    nested = write(tmp_path / "results/benchmarks/simulate/validation/taylor_green/nx20.tsv",
                   HEADER + "1.25\t0:00:01\t250.1\t900\t200\t210\t0\t1\t95\t1.2\n")
    flat = write(tmp_path / "results/benchmarks/build_report/report.tsv",
                 HEADER + "0.5\t0:00:00\t80\t900\t70\t75\t0\t1\t90\t0.4\n")
    t = read_benchmarks([nested, flat])
    assert list(t.columns) == ["rule", "job", "s", "max_rss_mb"]
    assert t.to_dict("records") == [
        {"rule": "simulate", "job": "validation/taylor_green/nx20", "s": 1.25, "max_rss_mb": 250.1},
        {"rule": "build_report", "job": "report", "s": 0.5, "max_rss_mb": 80.0}]


def test_benchmarks_outside_a_benchmarks_folder_and_repeated_runs(tmp_path):
    # not under benchmarks/: the folder is the rule, the file name the job; with `repeat`, the last row counts;
    # a max_rss that is not a number ("-") is NaN
    p = write(tmp_path / "elsewhere/plot/fig.tsv", HEADER + "3.0\t0:00:03\t10\t1\t1\t1\t0\t0\t1\t1\n"
              + "2.0\t0:00:02\t-\t1\t1\t1\t0\t0\t1\t1\n")
    (row,) = read_benchmarks([p]).to_dict("records")
    assert (row["rule"], row["job"], row["s"]) == ("plot", "fig", 2.0) and math.isnan(row["max_rss_mb"])


def test_benchmarks_skip_empty_headerless_and_unreadable_files(tmp_path):
    good = write(tmp_path / "benchmarks/simulate/a/b.tsv", HEADER + "4.0\t0:00:04\t1\t1\t1\t1\t0\t0\t1\t1\n")
    empty = write(tmp_path / "benchmarks/simulate/empty.tsv", "")
    header_only = write(tmp_path / "benchmarks/simulate/header_only.tsv", HEADER)
    no_s = write(tmp_path / "benchmarks/simulate/no_s.tsv", "h:m:s\tmax_rss\n0:00:01\t12\n")
    missing = tmp_path / "benchmarks/simulate/never_written.tsv"
    t = read_benchmarks([empty, header_only, no_s, missing, good])
    assert t.to_dict("records") == [{"rule": "simulate", "job": "a/b", "s": 4.0, "max_rss_mb": 1.0}]
    none = read_benchmarks([empty, no_s])
    assert none.empty and list(none.columns) == ["rule", "job", "s", "max_rss_mb"]


# --------------------------------------------------------------------------------- python -m reports.check
def check(index):
    return subprocess.run([sys.executable, "-m", "reports.check", str(index)], capture_output=True, text=True,
                          cwd=REPO, timeout=120)


def test_check_exit_status(synthetic_report, tmp_path):
    report = tmp_path / "report"
    shutil.copytree(synthetic_report.parent, report)  # the session fixture's report stays untouched
    index = report / "index.html"
    res = check(index)
    assert res.returncode == 0, res.stdout + res.stderr
    assert res.stdout.splitlines() == [f"{index}: OK"]
    # one image of the report gone: non-zero status, problem lines that name it (the <img> and, where the figure
    # is also a link to itself, the <a href>), nothing else
    images = references(index).imgs
    assert len(images) > 10
    gone = images[0]
    (report / gone).unlink()
    res = check(index)
    assert res.returncode == 1, res.stdout + res.stderr
    *problems, summary = res.stdout.splitlines()
    assert f"<img src={gone!r}> does not exist" in problems
    assert set(problems) <= {f"<img src={gone!r}> does not exist", f"<a href={gone!r}> does not exist"}, problems
    assert summary == f"{index}: {len(problems)} problem(s)"
