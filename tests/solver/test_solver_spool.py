"""The frame spool (solver/spool.py): snapshots and tracks frames stream to `<out>.ckpt.snaps` instead of memory
and the checkpoint.

* Many snapshots: the checkpoint does not grow with the frames taken, and the frames held in memory stay within
  the spool's budget (tracemalloc over the run).
* Stopped after frames were spooled past the last checkpoint, then resumed: the output equals an uninterrupted
  run (the frames after the checkpoint's mark are dropped and taken again).
* A checkpoint whose spool file is missing, shorter than recorded, of another run or damaged: one line, exit 2,
  nothing on disk changes.
* After a successful run only the output remains; a numerical failure's .failed.nc holds the spooled frames.
* The streamed writer makes the same file as the in-memory one (netCDF schema, encodings, values).
"""
import errno
import hashlib
import os
import re
import tracemalloc

import netCDF4
import numpy as np
import pytest
import xarray as xr

import solver
import solver.spool
from solver import output
from solver.cli import main
from solver.runner import PROCESS_ATTRS, Runner

TG = {"nx": 16, "t_end": 0.04, "checkpoint_interval": 1e-9, "jitter": 0.2}
FORCED = {"n": 20, "t_end": 0.3, "diag_every": 5, "n_snapshots": 6, "tracks_every": 3, "tracks_start": 0.05,
          "tracks_particles": 40, "snapshot_accelerations": True, "checkpoint_interval": 1e-9}


class Stop(KeyboardInterrupt):
    pass


def _load(path):
    with xr.open_dataset(path) as ds:
        return ds.load()


def _assert_same_run(a, b):
    assert list(a.variables) == list(b.variables) and dict(a.sizes) == dict(b.sizes)
    for name in a.variables:
        assert a[name].dims == b[name].dims, name
        assert np.array_equal(a[name].values, b[name].values), name
    for k in set(a.attrs) | set(b.attrs):
        if k not in PROCESS_ATTRS + ("threads",):
            assert a.attrs.get(k) == b.attrs.get(k), k


def _files(folder):
    return sorted(q.name for q in folder.iterdir())


@pytest.fixture
def spill(monkeypatch):
    """Every frame goes to the spool file at once (a memory budget of 0 bytes)."""
    monkeypatch.setattr(solver.spool, "BUFFER_BYTES", 0)


def _frame_bytes(sim):
    return sum(a.nbytes for a in sim.particles().values())


# ------------------------------------------------------------------------------------------ many snapshots
def _traced_outside_the_neighbour_list():
    """Traced bytes less the neighbour list's: its scratch buffers grow (once, doubling a chunk that overflows) when
    the particle arrangement changes, whatever the snapshots do."""
    snap = tracemalloc.take_snapshot().filter_traces([tracemalloc.Filter(False, "*neighbours.py")])
    return sum(stat.size for stat in snap.statistics("filename"))


def test_checkpoint_and_memory_do_not_grow_with_the_snapshots(tmp_path, monkeypatch):
    """40 snapshots, a checkpoint after each: from the 5th to the 40th the checkpoint grows by less than one frame
    (before the spool it held every frame: 35 frames more) and has the same members; with a budget of 3 frames
    the memory traced during the run grows by less than 2 frames from the 10th to the 40th (before: 30; the
    neighbour list's buffers settle in the first steps)."""
    sim = solver.build("taylor_green", dict(TG, nx=32, n_snapshots=40, checkpoint_interval=0))
    frame = _frame_bytes(sim)  # 74 kB: large beside what a step, a diagnostics row or an index entry allocate
    monkeypatch.setattr(solver.spool, "BUFFER_BYTES", 3 * frame)
    runner = Runner(sim, tmp_path / "run.nc", quiet=True)
    seen = []
    record = runner._record_snapshot

    def record_then_checkpoint():
        record()
        runner.save_checkpoint()
        with np.load(runner.checkpoint_path) as z:
            members = sorted(z.files) if len(seen) in (4, 39) else None
        seen.append((runner.checkpoint_path.stat().st_size, members, _traced_outside_the_neighbour_list(),
                     runner.spool._pending_bytes))

    runner._record_snapshot = record_then_checkpoint
    tracemalloc.start()
    try:
        runner.run()
    finally:
        tracemalloc.stop()
    assert len(seen) == 41  # t = 0, 39 between, t_end
    (size5, members5, _, _), (size40, members40, mem40, _) = seen[4], seen[39]
    assert members5 == members40
    assert size40 - size5 < frame, (size5, size40, frame)
    mem10 = seen[9][2]
    assert mem40 - mem10 < 2 * frame, (mem10, mem40, frame)
    assert max(s[3] for s in seen) <= 3 * frame  # a checkpoint leaves nothing pending
    ds = _load(tmp_path / "run.nc")
    assert ds.sizes["snapshot"] == 41 and _files(tmp_path) == ["run.nc"]


