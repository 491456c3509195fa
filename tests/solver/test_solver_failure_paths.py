"""Failure paths of `sphmix run` (issue 9): real signals and kills, leftovers, full disks, unwritable outputs.

* SIGKILL of a real `sphmix run` after its first checkpoint (1 process, and every process of `mpiexec -n 2`),
  then `--resume`: the file equals an uninterrupted run, and the temporaries of dead writers are gone.
* SIGTERM / SIGINT: exit 143 / 130, one line naming the signal, the step, the time and `--resume`; a
  checkpoint of exactly that step, no file at --out, no temporary; the resumed run equals an uninterrupted one.
  Under mpiexec a SIGTERM to rank 1 alone stops both ranks at the same step.
* ENOSPC (simulated in-process, and real: a 16 KiB tmpfs, a file-size limit) while writing the output or a
  checkpoint, and an output folder that cannot exist: one line `sphmix: cannot write PATH: reason`, exit 3
  (during or after the run) or 2 (found before the first step), never a partial file, never a traceback.
* Each run file records solver_hash, a checkpoint of another solver is refused, a damaged checkpoint
  (truncated, garbage, empty, a flipped byte; also under mpiexec) is one line and exit 2, and a checkpoint of
  another configuration is one line naming each key that differs; neither touches the checkpoint or --out.
"""
import errno
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import solver
from solver import output
from solver.cli import main
from solver.runner import PROCESS_ATTRS, Runner
from solver.scenes import parse_set

from sph_helpers import mpi_env, mpiexec, sphmix_cmd, stop_after_checkpoints

# 1200 fixed steps of a 16 x 16 Taylor-Green lattice (0.6 s of loop on an idle core of the 2-core machine,
# several seconds when it is busy); a checkpoint every 0.02 s of wall time, so that the first one appears right
# after the loop starts and a signal or kill sent then lands well before the end
SETS = ["nx=16", "jitter=0.2", "dt=0.002", "t_end=2.4", "diag_every=10", "n_snapshots=3",
        "checkpoint_interval=0.02"]
ARGS = ["run", "taylor_green", *[a for s in SETS for a in ("--set", s)]]
N_STEPS = 1200
RUN_ATTRS = set(PROCESS_ATTRS) | {"threads"}  # describe the process, not the result


def _mpi2():
    """The launcher for 2 ranks. Without mpiexec the test is skipped, or fails when SPHMIX_REQUIRE_MPI is set."""
    if mpiexec() is None:
        if os.environ.get("SPHMIX_REQUIRE_MPI"):
            pytest.fail("no mpiexec although SPHMIX_REQUIRE_MPI is set: run bash .ci/setup")
        pytest.skip("no mpiexec: run bash .ci/setup (SPHMIX_REQUIRE_MPI=1 turns this skip into a failure)")
    return [mpiexec(), "--oversubscribe", "-n", "2"]


@pytest.fixture
def mpi2():
    return _mpi2()


def _open(path):
    with xr.open_dataset(path) as ds:
        return ds.load()


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted run (in-process: the numbers do not depend on the process or its thread count)."""
    out = tmp_path_factory.mktemp("reference") / "ref.nc"
    Runner(solver.build("taylor_green", parse_set(SETS)), out, quiet=True).run()
    ds = _open(out)
    assert ds.attrs["n_steps"] >= N_STEPS  # and a few more that land on the snapshot times
    return ds


@pytest.fixture(scope="module")
def reference_mpi(tmp_path_factory):
    """The uninterrupted run on 2 ranks. (It differs from the 1-rank run in the last bits: 3e-12 in the
    positions after 1200 steps; test_solver_mpi.py bounds that difference.)"""
    d = tmp_path_factory.mktemp("reference_mpi")
    r = _run(_mpi2() + sphmix_cmd() + ARGS + ["--quiet", "--out", "ref.nc"], d, mpi_env())
    assert r.returncode == 0, r.stderr
    ds = _open(d / "ref.nc")
    assert ds.attrs["n_steps"] >= N_STEPS and ds.attrs["ranks"] == 2
    return ds


def assert_equals_reference(ds, ref):
    """The resumed run equals the uninterrupted one on the same rank count: positions and velocities to 1e-12
    (box and velocity scale are 1), and in fact bit for bit in every variable and every attribute that does not
    describe the process (clock, traffic, threads)."""
    assert ds.attrs["n_steps"] == ref.attrs["n_steps"] >= N_STEPS
    np.testing.assert_array_equal(ds["particle"].values, ref["particle"].values)
    np.testing.assert_array_equal(ds["snapshot_time"].values, ref["snapshot_time"].values)
    np.testing.assert_array_equal(ds["time"].values, ref["time"].values)
    for k in ("x", "y", "u", "v"):
        assert float(np.abs(ds[k] - ref[k]).max()) <= 1e-12, k
    for k in ref.data_vars:
        assert np.array_equal(ds[k].values, ref[k].values), k
    for k in set(ref.attrs) - RUN_ATTRS:
        assert ds.attrs.get(k) == ref.attrs[k], k


# ------------------------------------------------------------------------------------------ processes
def _env(threads=2):
    env = dict(os.environ)
    env["NUMBA_NUM_THREADS"] = str(threads)
    return env


def _descendants(pid):
    """Every process below `pid` (mpiexec -> prterun -> ranks), from /proc."""
    children = {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(ppid, []).append(int(d.name))
    out, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def _rank_pid(launcher, rank, timeout=20):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        for pid in _descendants(launcher.pid):
            try:
                env = Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
            except OSError:
                continue
            if f"OMPI_COMM_WORLD_RANK={rank}".encode() in env and b"OMPI_COMM_WORLD_SIZE=2" in env:
                return pid
        time.sleep(0.02)
    raise AssertionError(f"rank {rank} not found below mpiexec")


def _default_signals():
    """In the child: SIGINT and SIGTERM as a terminal would deliver them, even when the test process inherited
    SIGINT ignored (a background job of a shell script); sphmix keeps an ignored signal ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


