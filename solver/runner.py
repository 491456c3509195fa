"""Run a simulation to t_end: advance, maybe diagnose, maybe snapshot, maybe checkpoint, report progress.

Under MPI every rank runs the loop (the simulation's methods are collective); rank 0 alone prints, decides
when to checkpoint (and tells the others) and writes files.

SIGTERM and SIGINT during run() only note the signal; after the step in progress the ranks agree (one
collective per step, which also carries rank 0's checkpoint decision) and stop together: a checkpoint, then
Interrupted (exit 128 + signal). A second signal stops at once, without a new checkpoint.

The files of a run with --out OUT.nc, all in OUT's folder, written by rank 0:
* OUT.nc, the run file: written once at the end, atomically, one snapshot at a time from the spool (memory does
  not grow with the number of frames); then the checkpoint and the spool are removed.
* OUT.nc.ckpt.npz, the checkpoint (every checkpoint_interval seconds and on SIGTERM / SIGINT): the state, the
  diagnostics rows and the spool's mark; written atomically, it replaces the previous one.
* OUT.nc.ckpt.snaps, the spool (solver.spool): the snapshots and tracks frames. They stay in memory up to
  solver.spool.BUFFER_BYTES (a short run without checkpoints never creates the file), then are appended; every
  checkpoint first appends what is pending and records the file's valid length. The file exists while a
  checkpoint of this run may need it: removed with the checkpoint after a successful run, and at the end of a
  run that wrote no checkpoint; kept beside the checkpoint after a stop, a numerical failure or a failed write,
  for --resume (which cuts it back to the checkpoint's length and appends). A run without --resume that creates
  it removes an earlier run's checkpoint, which could not resume without the earlier spool.
* OUT.failed.nc after a numerical failure (never OUT.nc): the last good state, with the frames taken before it.
* `.NAME.tmpPID` temporaries of the atomic writes (solver.output); those a killed run left behind are removed
  by the next run of the same output.
Bad input, a checkpoint of another configuration or solver, and an unreadable checkpoint or spool stop before
any of these files is touched (InputError, exit 2)."""
import contextlib
import signal
import sys
import threading
import time
import zipfile
from pathlib import Path

import numba
import numpy as np

from .version import __version__
from .errors import InputError, Interrupted, NumericalFailure, OutputError
from .jit import JIT_MODE
from .output import (check_writable, config_yaml, git_commit, remove_stale_temporaries, solver_hash,
                     write_npz_atomic, write_run_file)
from .spool import SUFFIX as SPOOL_SUFFIX, Spool, SpoolMismatch
from .threading_layer import layer_in_use

TIME_EPS = 1e-12
# attributes that describe this process's run (clock, traffic, threading layer), not the result: they differ
# between a resumed and an uninterrupted run, or between rank counts (a process that ran no parallel loop records
# the layer it asked for)
PROCESS_ATTRS = ("wall_time_s", "loop_time_s", "step_time_median_s", "ghost_time_s", "ghost_fraction",
                 "comm_bytes_per_rank_per_step", "comm_messages_per_rank_per_step", "threading_layer")


def snapshot_schedule(params):
    t_end = params["t_end"]
    if params.get("snapshot_times"):
        ts = sorted({float(t) for t in params["snapshot_times"] if 0.0 < t < t_end})
    else:
        k = params["n_snapshots"]
        ts = list(np.linspace(0.0, t_end, k + 1)[1:-1])
    return ts + [t_end]


def check_stiffness(sim):
    """Refuse a run whose estimated step count exceeds max_steps (exit 2), unless allow_stiff."""
    p = sim.params
    dt = sim.next_dt()
    steps = p["t_end"] / dt
    if steps > p["max_steps"] and not p["allow_stiff"]:
        raise InputError(
            f"stiff case refused: about {steps:,.0f} steps to t_end = {p['t_end']:g} exceed max_steps = "
            f"{p['max_steps']:,}; dt = {dt:.3g} is set by the {sim.dt_limiter} condition "
            f"(set allow_stiff=true to run anyway, or raise max_steps)")
    return steps, dt, sim.dt_limiter


MISSING = object()