def test_frames_beyond_the_budget_leave_memory_between_checkpoints(tmp_path, monkeypatch):
    """Without checkpoints the spool file appears once the frames exceed the budget, and the frames in memory
    stay below it; the run's file is the same as with every frame in memory."""
    cfg = dict(TG, n_snapshots=12, checkpoint_interval=0)
    ref = tmp_path / "ref" / "run.nc"
    Runner(solver.build("taylor_green", cfg), ref, quiet=True).run()
    sim = solver.build("taylor_green", cfg)
    frame = _frame_bytes(sim)
    monkeypatch.setattr(solver.spool, "BUFFER_BYTES", 2 * frame)
    runner = Runner(sim, tmp_path / "run.nc", quiet=True)
    held = []
    record = runner._record_snapshot

    def record_and_look():
        record()
        held.append((runner.spool._pending_bytes, runner.spool_path.exists()))

    runner._record_snapshot = record_and_look
    runner.run()
    assert max(h[0] for h in held) <= 2 * frame
    assert not held[0][1] and held[-1][1]  # the file appears only when the budget is exceeded
    assert _files(tmp_path) == ["ref", "run.nc"]
    _assert_same_run(_load(tmp_path / "run.nc"), _load(ref))


# ------------------------------------------------------------------------------------------ resume
@pytest.fixture(scope="module")
def forced_reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("forced_ref") / "ref.nc"
    Runner(solver.build("forced_box", FORCED), out, quiet=True).run()
    ds = _load(out)
    assert ds.sizes["snapshot"] == 7 and ds.sizes["frame"] > 10 and "afx" in ds
    return ds


def _stop_after_snapshot(runner, k):
    """Stop (as a kill would) right after the k-th snapshot was spooled, before the next checkpoint."""
    record, n = runner._record_snapshot, {"k": 0}

    def record_then_stop():
        record()
        n["k"] += 1
        if n["k"] == k:
            raise Stop

    runner._record_snapshot = record_then_stop


@pytest.mark.parametrize("budget", ["spill", "memory"])
def test_resume_after_spooled_frames_equals_an_uninterrupted_run(tmp_path, monkeypatch, forced_reference, budget):
    """Stopped right after the 4th snapshot (and tracks frames) went to the spool file, past the last
    checkpoint's mark; the resume drops them, takes them again and the file equals the uninterrupted run's
    (snapshots with accelerations, tracks, diagnostics, attributes). With the default budget the frames reach
    the file at each checkpoint only."""
    if budget == "spill":
        monkeypatch.setattr(solver.spool, "BUFFER_BYTES", 0)
    out = tmp_path / "run.nc"
    runner = Runner(solver.build("forced_box", FORCED), out, quiet=True)
    _stop_after_snapshot(runner, 4)
    with pytest.raises(Stop):
        runner.run()
    ckpt, spool = runner.checkpoint_path, runner.spool_path
    assert _files(tmp_path) == [ckpt.name, spool.name]
    with np.load(ckpt) as z:
        size, n_snaps, n_tracks = (int(v) for v in z["spool"])
    assert n_snaps == 3 and n_tracks > 0  # the checkpoint before the 4th snapshot
    if budget == "spill":
        assert spool.stat().st_size > size  # the 4th snapshot is in the file, after the mark
    else:
        assert spool.stat().st_size == size  # it was still in memory
    Runner(solver.build("forced_box", FORCED), out, quiet=True).run(resume=True)
    assert _files(tmp_path) == [out.name]
    _assert_same_run(_load(out), forced_reference)