@pytest.fixture
def launch(tmp_path):
    """launch(cmd, env) starts a process in tmp_path (stderr to a file); whatever is still running at the end
    of the test is killed, by process id."""
    started = []

    def start(cmd, env):
        err = open(tmp_path / f"stderr{len(started)}.txt", "w+")
        p = subprocess.Popen([str(c) for c in cmd], cwd=tmp_path, env=env, stdout=subprocess.DEVNULL,
                             stderr=err, text=True, preexec_fn=_default_signals)
        p.stderr_file = err
        started.append(p)
        return p

    yield start
    for p in started:
        for pid in [p.pid] + _descendants(p.pid):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        p.wait(timeout=30)
        p.stderr_file.close()


def _stderr(p):
    p.stderr_file.seek(0)
    return p.stderr_file.read()


def _wait_for(path, proc, timeout=60):
    """Wait until `path` exists while `proc` runs (the run must not finish first)."""
    t0 = time.monotonic()
    while not path.exists():
        assert proc.poll() is None, f"the run ended (exit {proc.returncode}) before {path.name} appeared:\n" \
                                    + _stderr(proc)
        assert time.monotonic() - t0 < timeout, f"no {path.name} after {timeout} s"
        time.sleep(0.005)


def _gone(pids, timeout=30):
    """Wait until none of these processes runs any more (zombies count as gone)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        alive = []
        for pid in pids:
            try:
                state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if state != "Z":
                alive.append(pid)
        if not alive:
            return
        time.sleep(0.02)
    raise AssertionError(f"still running after SIGKILL: {alive}")


def _checkpoint_step(path):
    with np.load(path) as z:
        return int(z["scalars"][1]), float(z["scalars"][0])


def _run(cmd, cwd, env, timeout=120):
    return subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


def _sphmix_lines(text):
    return [ln for ln in text.splitlines() if ln.startswith("sphmix:")]


# ------------------------------------------------------------------------------------------ SIGKILL
def test_sigkill_after_first_checkpoint_then_resume_equals_uninterrupted(tmp_path, launch, reference):
    out, ckpt = tmp_path / "cut.nc", tmp_path / "cut.nc.ckpt.npz"
    p = launch(sphmix_cmd() + ARGS + ["--quiet", "--out", out.name], _env())
    _wait_for(ckpt, p)
    p.send_signal(signal.SIGKILL)
    assert p.wait(timeout=30) == -signal.SIGKILL
    assert not out.exists()
    step, t = _checkpoint_step(ckpt)  # complete and readable: written to a temporary, then renamed
    assert 0 < step < N_STEPS
    # what a killed writer leaves (its pid is dead now), beside a live writer's temporary and another output's
    dead, alive = p.pid, os.getpid()
    stale = [f".cut.nc.tmp{dead}", f".cut.nc.ckpt.npz.tmp{dead}", f".cut.failed.nc.tmp{dead}",
             f"cut.nc.ckpt.npz.tmp{dead}.npz"]  # the last: the checkpoint temporary of earlier versions
    keep = [f".cut.nc.tmp{alive}", f".other.nc.tmp{dead}"]
    for name in stale + keep:
        (tmp_path / name).write_bytes(b"half a file")

    r = _run(sphmix_cmd() + ARGS + ["--resume", "--out", out.name], tmp_path, _env())
    assert r.returncode == 0, r.stderr
    assert f"resumed from {ckpt.name} at t = {t:.6g}, step {step}" in r.stderr
    assert "removed 4 temporary file(s)" in r.stderr
    assert sorted(q.name for q in tmp_path.iterdir() if not q.name.startswith("stderr")) == \
        sorted(keep + ["cut.nc"])
    assert_equals_reference(_open(out), reference)


def test_sigkill_of_every_mpi_process_then_resume_on_two_ranks(tmp_path, launch, reference_mpi, mpi2):
    out, ckpt = tmp_path / "cut.nc", tmp_path / "cut.nc.ckpt.npz"
    launcher = mpi2
    p = launch(launcher + sphmix_cmd() + ARGS + ["--quiet", "--out", out.name], mpi_env())
    _wait_for(ckpt, p)
    ranks = [_rank_pid(p, 0), _rank_pid(p, 1)]
    procs = [p.pid] + _descendants(p.pid)  # mpiexec, prterun and both ranks: a node or job kill
    assert set(ranks) <= set(procs)
    for pid in reversed(procs):
        os.kill(pid, signal.SIGKILL)
    p.wait(timeout=30)
    _gone(procs)
    assert not out.exists()
    step, t = _checkpoint_step(ckpt)
    assert 0 < step < N_STEPS
    for name in (f".cut.nc.tmp{ranks[0]}", f".cut.nc.ckpt.npz.tmp{ranks[0]}"):  # as if killed mid-write
        (tmp_path / name).write_bytes(b"half a file")

    r = _run(launcher + sphmix_cmd() + ARGS + ["--resume", "--out", out.name], tmp_path, mpi_env())
    assert r.returncode == 0, r.stderr
    assert f"resumed from {ckpt.name} at t = {t:.6g}, step {step}" in r.stderr
    assert [q.name for q in tmp_path.iterdir() if not q.name.startswith("stderr")] == ["cut.nc"]
    ds = _open(out)
    assert ds.attrs["ranks"] == 2
    assert_equals_reference(ds, reference_mpi)


# ------------------------------------------------------------------------------------------ SIGTERM, SIGINT
@pytest.mark.parametrize("sig,code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_signal_stops_cleanly_with_a_checkpoint_and_resume_equals_uninterrupted(tmp_path, launch, reference,
                                                                                sig, code):
    out, ckpt = tmp_path / "run.nc", tmp_path / "run.nc.ckpt.npz"
    p = launch(sphmix_cmd() + ARGS + ["--quiet", "--out", out.name], _env())
    _wait_for(ckpt, p)
    p.send_signal(sig)
    assert p.wait(timeout=60) == code
    err = _stderr(p)
    assert "Traceback" not in err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    m = re.fullmatch(rf"sphmix: stopped by {sig.name} at step (\d+), t = (\S+); checkpoint written to "
                     rf"{ckpt.name}; rerun the same command with --resume to continue", lines[0])
    assert m, lines[0]
    step, t = _checkpoint_step(ckpt)  # the checkpoint is of the step the message names
    assert int(m.group(1)) == step and 0 < step < N_STEPS
    assert float(m.group(2)) == pytest.approx(t, rel=1e-5)
    # the checkpoint and the spool of the frames it records (nothing else: no temporary, no file at --out)
    assert sorted(q.name for q in tmp_path.iterdir() if not q.name.startswith("stderr")) == [ckpt.name,
                                                                                             "run.nc.ckpt.snaps"]

    r = _run(sphmix_cmd() + ARGS + ["--resume", "--quiet", "--out", out.name], tmp_path, _env())
    assert r.returncode == 0, r.stderr
    assert sorted(q.name for q in tmp_path.iterdir() if not q.name.startswith("stderr")) == [out.name]
    assert_equals_reference(_open(out), reference)


def test_sigterm_to_one_rank_stops_both_at_the_same_step(tmp_path, launch, reference_mpi, mpi2):
    """SIGTERM to rank 1 alone (rank 0 gets none): both ranks stop after the same step, rank 0 writes the
    checkpoint and prints the line, the launcher exits 143, and two ranks resume to the uninterrupted run."""
    out, ckpt = tmp_path / "run.nc", tmp_path / "run.nc.ckpt.npz"
    launcher = mpi2
    p = launch(launcher + sphmix_cmd() + ARGS + ["--quiet", "--out", out.name], mpi_env())
    _wait_for(ckpt, p)
    os.kill(_rank_pid(p, 1), signal.SIGTERM)
    assert p.wait(timeout=60) == 143
    lines = _sphmix_lines(_stderr(p))
    assert len(lines) == 1 and lines[0].startswith("sphmix: stopped by SIGTERM at step "), _stderr(p)
    assert "Traceback" not in _stderr(p)
    step, _ = _checkpoint_step(ckpt)
    assert f"at step {step}," in lines[0] and 0 < step < N_STEPS
    assert not out.exists()

    r = _run(launcher + sphmix_cmd() + ARGS + ["--resume", "--quiet", "--out", out.name], tmp_path, mpi_env())
    assert r.returncode == 0, r.stderr
    assert_equals_reference(_open(out), reference_mpi)


@pytest.fixture
def sigint_default():
    """SIGINT handled as in an interactive Python, even if this process inherited it ignored."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def test_second_signal_stops_at_once_and_keeps_the_last_checkpoint(tmp_path, monkeypatch, capsys,
                                                                   sigint_default):
    """Ctrl-C twice: the second SIGINT ends the run where it is (here inside the checkpoint that the first one
    asked for): exit 130, one line, the earlier checkpoint intact, no temporary."""
    monkeypatch.chdir(tmp_path)
    saves = {"n": 0}
    savez = np.savez

    def savez_with_signals(f, **arrays):
        saves["n"] += 1
        if saves["n"] == 2:
            os.kill(os.getpid(), signal.SIGINT)  # the first request: stop after the next step
        if saves["n"] == 3:  # the checkpoint of the stop: a second Ctrl-C half-way through it
            f.write(b"PK half a checkpoint")
            os.kill(os.getpid(), signal.SIGINT)
        savez(f, **arrays)

    monkeypatch.setattr(output.np, "savez", savez_with_signals)
    before = signal.getsignal(signal.SIGINT)
    rc, err = _main(["run", "taylor_green", "--set", "nx=12", "--set", "t_end=0.1", "--set",
                     "checkpoint_interval=1e-9", "--quiet", "--out", "run.nc"], capsys)
    assert saves["n"] == 3
    assert rc == 130
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("sphmix: stopped by a second SIGINT at step "), err
    assert "run.nc.ckpt.npz" in lines[0] and "--resume" in lines[0]
    assert signal.getsignal(signal.SIGINT) is before  # the handlers are given back
    assert sorted(q.name for q in tmp_path.iterdir()) == ["run.nc.ckpt.npz", "run.nc.ckpt.snaps"]
    step, _ = _checkpoint_step(tmp_path / "run.nc.ckpt.npz")
    assert step == 2  # the second checkpoint: the third was never completed


