"""The warm interpreter (solver/warm.py): a job handed to it runs in a forked child with the job's streams,
directory and environment and exits with the child's status; without a server, or declined (another import-time
environment, an MPI rank), it runs in its own Python; signals reach the child; the server goes when its starter
goes; and `sphmix run` through it writes the same bits and the same stderr as without it."""
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from solver import warm

SOCKET = "SPHMIX_WARM_TEST"
# what Snakemake's script: directive does, reduced: `snakemake` in the script's globals
PREAMBLE = textwrap.dedent("""
    import runpy, sys
    runpy.run_path(sys.argv[1], init_globals={"snakemake": {"greeting": "hello"}}, run_name="__main__")
""")
JOB = textwrap.dedent(f"""
    snakemake = globals()["snakemake"]
    from solver.warm import hand_over
    hand_over({SOCKET!r}, __file__, {{"snakemake": snakemake}})
    import os, sys, time
    with open("where.tmp", "w") as f:
        f.write(f"{{os.getpid()}} {{os.getppid()}} {{os.environ.get('WARM_TEST_VALUE')}} {{snakemake['greeting']}}")
    os.replace("where.tmp", "where.txt")
    print("to stdout")
    print("to stderr", file=sys.stderr)
    mode = os.environ.get("WARM_TEST_MODE", "")
    if mode == "raise":
        raise RuntimeError("a failing job")
    if mode == "sleep":
        time.sleep(60)
    sys.exit(int(os.environ.get("WARM_TEST_EXIT", "0")))
""")


def wait_listening(proc, path, limit=90):
    deadline = time.time() + limit
    while not os.path.exists(path):   # a server listens once it has imported everything
        assert proc.poll() is None, "the warm server exited while starting"
        assert time.time() < deadline, f"the warm server did not listen within {limit} s"
        time.sleep(0.1)


@pytest.fixture
def server():
    proc = warm.start_server(SOCKET, ("numpy",))
    path = os.environ[SOCKET]
    wait_listening(proc, path)
    yield proc, path
    warm.stop_server(proc)