def _checkpoint(tmp_path):
    """A checkpoint and its spool file beside run.nc (stopped after 3 snapshots), every frame in the file."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(solver.spool, "BUFFER_BYTES", 0)
        runner = Runner(solver.build("taylor_green", dict(TG, n_snapshots=6)), tmp_path / "run.nc", quiet=True)
        _stop_after_snapshot(runner, 3)
        with pytest.raises(Stop):
            runner.run()
    return [a for k, v in dict(TG, n_snapshots=6).items() for a in ("--set", f"{k}={v!r}")]


def _digests(folder):
    return {q.name: (hashlib.sha256(q.read_bytes()).hexdigest(), q.stat().st_mtime_ns)
            for q in sorted(folder.iterdir())}


def _damage_spool(spool, how, tmp_path):
    """Damage the spool as a lost, cut, swapped or corrupted file would; returns the expected reason."""
    with np.load(tmp_path / "run.nc.ckpt.npz") as z:
        size = int(z["spool"][0])
    if how == "missing":
        spool.unlink()
        return re.escape(f"its frame spool {spool.name} is missing")
    if how == "short":
        spool.write_bytes(spool.read_bytes()[:size // 2])
        return re.escape(f"its frame spool {spool.name} holds {size // 2} bytes, fewer than the {size} it recorded")
    if how == "other_run":  # another run's spool file: another token in its HEAD record
        with open(spool, "r+b") as f:
            f.read(4)
            _, at = solver.spool._read_header(f)
            f.seek(at)
            f.write(b"0123456789abcdef")
        return r"its frame spool run\.nc\.ckpt\.snaps belongs to another run \(token 0123456789abcdef, the " \
               r"checkpoint's [0-9a-f]{16}\)"
    assert how == "damaged"  # a record's tag overwritten
    b = bytearray(spool.read_bytes())
    second = b.index(b"SNAP", b.index(b"SNAP") + 4)
    b[second:second + 4] = b"XXXX"
    spool.write_bytes(bytes(b))
    return re.escape(f"its frame spool {spool.name} is damaged at byte {second}")


@pytest.mark.parametrize("how", ["missing", "short", "other_run", "damaged"])
def test_resume_with_a_bad_spool_is_one_line_exit_2_and_touches_nothing(tmp_path, monkeypatch, capsys, how):
    sets = _checkpoint(tmp_path)
    (tmp_path / "run.nc").write_bytes(b"an older result")
    reason = _damage_spool(tmp_path / "run.nc.ckpt.snaps", how, tmp_path)
    before = _digests(tmp_path)
    monkeypatch.chdir(tmp_path)
    rc = main(["run", "taylor_green", *sets, "--quiet", "--resume", "--out", "run.nc"])
    err = capsys.readouterr().err
    assert rc == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert re.fullmatch(rf"sphmix: checkpoint run\.nc\.ckpt\.npz cannot be read \({reason}\); delete it or run "
                        rf"without --resume", lines[0]), lines[0]
    assert _digests(tmp_path) == before


def test_a_fresh_run_replaces_an_earlier_checkpoint_and_spool(tmp_path, monkeypatch):
    """Without --resume the run starts afresh: when its spool file is created, the earlier checkpoint (which
    records the earlier spool) goes; the run ends with only its output."""
    _checkpoint(tmp_path)
    monkeypatch.setattr(solver.spool, "BUFFER_BYTES", 0)
    runner = Runner(solver.build("taylor_green", dict(TG, n_snapshots=6, checkpoint_interval=0)),
                    tmp_path / "run.nc", quiet=True)
    _stop_after_snapshot(runner, 2)
    with pytest.raises(Stop):
        runner.run()
    assert _files(tmp_path) == []  # no checkpoint of this run: its spool went too
    Runner(solver.build("taylor_green", dict(TG, n_snapshots=6)), tmp_path / "run.nc", quiet=True).run(resume=True)
    assert _files(tmp_path) == ["run.nc"]


# ------------------------------------------------------------------------------------------ failures
def _fail_after(sim, t_fail):
    step = sim.step

    def guarded(dt):
        if sim.time > t_fail:
            raise solver.NumericalFailure("a test guard", sim.n_steps, sim.time)
        step(dt)

    sim.step = guarded


@pytest.mark.parametrize("checkpoints", [False, True])
def test_numerical_failure_writes_the_spooled_frames(tmp_path, spill, forced_reference, checkpoints):
    """A guard stops the run at t > 0.2: the .failed.nc holds the snapshots and tracks frames taken before
    the last good state (from the spool file), equal to the uninterrupted run's, and that state. The spool
    file stays only beside a checkpoint of the run (which a resume could use)."""
    sim = solver.build("forced_box", dict(FORCED, checkpoint_interval=1e-9 if checkpoints else 0))
    _fail_after(sim, 0.2)
    runner = Runner(sim, tmp_path / "run.nc", quiet=True)
    with pytest.raises(solver.NumericalFailure):
        runner.run()
    expected = ["run.failed.nc"] + (["run.nc.ckpt.npz", "run.nc.ckpt.snaps"] if checkpoints else [])
    assert _files(tmp_path) == expected
    ds, ref = _load(tmp_path / "run.failed.nc"), forced_reference
    t_good = float(ds["snapshot_time"][-1])
    earlier = ref["snapshot_time"].values < t_good
    assert earlier.sum() == 4 and ds.sizes["snapshot"] == 5  # t = 0, 0.05, 0.1, 0.15 and the last good state
    for k in ("x", "y", "u", "v", "rho", "p", "ax", "afy"):
        assert np.array_equal(ds[k].values[:-1], ref[k].values[earlier]), k
    frames = ref["frame_time"].values <= t_good + 1e-12
    assert ds.sizes["frame"] == frames.sum() > 10
    assert np.array_equal(ds["track_x"].values, ref["track_x"].values[frames])


# ------------------------------------------------------------------------------------------ the file
def _schema(path):
    """Everything netCDF says about a file except its data: dimensions, variables in order with type, dims,
    storage, filters and attributes (with their types), global attributes."""
    with netCDF4.Dataset(path) as nc:
        return ({k: (len(d), d.isunlimited()) for k, d in nc.dimensions.items()},
                [(k, v.dtype, v.dimensions, v.chunking(), v.filters(),
                  [(a, repr(v.getncattr(a))) for a in v.ncattrs()]) for k, v in nc.variables.items()],
                [(a, type(nc.getncattr(a)).__name__) for a in nc.ncattrs()], nc.data_model)


def test_streamed_writer_makes_the_same_file_as_the_in_memory_one(tmp_path):
    """write_run_file (placeholders, then one frame at a time) and write_atomic(build_dataset(...)) (every
    frame in memory, xarray's to_netcdf) give the same netCDF: schema, encodings and values."""
    rng = np.random.default_rng(1)
    n, k = 50, 7

    def snap(t):
        d = {v: rng.random(n) for v in ("x", "y", "u", "v", "rho", "p", "ax", "ay")}
        return dict(d, id=np.arange(n, dtype=np.int64), kind=(np.arange(n) % 5 == 0).astype(np.int8), time=t)

    snaps = [snap(0.1 * i) for i in range(4)]
    frames = [{"time": 0.05 * i, "x": rng.random(k).astype(np.float32), "y": rng.random(k).astype(np.float32)}
              for i in range(6)]
    diag = [{"time": 0.1 * i, "kinetic_energy": float(i), "dt": 0.01} for i in range(5)]
    units = {"length": "m", "time": "s", "velocity": "m s-1", "density": "kg m-3"}
    attrs = {"scene": "test", "n_steps": 12, "h": 0.5, "config": "a: 1\n"}
    tracks = (np.arange(k, dtype=np.int64) * 3, frames)
    output.write_atomic(output.build_dataset(diag, snaps, attrs, units, tracks=tracks), tmp_path / "memory.nc")
    output.write_run_file(tmp_path / "streamed.nc", diag, snaps, attrs, units, tracks=tracks)
    assert _schema(tmp_path / "memory.nc") == _schema(tmp_path / "streamed.nc")
    a, b = _load(tmp_path / "memory.nc"), _load(tmp_path / "streamed.nc")
    assert a.identical(b)
    _assert_same_run(a, b)


def test_full_disk_while_spooling_is_one_line_exit_3_and_the_checkpoint_still_resumes(tmp_path, monkeypatch,
                                                                                      capsys, spill):
    """ENOSPC half-way through a frame of the spool file: exit 3, one line naming the spool; the last checkpoint
    and the spool it records stay, and --resume continues to the uninterrupted run's file."""
    sets = [a for k, v in dict(TG, n_snapshots=6).items() for a in ("--set", f"{k}={v!r}")]
    monkeypatch.chdir(tmp_path)
    write, calls = solver.spool.npy.write_array, {"n": 0}

    def write_until_full(f, rec, **kw):  # numpy's savez (the checkpoint) writes through it too
        calls["n"] += str(getattr(f, "name", "")).endswith(".ckpt.snaps")
        if calls["n"] == 4:  # the spool's header, then its third snapshot
            f.write(b"\x93NUMPY half a record")
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        write(f, rec, **kw)

    with monkeypatch.context() as mp:
        mp.setattr(solver.spool.npy, "write_array", write_until_full)
        rc = main(["run", "taylor_green", *sets, "--quiet", "--out", "run.nc"])
    err = capsys.readouterr().err
    assert rc == 3
    assert [ln for ln in err.splitlines() if ln.strip()] == [
        "sphmix: cannot write run.nc.ckpt.snaps: No space left on device"], err
    assert _files(tmp_path) == ["run.nc.ckpt.npz", "run.nc.ckpt.snaps"]
    assert main(["run", "taylor_green", *sets, "--quiet", "--resume", "--out", "run.nc"]) == 0
    assert _files(tmp_path) == ["run.nc"]
    Runner(solver.build("taylor_green", dict(TG, n_snapshots=6)), tmp_path / "ref" / "run.nc", quiet=True).run()
    _assert_same_run(_load(tmp_path / "run.nc"), _load(tmp_path / "ref" / "run.nc"))