def test_an_ignored_signal_stays_ignored_and_handlers_come_back(sigint_default):
    """`sphmix run ... &` in a script starts with SIGINT ignored: the run does not start reacting to it."""
    from solver.runner import StopRequests

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    term = signal.getsignal(signal.SIGTERM)
    with StopRequests() as stops:
        assert signal.getsignal(signal.SIGINT) == signal.SIG_IGN
        assert signal.getsignal(signal.SIGTERM) == stops._note
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.01)
        assert stops.pending == signal.SIGTERM
    assert signal.getsignal(signal.SIGINT) == signal.SIG_IGN and signal.getsignal(signal.SIGTERM) == term


# ------------------------------------------------------------------------------------------ disks
SMALL = ["--set", "nx=12", "--set", "t_end=0.03", "--set", "n_snapshots=2", "--set", "checkpoint_interval=0"]


def _main(args, capsys):
    try:
        rc = main(args)
    except SystemExit as e:  # argparse
        rc = e.code
    cap = capsys.readouterr()
    return rc, cap.err


def _one_line(err, text):
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0] == text, lines[0]


def _partial_then(exc):
    """A netCDF writer (output.write_netcdf, which write_atomic calls on its temporary) that writes half a file
    to its target, then fails like a full disk."""

    def write_netcdf(ds, path, *a, **kw):
        Path(path).write_bytes(b"CDF half a file")
        raise exc

    return write_netcdf