def config_differences(saved_yaml, params):
    """The keys whose values differ between a checkpoint's configuration and this run's, as (key, saved, now)
    in key order (MISSING for a key that one side lacks); the block grid does not count (any rank count
    resumes)."""
    import yaml

    saved = yaml.safe_load(saved_yaml)
    if not isinstance(saved, dict):
        raise ValueError("its configuration is not a mapping")
    now = yaml.safe_load(config_yaml(params))
    keys = (set(saved) | set(now)) - {"decomposition"}
    return [(k, saved.get(k, MISSING), now.get(k, MISSING)) for k in sorted(keys)
            if saved.get(k, MISSING) != now.get(k, MISSING)]


def same_config(saved_yaml, params):
    """A checkpoint resumes the same run: every key equal except the block grid (any rank count resumes)."""
    return not config_differences(saved_yaml, params)


def _mismatch(path, diffs):
    """One line: the checkpoint and each key that differs, with both values."""
    def show(v):
        return "(no such key)" if v is MISSING else repr(v)

    keys = "; ".join(f"{k} = {show(a)} in the checkpoint, {show(b)} now" for k, a, b in diffs)
    return (f"checkpoint {path} was written for a different configuration ({keys}); rerun with the checkpoint's "
            f"values to resume it, or without --resume to start afresh")


class StopRequests:
    """While active (a context manager, main thread only), SIGTERM and SIGINT (unless ignored by the parent)
    set `pending` to the signal number instead of ending the process; a second one raises Interrupted at once
    (`where` gives its step and time, `kept` the checkpoint that remains). The previous handlers come back on
    exit."""

    SIGNALS = (signal.SIGTERM, signal.SIGINT)

    def __init__(self, where=lambda: (0, 0.0), kept=lambda: None):
        self.pending = 0
        self.where = where
        self.kept = kept
        self._previous = {}

    def _note(self, signum, frame):
        if self.pending:
            step, t = self.where()
            raise Interrupted(signum, step, t, checkpoint=None, kept=self.kept())
        self.pending = int(signum)

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in self.SIGNALS:
                if signal.getsignal(sig) != signal.SIG_IGN:  # an ignored signal (nohup, `&`) stays ignored
                    self._previous[sig] = signal.signal(sig, self._note)
        return self

    def __exit__(self, *exc):
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous = {}
        return False


class Tracks:
    """Positions of tracked fluid particles every `tracks_every` steps in [tracks_start, tracks_end] (float32, on
    rank 0), for pair dispersion (Section 6.2.7). The tracked ids are every fluid particle or a sample of
    `tracks_particles` drawn with the run's seed; the first frame is the first due step at or after tracks_start.
    The frames go to the run's spool, like the snapshots."""

    def __init__(self, sim):
        p = sim.params
        self.every = int(p.get("tracks_every", 0) or 0)
        self.start = float(p.get("tracks_start", 0.0) or 0.0)
        end = p.get("tracks_end")
        self.end = float(p["t_end"] if end is None else end)
        self.ids = None
        if self.every:
            fluid = np.flatnonzero(sim.setup.kind == 0)
            k = int(p.get("tracks_particles", 0) or 0)
            if 0 < k < fluid.size:
                fluid = np.sort(np.random.default_rng(p["seed"]).choice(fluid, k, replace=False))
            self.ids = fluid.astype(np.int64)

    def due(self, sim):
        return (self.every > 0 and sim.n_steps % self.every == 0
                and self.start - 1e-12 <= sim.time <= self.end + 1e-12)

    def frame(self, sim):
        """The tracked positions now (collective): {time, x, y} on rank 0, None elsewhere."""
        d = sim._gather_sorted(("x", "y"))  # collective; sorted by id on rank 0
        if d is None:
            return None
        at = np.searchsorted(d["id"], self.ids)
        return {"time": sim.time, "x": d["x"][at].astype(np.float32), "y": d["y"][at].astype(np.float32)}