@pytest.fixture
def job(tmp_path):
    (tmp_path / "job.py").write_text(JOB)
    (tmp_path / "preamble.py").write_text(PREAMBLE)

    def run(env_extra=None):
        env = dict(os.environ, **(env_extra or {}))
        return subprocess.Popen([sys.executable, str(tmp_path / "preamble.py"), str(tmp_path / "job.py")],
                                cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    return run


def where(tmp_path):
    pid, ppid, value, greeting = (tmp_path / "where.txt").read_text().split()
    return int(pid), int(ppid), value, greeting


def test_handed_over_job_runs_in_the_servers_child_with_the_jobs_streams_env_and_status(server, job, tmp_path):
    proc, _ = server
    p = job({"WARM_TEST_VALUE": "42", "WARM_TEST_EXIT": "3"})
    out, err = p.communicate(timeout=60)
    assert p.returncode == 3
    pid, ppid, value, greeting = where(tmp_path)
    assert ppid == proc.pid and pid != p.pid          # a child of the server, not the job's own process
    assert (value, greeting) == ("42", "hello")       # the job's environment and its globals
    assert out.strip() == "to stdout"                 # the job's own streams
    assert err.splitlines()[0] == "to stderr" and err.splitlines()[-1].startswith("warm: cpu ")


def test_failing_job_exits_1_with_its_traceback(server, job):
    p = job({"WARM_TEST_MODE": "raise"})
    _, err = p.communicate(timeout=60)
    assert p.returncode == 1
    assert "RuntimeError: a failing job" in err


@pytest.mark.parametrize("env", [{SOCKET: "/nonexistent/socket"},     # no server
                                 {"NUMBA_OPT": "1"},                   # read by numba at import: declined
                                 {"NUMBA_NUM_THREADS": "1"},           # ... numba's thread count too
                                 {"OMPI_COMM_WORLD_SIZE": "2"}],       # an MPI rank: declined
                         ids=["no-server", "import-time-env", "thread-count", "mpi-rank"])
def test_job_runs_in_its_own_python_without_a_server_or_when_declined(server, job, tmp_path, env):
    p = job(dict(env, WARM_TEST_EXIT="4"))
    _, err = p.communicate(timeout=60)
    assert p.returncode == 4
    assert where(tmp_path)[0] == p.pid
    assert "warm:" not in err


def test_sigterm_to_the_job_reaches_the_child(server, job, tmp_path):
    p = job({"WARM_TEST_MODE": "sleep"})
    deadline = time.time() + 60
    while not (tmp_path / "where.txt").exists():
        assert time.time() < deadline
        time.sleep(0.05)
    child = where(tmp_path)[0]
    p.send_signal(signal.SIGTERM)
    p.communicate(timeout=30)
    assert p.returncode != 0
    deadline = time.time() + 10
    while alive(child):
        assert time.time() < deadline, "the child outlived SIGTERM to its job"
        time.sleep(0.05)


def alive(pid):
    stat = Path(f"/proc/{pid}/stat")
    try:
        return stat.read_text().split()[2] != "Z"
    except OSError:
        return False


def test_a_handed_over_sphmix_run_keeps_its_stderr_its_own(tmp_path):
    # a bad key: one line and exit 2, as without the server (the stability study reads a run's last stderr line)
    sphmix = str(Path(sys.executable).parent / "sphmix")
    args = [sphmix, "run", "couette", "--set", "no_such_key=1", "--out", str(tmp_path / "x.nc")]
    saved = dict(os.environ)
    try:
        os.environ.pop(warm.REPORT_ENV, None)
        proc = warm.start_server(warm.SOLVER, ("solver.*",))
        wait_listening(proc, os.environ[warm.SOLVER])
        handed = subprocess.run(args, env=dict(os.environ), capture_output=True, text=True, timeout=300)
        shown = subprocess.run(args, env=dict(os.environ, **{warm.REPORT_ENV: "1"}), capture_output=True, text=True,
                               timeout=300)
        warm.stop_server(proc)
    finally:
        os.environ.clear()
        os.environ.update(saved)
    own = subprocess.run(args, env={k: v for k, v in os.environ.items() if k != warm.SOLVER}, capture_output=True,
                         text=True, timeout=300)
    assert handed.returncode == own.returncode == shown.returncode == 2
    assert shown.stderr.splitlines()[-1].startswith("warm: cpu ")   # the same command did go to the server
    assert handed.stderr == own.stderr and len(own.stderr.strip().splitlines()) == 1, handed.stderr


def test_server_exits_when_its_starter_is_gone():
    # a short-lived process starts a server and exits without stopping it (a Snakemake killed with -9)
    code = textwrap.dedent(f"""
        import os
        from solver import warm
        proc = warm.start_server({SOCKET!r}, ("numpy",))
        print(proc.pid, os.environ[{SOCKET!r}], flush=True)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    pid, path = out.stdout.split()
    deadline = time.time() + 90
    while alive(int(pid)):
        assert time.time() < deadline, "the warm server outlived the process that started it"
        time.sleep(0.2)
    assert not os.path.exists(path)
    os.rmdir(os.path.dirname(path))


def test_sphmix_run_through_the_solver_server_writes_the_same_bits(tmp_path):
    # a cache folder of its own, and the handed-over run first: its child compiles (numba re-reads its
    # environment then), the run in its own Python loads what the child compiled
    sphmix = str(Path(sys.executable).parent / "sphmix")
    args = ["run", "couette", "--set", "ny=8", "--set", "t_end=0.02", "--quiet"]
    env = dict(os.environ, SPHMIX_JIT="serial", OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
               NUMBA_NUM_THREADS="1", NUMBA_CACHE_DIR=str(tmp_path / "cache"), SPHMIX_WARM_REPORT="1")
    env.pop(warm.SOLVER, None)
    saved = dict(os.environ)
    os.environ.clear()
    os.environ.update(env)
    try:
        proc = warm.start_server(warm.SOLVER, ("solver.*", "xarray"))
        wait_listening(proc, os.environ[warm.SOLVER])
        handed = subprocess.run([sphmix, *args, "--out", str(tmp_path / "warm.nc")], env=dict(os.environ),
                                capture_output=True, text=True, timeout=600)
        warm.stop_server(proc)
    finally:
        os.environ.clear()
        os.environ.update(saved)
    assert handed.returncode == 0, handed.stderr
    assert handed.stderr.splitlines()[-1].startswith("warm: cpu ")   # it did run in the server's child
    own = subprocess.run([sphmix, *args, "--out", str(tmp_path / "own.nc")], env=env, capture_output=True,
                         text=True, timeout=600)
    assert own.returncode == 0, own.stderr
    assert "warm:" not in own.stderr
    with xr.open_dataset(tmp_path / "own.nc") as a, xr.open_dataset(tmp_path / "warm.nc") as b:
        assert set(a.data_vars) == set(b.data_vars) and {"x", "u", "energy_residual"} <= set(a.data_vars)
        for name in a.data_vars:
            assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name