@pytest.mark.parametrize("case", ["oserror", "netcdf_full_disk", "netcdf_other", "rename"])
def test_failed_output_write_is_one_line_exit_3_and_no_file(tmp_path, monkeypatch, capsys, case):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "keep.nc").write_bytes(b"an older result")  # an earlier file at --out stays as it was
    reason = "No space left on device"
    if case == "oserror":
        monkeypatch.setattr(output, "write_netcdf", _partial_then(OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))))
    elif case.startswith("netcdf"):  # netCDF4 reports a full disk as RuntimeError("NetCDF: HDF error")
        monkeypatch.setattr(output, "write_netcdf", _partial_then(RuntimeError("NetCDF: HDF error")))
        free = 0 if case == "netcdf_full_disk" else 10 ** 6
        monkeypatch.setattr(output.os, "statvfs", lambda p: os.statvfs_result((4096, 4096, 10 ** 6, free, free,
                                                                                0, 0, 0, 0, 255)))
        if case == "netcdf_other":
            reason = "NetCDF: HDF error"
    else:
        real = os.replace

        def replace(src, dst):
            if str(dst).endswith("keep.nc"):
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return real(src, dst)

        monkeypatch.setattr(output.os, "replace", replace)
    rc, err = _main(["run", "taylor_green", *SMALL, "--quiet", "--out", "keep.nc"], capsys)
    assert rc == 3
    assert "Traceback" not in err
    _one_line(err, f"sphmix: cannot write keep.nc: {reason}")
    assert sorted(q.name for q in tmp_path.iterdir()) == ["keep.nc"]  # no temporary, no partial file
    assert (tmp_path / "keep.nc").read_bytes() == b"an older result"