class Runner:
    def __init__(self, sim, out, quiet=False, progress_every=2.0):
        self.sim = sim
        self.out = Path(out)
        self.quiet = quiet
        self.progress_every = progress_every
        self.diag = []
        self.spool = None  # rank 0, from the start of run(): the snapshots and tracks frames (solver.spool)
        self.spooled = False  # a checkpoint of this run records the spool file
        self.tracks = Tracks(sim)
        self.targets = snapshot_schedule(sim.params)
        self.next_target = 0
        self.loop_time = 0.0
        self.comm = sim.comm
        self.step_times = []
        self.checkpoint_path = self.out.with_name(self.out.name + ".ckpt.npz")
        self.spool_path = self.out.with_name(self.out.name + SPOOL_SUFFIX)
        self.failed_path = self.out.with_name(self.out.stem + ".failed.nc")
        self.solver_hash = solver_hash()  # the sources as they are now, before the run
        self.stops = StopRequests()

    # ---------------------------------------------------------- records
    def _record_diag(self):
        row = self.sim.diagnostics()
        row["time"] = self.sim.time
        self.diag.append(row)

    def _record_snapshot(self):
        s = self.sim.particles()  # collective
        if s is not None:  # rank 0
            s["time"] = self.sim.time
        self._spool_append("snapshot", s)

    def _record_tracks(self):
        if self.tracks.due(self.sim):
            self._spool_append("tracks", self.tracks.frame(self.sim))

    def _spool_append(self, kind, frame):
        """Collective: rank 0 hands the frame to the spool; a failed write of the spool file is OutputError
        (exit 3) on every rank."""
        failure = None
        if frame is not None:
            try:
                self.spool.append(kind, frame)
            except OutputError as e:
                failure = e.reason
        self._raise_if_failed(self.spool_path, failure)

    def _raise_if_failed(self, path, failure, exit_code=3):
        """Rank 0's write failure (None or the reason), as OutputError on every rank."""
        if self.comm.size > 1:
            failure = self.comm.bcast(failure)
        if failure is not None:
            raise OutputError(path, failure, exit_code=exit_code)

    def _new_spool(self):
        """Rank 0: an empty spool for a run from t = 0. When its file is created, a checkpoint that an earlier
        run left is removed: it could not resume without the spool file it recorded."""
        if self.comm.is_root:
            self.spool = Spool(self.spool_path, on_create=lambda: self.checkpoint_path.unlink(missing_ok=True))

    def _release_spool(self):
        """Rank 0, at the end of run() however it ends: close the spool; its file stays only while a checkpoint
        of this run records it."""
        if self.spool is None:
            return
        with contextlib.suppress(OSError):
            if self.spooled and self.checkpoint_path.exists():
                self.spool.close()
            else:
                self.spool.remove()

    def _tracks_output(self, until=None):
        """(ids, frames) for build_dataset, or None when no frame was tracked (up to `until` if given)."""
        frames = self.spool.frames("tracks", until=until)
        return (self.tracks.ids, frames) if len(frames) else None

    def comm_stats(self):
        """Timing and traffic of the ranks (collective): ghost time is the slowest rank's, volumes are means."""
        d = self.sim.domain
        c = self.comm
        steps = max(self.sim.n_steps - self.steps_at_start, 1)
        ghost = float(c.max(d.comm_time))
        sent = c.sum(np.array([d.comm_bytes, d.comm_messages], float)) / c.size
        times = self.step_times[2:] or self.step_times
        return {
            "ranks": c.size, "decomposition": d.label,
            "step_time_median_s": float(np.median(times)) if times else 0.0,
            "ghost_time_s": ghost, "ghost_fraction": ghost / self.loop_time if self.loop_time > 0 else 0.0,
            "comm_bytes_per_rank_per_step": float(sent[0]) / steps,
            "comm_messages_per_rank_per_step": float(sent[1]) / steps,
        }

    def attrs(self, wall_time, stats):
        s = self.sim
        return stats | {
            "scene": s.params["scene"], "config": config_yaml(s.params), "sphmix_version": __version__,
            "git_commit": git_commit(), "solver_hash": self.solver_hash, "n_fluid": s.n_fluid,
            "n_boundary": s.n_boundary, "n_steps": s.n_steps,
            "wall_time_s": wall_time, "loop_time_s": self.loop_time, "threads": numba.get_num_threads(),
            "jit": JIT_MODE, "threading_layer": layer_in_use(),
            "seed": s.params["seed"], "nu": s.setup.nu, "dp": s.dp, "h": s.h,
            "rho_ref": s.rho_fluid, "velocity_scale": s.U, "sound_speed": s.c_fluid,
            "domain_xmin": s.xlo, "domain_xmax": s.xhi, "domain_ymin": s.ylo, "domain_ymax": s.yhi,
            "periodic_x": int(s.periodic_x), "periodic_y": int(s.periodic_y),
            "numba_version": numba.__version__, "numpy_version": np.__version__,
            "python_version": sys.version.split()[0],
            "units_length": s.setup.units["length"], "units_time": s.setup.units["time"],
            "fluid_mass": s.fluid_mass,
        } | self.forcing_attrs() | ({"n_boundary_force": s.bforce.n} if s.bforce is not None else {}) \
            | dict(s.setup.attrs)

    def forcing_attrs(self):
        f = self.sim.forcing
        if f is None or not hasattr(f, "power_bound"):
            return {}
        return {"forcing": f.describe(), "forcing_power_bound": f.power_bound(),
                "forcing_mean_square": f.mean_square_force(), "forcing_modes_count": f.n_modes,
                "forcing_amplitude_length": f.La}  # L in (6.1.10)'s amplitude: 2 = the width reading, 1 = literal

    # ---------------------------------------------------------- checkpoint
    def save_checkpoint(self):
        """Collective: rank 0 writes the whole state atomically. A failed write raises OutputError on every
        rank (exit 3); the previous checkpoint, if any, stays as it was."""
        d = self.sim.state_dict()  # collective; None except on rank 0
        failure = None
        if d is not None:
            d["runner"] = np.array([self.next_target, self.loop_time])
            d["config"] = np.array(config_yaml(self.sim.params))
            d["solver_hash"] = np.array(self.solver_hash)
            d["diag_keys"] = np.array(list(self.diag[0].keys()))
            d["diag"] = np.array([[r[k] for k in self.diag[0]] for r in self.diag])
            try:
                self.spool.flush()  # the frames so far into the spool file, which the checkpoint records
                token, size, n_snaps, n_tracks = self.spool.mark()
                d["spool"] = np.array([size, n_snaps, n_tracks])
                d["spool_token"] = np.array(token)
                write_npz_atomic(self.checkpoint_path, d)
                self.spooled = True
            except OutputError as e:
                failure = (e.path, e.reason)
        if self.comm.size > 1:
            failure = self.comm.bcast(failure)
        if failure is not None:
            raise OutputError(*failure)

    def load_checkpoint(self):
        """Every rank reads the checkpoint, rank 0 its spool file. Anything wrong with them is InputError (exit 2,
        one line) before any file is touched: unreadable (damaged, truncated, not a checkpoint), written for
        another configuration (the keys are named) or by another solver, a spool file missing, shorter than
        recorded, of another run or damaged."""
        import yaml

        path = self.checkpoint_path

        def unreadable(why):
            if isinstance(why, KeyError):  # np.load: "x is not a file in the archive"; a dict: the bare key
                why = str(why.args[0]) if " " in str(why.args[0]) else f"{why.args[0]} is missing"
            why = str(why) or type(why).__name__
            return InputError(f"checkpoint {path} cannot be read ({why}); delete it or run without --resume")

        try:
            if not zipfile.is_zipfile(path):  # np.load would take such bytes for a pickle and say so
                size = path.stat().st_size
                raise unreadable("empty file" if size == 0 else f"not a checkpoint: {size} bytes that are not an "
                                 f"npz archive, truncated or damaged")
            with np.load(path, allow_pickle=False) as z:
                diffs = config_differences(str(z["config"]), self.sim.params)
                if diffs:
                    raise InputError(_mismatch(path, diffs))
                saved = str(z["solver_hash"]) if "solver_hash" in z.files else "unknown"
                if saved != self.solver_hash:
                    raise InputError(f"checkpoint {path} was written by another solver (solver_hash {saved}, "
                                     f"now {self.solver_hash}); delete it or run without --resume")
                d = {k: z[k] for k in z.files}
            runner = (int(d["runner"][0]), float(d["runner"][1]))
            keys = [str(k) for k in d["diag_keys"]]
            diag = [dict(zip(keys, map(float, row))) for row in d["diag"]]
            mark = (str(d["spool_token"]), *(int(v) for v in d["spool"]))
        except (OSError, ValueError, KeyError, IndexError, EOFError, zipfile.BadZipFile, yaml.YAMLError) as e:
            raise unreadable(e) from None
        spool, why = None, None
        if self.comm.is_root:
            try:
                spool = Spool.resume(self.spool_path, *mark)
            except (SpoolMismatch, OSError) as e:
                why = str(e)
        if self.comm.size > 1:
            why = self.comm.bcast(why)
        if why is not None:
            raise unreadable(why)
        try:
            self.sim.load_state_dict(d)
        except (ValueError, KeyError, IndexError) as e:  # a member missing or of the wrong shape
            raise unreadable(e) from None
        self.next_target, self.loop_time = runner
        self.diag = diag
        self.spool, self.spooled = spool, True

    # ---------------------------------------------------------- loop
    def _progress(self, t0_wall, steps0, t_sim0):
        s = self.sim
        el = time.perf_counter() - t0_wall
        rate = (s.n_steps - steps0) / el if el > 0 else 0.0
        frac = (s.time - t_sim0) / max(s.params["t_end"] - t_sim0, 1e-300)
        eta = el * (1 - frac) / frac if frac > 0 else float("nan")
        print(f"[{s.params['scene']}] t = {s.time:.5g} / {s.params['t_end']:g}  step {s.n_steps}  "
              f"dt = {s.last_dt:.3g} ({s.dt_limiter})  {rate:.1f} steps/s  ETA {eta:.0f} s",
              file=sys.stderr, flush=True)

    def _prepare_output(self):
        """Rank 0 removes the temporaries a killed run left beside the output and checks that the output can be
        written (OutputError, exit 2, on every rank if not)."""
        failure = None
        if self.comm.is_root:
            removed = remove_stale_temporaries(self.out, self.checkpoint_path, self.failed_path)
            if removed and not self.quiet:
                print(f"removed {len(removed)} temporary file(s) left by an earlier run that no longer runs: "
                      f"{', '.join(r.name for r in removed)}", file=sys.stderr)
            try:
                check_writable(self.out)
            except OutputError as e:
                failure = e.reason
        if self.comm.size > 1:
            failure = self.comm.bcast(failure)
        if failure is not None:
            raise OutputError(self.out, failure, exit_code=2)

    def _agree(self, due, pending):
        """(checkpoint due by rank 0's clock, a signal pending on any rank): one collective per step."""
        if self.comm.size == 1:
            return due, pending
        v = self.comm.max(np.array([float(due) if self.comm.is_root else 0.0, float(pending)]))
        return bool(v[0]), int(v[1])

    def _stop(self, signum):
        """End the run on a signal, on every rank at the same step: checkpoint, then Interrupted."""
        self.save_checkpoint()
        raise Interrupted(signum, self.sim.n_steps, self.sim.time, self.checkpoint_path)

    def run(self, resume=False):
        """Run to t_end and write the output (rank 0; returns its path there, None elsewhere).
        SIGTERM / SIGINT stop it with a checkpoint (Interrupted); see the module docstring."""
        s = self.sim
        self.stops = StopRequests(where=lambda: (s.n_steps, s.time),
                                  kept=lambda: self.checkpoint_path if self.checkpoint_path.exists() else None)
        try:
            with self.stops:
                return self._run(resume)
        finally:
            self._release_spool()

    def _run(self, resume):
        wall0 = time.perf_counter()
        s = self.sim
        p = s.params
        resumed = resume and self.checkpoint_path.exists()
        if resumed:
            self.load_checkpoint()
            if not self.quiet and self.comm.is_root:
                print(f"resumed from {self.checkpoint_path} at t = {s.time:.6g}, step {s.n_steps}", file=sys.stderr)
        else:
            check_stiffness(s)
            if not self.quiet and self.comm.is_root and self.forcing_attrs():
                print(f"[{p['scene']}] {self.forcing_attrs()['forcing']}", file=sys.stderr, flush=True)
        self._prepare_output()
        if resumed:
            self._reopen_spool()
        else:
            self._new_spool()
            self._record_diag()
            self._record_snapshot()
        last_good = s.local_state()
        last_good_t = (s.n_steps, s.time)
        self.steps_at_start = s.n_steps
        t_end = p["t_end"]
        last_print = last_ckpt = time.perf_counter()
        steps0, tsim0 = s.n_steps, s.time
        loop0 = start = time.perf_counter()   # loop0 restarts after each checkpoint (loop_time); start does not
        try:
            while s.time < t_end * (1 - TIME_EPS):
                target = self.targets[self.next_target]
                dt = s.next_dt()
                if not dt > 0 or not np.isfinite(dt) or (p["dt"] == 0 and dt < 1e-9 * t_end):
                    raise NumericalFailure(f"time step collapsed to {dt:.3g} ({s.dt_limiter})", s.n_steps, s.time)
                if s.time + dt > target - TIME_EPS * max(t_end, 1.0):
                    dt = target - s.time  # land on the snapshot time
                ts = time.perf_counter()
                s.step(dt)
                self.step_times.append(time.perf_counter() - ts)
                self._record_tracks()
                hit = s.time >= target - TIME_EPS * max(t_end, 1.0)
                if hit:
                    s.time = target if abs(s.time - target) < 1e-9 * max(t_end, 1.0) else s.time
                if s.n_steps % p["diag_every"] == 0 or hit:
                    self._record_diag()
                    last_good = s.local_state()
                    last_good_t = (s.n_steps, s.time)
                if hit:
                    self._record_snapshot()
                    self.next_target += 1
                now = time.perf_counter()
                if not self.quiet and self.comm.is_root and now - last_print > self.progress_every:
                    self._progress(start, steps0, tsim0)
                    last_print = now
                due = p["checkpoint_interval"] > 0 and now - last_ckpt > p["checkpoint_interval"]
                due, stop = self._agree(due, self.stops.pending)  # rank 0's clock decides for everyone
                if stop:
                    self.loop_time += now - loop0
                    self._stop(stop)
                if due:
                    self.loop_time += now - loop0
                    loop0 = now
                    self.save_checkpoint()
                    last_ckpt = time.perf_counter()
                    loop0 = last_ckpt
        except NumericalFailure as e:
            self.loop_time += time.perf_counter() - loop0
            try:
                self._write_failed(last_good, last_good_t, wall0, str(e))
            except OutputError as oe:
                e.unwritten = str(oe)
            raise
        self.loop_time += time.perf_counter() - loop0
        stop = self._agree(False, self.stops.pending)[1]
        if stop:  # arrived during the last step: the output is not written yet, so stop as anywhere else
            self._stop(stop)
        if self.diag[-1]["time"] != s.time:
            self._record_diag()
        stats = self.comm_stats()
        if not self.comm.is_root:
            return None
        write_run_file(self.out, self.diag, self.spool.frames("snapshot"),
                       self.attrs(time.perf_counter() - wall0, stats), s.setup.units, tracks=self._tracks_output())
        if self.checkpoint_path.exists():
            self.checkpoint_path.unlink()  # and _release_spool then removes the spool file
        return self.out

    def _reopen_spool(self):
        """Rank 0, resuming: the spool file cut at the checkpoint's mark (frames a killed run wrote after the
        checkpoint go), appended from there; OutputError (exit 2) on every rank if it cannot be opened."""
        failure = None
        if self.comm.is_root:
            try:
                self.spool.open_for_append()
            except OutputError as e:
                failure = e.reason
        self._raise_if_failed(self.spool_path, failure, exit_code=2)

    def _write_failed(self, last_good, at, wall0, message):
        """The last state that passed the guards, beside the output (never at --out)."""
        s = self.sim
        s.restore_local(last_good)
        snap = s.particles()
        fallback = dict(s.diagnostics(), time=s.time)
        stats = self.comm_stats()
        if not self.comm.is_root:
            return
        snap["time"] = s.time
        diag = [r for r in self.diag if r["time"] <= s.time] or [fallback]
        attrs = self.attrs(time.perf_counter() - wall0, stats)
        attrs["failure"] = message
        attrs["last_good_step"] = at[0]
        snaps = self.spool.frames("snapshot", before=s.time).then(snap)
        write_run_file(self.failed_path, diag, snaps, attrs, s.setup.units, tracks=self._tracks_output(until=s.time))