def test_failed_checkpoint_write_stops_with_exit_3_and_keeps_the_previous_checkpoint(tmp_path, monkeypatch,
                                                                                       capsys):
    monkeypatch.chdir(tmp_path)
    calls = {"n": 0}
    savez = np.savez

    def savez_until_full(f, **arrays):
        calls["n"] += 1
        if calls["n"] == 3:
            f.write(b"PK half a zip")
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        savez(f, **arrays)

    monkeypatch.setattr(output.np, "savez", savez_until_full)
    rc, err = _main(["run", "taylor_green", "--set", "nx=12", "--set", "t_end=0.1", "--set",
                     "checkpoint_interval=1e-9", "--quiet", "--out", "run.nc"], capsys)
    assert rc == 3
    _one_line(err, "sphmix: cannot write run.nc.ckpt.npz: No space left on device")
    assert sorted(q.name for q in tmp_path.iterdir()) == ["run.nc.ckpt.npz", "run.nc.ckpt.snaps"]
    assert _checkpoint_step(tmp_path / "run.nc.ckpt.npz")[0] == 2  # the second one, intact


@pytest.mark.parametrize("where", ["file/run.nc", "file/sub/run.nc"])
def test_output_under_a_regular_file_is_exit_2_before_anything(tmp_path, monkeypatch, capsys, where):
    """A folder that cannot exist (root ignores permissions, so a path under a regular file)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "file").write_text("a regular file")
    rc, err = _main(["run", "taylor_green", *SMALL, "--out", where], capsys)
    assert rc == 2
    _one_line(err, f"sphmix: cannot write {where}: Not a directory")
    assert sorted(q.name for q in tmp_path.iterdir()) == ["file"]
    assert (tmp_path / "file").read_text() == "a regular file"


def test_output_that_is_a_directory_is_exit_2(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "run.nc").mkdir()
    rc, err = _main(["run", "taylor_green", *SMALL, "--out", "run.nc"], capsys)
    assert rc == 2
    _one_line(err, "sphmix: cannot write run.nc: Is a directory")


def test_unwritable_folder_found_by_the_probe_is_exit_2_before_the_first_step(tmp_path, monkeypatch, capsys):
    """The runner creates (and removes) a temporary before the loop; a read-only folder stops it there."""
    monkeypatch.chdir(tmp_path)
    real_open = os.open

    def read_only(path, flags, *a):
        if Path(path).name.startswith(".run.nc.tmp") and flags & os.O_CREAT:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(path))
        return real_open(path, flags, *a)

    monkeypatch.setattr(output.os, "open", read_only)
    steps = []
    from solver.simulation import Simulation
    step = Simulation.step
    monkeypatch.setattr(Simulation, "step", lambda self, dt: (steps.append(dt), step(self, dt))[1])
    rc, err = _main(["run", "taylor_green", *SMALL, "--quiet", "--out", "run.nc"], capsys)
    assert rc == 2
    _one_line(err, "sphmix: cannot write run.nc: Read-only file system")
    assert steps == []
    assert list(tmp_path.iterdir()) == []


def test_failed_state_that_cannot_be_written_is_named(tmp_path, monkeypatch, capsys):
    """A guard stop (exit 3) on a full disk: the line names the failure and that the state was not saved."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(output, "write_netcdf", _partial_then(OSError(errno.ENOSPC, "No space left on device")))
    rc, err = _main(["run", "taylor_green", "--set", "nx=20", "--set", "dt=0.04", "--set", "t_end=2",
                     "--quiet", "--out", "blow.nc"], capsys)
    assert rc == 3
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("sphmix: numerical failure: "), err
    assert lines[0].endswith("; the last good state was not saved: cannot write blow.failed.nc: "
                             "No space left on device")
    assert list(tmp_path.iterdir()) == []


def _warm_run(tmp_path):
    """The same command without a limit: it succeeds (so the failure below is the limit's), and the numba
    cache is written before the limited process runs."""
    r = _run(sphmix_cmd() + ["run", "taylor_green", *SMALL, "--quiet", "--out", "warm.nc"], tmp_path, _env())
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "warm.nc").stat().st_size > 20_000
    (tmp_path / "warm.nc").unlink()


def test_real_write_failure_file_size_limit(tmp_path):
    """A real failed write (RLIMIT_FSIZE 16 KiB: EFBIG inside HDF5, reported by netCDF4 as 'NetCDF: HDF
    error'): exit 3, one line naming the file, nothing left."""
    _warm_run(tmp_path)

    def limit():
        import resource

        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (16384, 16384))

    r = subprocess.run(sphmix_cmd() + ["run", "taylor_green", *SMALL, "--quiet", "--out", "sub/run.nc"],
                       cwd=tmp_path, env=_env(), capture_output=True, text=True, timeout=120, preexec_fn=limit)
    assert r.returncode == 3, r.stderr
    _one_line(r.stderr, "sphmix: cannot write sub/run.nc: NetCDF: HDF error")
    assert list((tmp_path / "sub").iterdir()) == []


def _can_mount_tmpfs(tmp_path):
    if shutil.which("unshare") is None:
        return False
    d = tmp_path / "probe"
    d.mkdir()
    r = subprocess.run(["unshare", "--mount", "--propagation", "private", "sh", "-c",
                        f"mount -t tmpfs -o size=16k tmpfs {d}"], capture_output=True)
    d.rmdir()
    return r.returncode == 0


def test_real_full_disk_on_a_small_tmpfs(tmp_path):
    """A 16 KiB tmpfs in a private mount namespace (needs root): the output does not fit. Exit 3, the line
    names the file and ENOSPC, and the file system holds nothing afterwards."""
    if not _can_mount_tmpfs(tmp_path):
        pytest.skip("cannot mount a tmpfs in a private mount namespace (needs root and unshare)")
    _warm_run(tmp_path)
    disk = tmp_path / "disk"
    disk.mkdir()
    cmd = shlex.join(sphmix_cmd() + ["run", "taylor_green", *SMALL, "--quiet", "--out", f"{disk}/run.nc"])
    script = (f"mount -t tmpfs -o size=16k tmpfs {disk} && {{ {cmd}; echo rc=$?; ls -A {disk}; "
              f"df -k {disk} | tail -1; }}")
    r = subprocess.run(["unshare", "--mount", "--propagation", "private", "sh", "-c", script], cwd=tmp_path,
                       env=_env(), capture_output=True, text=True, timeout=120)
    out = r.stdout.splitlines()
    assert out[0] == "rc=3", (r.stdout, r.stderr)
    assert len(out) == 2, r.stdout  # `ls -A` printed nothing: no partial file, no temporary
    assert out[1].split()[2] == "0", out[1]  # nothing used on the tmpfs
    _one_line(r.stderr, f"sphmix: cannot write {disk}/run.nc: No space left on device")


# ------------------------------------------------------------------------------------------ stale runs
def test_run_file_records_the_solver_hash(tmp_path):
    out = tmp_path / "run.nc"
    Runner(solver.build("taylor_green", parse_set(SMALL[1::2])), out, quiet=True).run()
    ds = _open(out)
    h = output.solver_hash()
    assert ds.attrs["solver_hash"] == h and re.fullmatch(r"[0-9a-f]{12}", h)
    assert "git_commit" in ds.attrs


def test_solver_hash_covers_every_solver_source(tmp_path):
    """Recomputed on a copy of solver/: equal for the copy, different after a one-byte edit of a scene file
    or of rates.py, and the same whatever __pycache__ holds."""
    from solver.source_hash import folder_hash as hash_of

    copy = tmp_path / "solver"
    shutil.copytree(output.SOLVER_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    real = output.SOLVER_DIR

    here = hash_of(real)
    assert hash_of(copy) == here
    (copy / "__pycache__").mkdir()
    (copy / "__pycache__" / "x.py").write_text("ignored")
    assert hash_of(copy) == here
    scene = sorted((copy / "scenes").glob("*.py"))[0]
    scene.write_bytes(scene.read_bytes() + b" ")
    edited = hash_of(copy)
    assert edited != here
    rates = copy / "rates.py"
    rates.write_bytes(rates.read_bytes() + b"#")
    assert hash_of(copy) not in (here, edited)
    assert output.solver_hash() == here


def test_numba_cache_is_keyed_by_the_solver_hash_unless_the_user_sets_one():
    """numba's cache only tracks a function's own file, so an edit of an inlined helper elsewhere would load stale
    code: importing solver points NUMBA_CACHE_DIR at a folder named by the source hash (a user's value wins)."""
    code = "import os, solver; print(os.environ['NUMBA_CACHE_DIR'])"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.strip().endswith(f"numba-{output.solver_hash()}")
    code = "import numba, os, solver; from numba.core import config; print(config.CACHE_DIR)"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.strip().endswith(f"numba-{output.solver_hash()}")  # numba imported first: its config re-read
    out = subprocess.run([sys.executable, "-c", code], env=dict(env, NUMBA_CACHE_DIR="/tmp/mine"),
                         capture_output=True, text=True, check=True).stdout
    assert out.strip() == "/tmp/mine"


def _checkpoint(tmp_path, after=2):
    """A checkpoint beside run.nc, as an interrupted run leaves it."""
    cfg = parse_set(["nx=12", "t_end=0.1", "checkpoint_interval=1e-9"])
    stop_after_checkpoints(Runner(solver.build("taylor_green", cfg), tmp_path / "run.nc", quiet=True), after)
    return ["--set", "nx=12", "--set", "t_end=0.1", "--set", "checkpoint_interval=1e-9"]


def test_resume_refuses_a_checkpoint_of_another_solver(tmp_path, monkeypatch, capsys):
    sets = _checkpoint(tmp_path)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr("solver.runner.solver_hash", lambda: "0123456789ab")
    rc, err = _main(["run", "taylor_green", *sets, "--quiet", "--resume", "--out", "run.nc"], capsys)
    assert rc == 2
    _one_line(err, f"sphmix: checkpoint run.nc.ckpt.npz was written by another solver (solver_hash "
                   f"{output.solver_hash()}, now 0123456789ab); delete it or run without --resume")
    assert sorted(q.name for q in tmp_path.iterdir()) == ["run.nc.ckpt.npz", "run.nc.ckpt.snaps"]


def test_damaged_checkpoint_is_one_line_and_exit_2(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "run.nc.ckpt.npz").write_bytes(b"PK\x03\x04 not really a zip file")
    rc, err = _main(["run", "taylor_green", *SMALL, "--quiet", "--resume", "--out", "run.nc"], capsys)
    assert rc == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("sphmix: checkpoint run.nc.ckpt.npz cannot be read ("), err
    assert lines[0].endswith("); delete it or run without --resume")
    assert not (tmp_path / "run.nc").exists()


# ------------------------------------------------------------------------------------------ --resume refusals
def _digests(folder):
    """name -> (sha256, mtime_ns) of every file in folder."""
    import hashlib

    return {q.name: (hashlib.sha256(q.read_bytes()).hexdigest(), q.stat().st_mtime_ns)
            for q in sorted(folder.iterdir())}


def _damage(path, how):
    """Damage a real checkpoint as a killed copy, a bad disk or a wrong file would; returns the expected reason
    (a regular expression) of the one-line message."""
    good = path.read_bytes()
    if how == "truncated":  # the first half: the zip directory at the end is gone
        path.write_bytes(good[:len(good) // 2])
        return re.escape(f"not a checkpoint: {len(good) // 2} bytes that are not an npz archive, truncated or "
                         f"damaged")
    if how == "garbage":  # starts like a .npy file, which np.load would try to parse
        junk = b"\x93NUMPY" + bytes(range(256)) * 3
        path.write_bytes(junk)
        return re.escape(f"not a checkpoint: {len(junk)} bytes that are not an npz archive, truncated or damaged")
    if how == "empty":
        path.write_bytes(b"")
        return re.escape("empty file")
    assert how == "bit_flip"  # the zip directory intact, one member's data changed
    import struct
    import zipfile

    with zipfile.ZipFile(path) as z:
        big = max(z.infolist(), key=lambda i: i.compress_size)  # the largest member: its data, not a header
    name_len, extra_len = struct.unpack("<HH", good[big.header_offset + 26:big.header_offset + 30])
    b = bytearray(good)
    b[big.header_offset + 30 + name_len + extra_len + big.compress_size // 2] ^= 0xFF
    path.write_bytes(bytes(b))
    return r"Bad CRC-32 for file '\w+\.npy'"


@pytest.mark.parametrize("how", ["truncated", "garbage", "empty", "bit_flip"])
def test_cli_resume_from_a_damaged_checkpoint_is_one_line_exit_2_and_touches_nothing(tmp_path, how):
    """A real `sphmix run --resume` process: exit 2, one line naming the checkpoint and that it cannot be read,
    no traceback, nothing on stdout; the checkpoint and an earlier file at --out stay byte for byte (and by
    mtime) as they were, and no other file appears. (Before: random bytes gave numpy's advice to load them
    with allow_pickle.)"""
    sets = _checkpoint(tmp_path)
    (tmp_path / "run.nc").write_bytes(b"an older result")
    reason = _damage(tmp_path / "run.nc.ckpt.npz", how)
    before = _digests(tmp_path)
    r = _run(sphmix_cmd() + ["run", "taylor_green", *sets, "--resume", "--out", "run.nc"], tmp_path, _env())
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert re.fullmatch(rf"sphmix: checkpoint run\.nc\.ckpt\.npz cannot be read \({reason}\); delete it or run "
                        rf"without --resume", lines[0]), lines[0]
    assert _digests(tmp_path) == before


def test_damaged_checkpoint_under_mpiexec_is_one_line_from_rank_0(tmp_path, mpi2):
    sets = _checkpoint(tmp_path)
    reason = _damage(tmp_path / "run.nc.ckpt.npz", "truncated")
    before = _digests(tmp_path)
    r = _run(mpi2 + sphmix_cmd() + ["run", "taylor_green", *sets, "--resume", "--out", "run.nc"], tmp_path,
             mpi_env())
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    lines = _sphmix_lines(r.stderr)
    assert len(lines) == 1, r.stderr
    assert re.fullmatch(rf"sphmix: checkpoint run\.nc\.ckpt\.npz cannot be read \({reason}\); delete it or run "
                        rf"without --resume", lines[0]), lines[0]
    assert _digests(tmp_path) == before


@pytest.mark.parametrize("change,named", [
    (["nx=14"], "nx = 12 in the checkpoint, 14 now"),
    (["nx=14", "t_end=0.2"], "nx = 12 in the checkpoint, 14 now; t_end = 0.1 in the checkpoint, 0.2 now"),
    (["snapshot_times=[0.05]"], "snapshot_times = None in the checkpoint, [0.05] now"),
])
def test_cli_resume_with_another_configuration_names_the_keys(tmp_path, change, named):
    """The checkpoint of nx = 12, t_end = 0.1 resumed by a real `sphmix run --resume` with other values: exit 2
    and one line naming each key that differs with both values; the block grid is not one of them (any rank
    count resumes), and nothing on disk changes. (Before: "was written for a different configuration", no
    key.)"""
    sets = _checkpoint(tmp_path)
    (tmp_path / "run.nc").write_bytes(b"an older result")
    before = _digests(tmp_path)
    args = sets + [a for kv in change for a in ("--set", kv)] + ["--set", "decomposition=1x1"]  # the last wins
    r = _run(sphmix_cmd() + ["run", "taylor_green", *args, "--quiet", "--resume", "--out", "run.nc"], tmp_path,
             _env())
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""
    _one_line(r.stderr, f"sphmix: checkpoint run.nc.ckpt.npz was written for a different configuration ({named}); "
                        f"rerun with the checkpoint's values to resume it, or without --resume to start afresh")
    assert _digests(tmp_path) == before


def test_a_zombie_writer_counts_as_gone():
    """A killed process that nobody has reaped yet (a zombie) writes nothing: its temporaries are stale."""
    from solver.output import pid_alive

    child = subprocess.Popen([sys.executable, "-c", "pass"])
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:  # exited but not waited for: a zombie
        if Path(f"/proc/{child.pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z":
            break
        time.sleep(0.01)
    assert not pid_alive(child.pid)
    child.wait()
    assert not pid_alive(child.pid)
    assert pid_alive(os.getpid())
