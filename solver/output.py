"""netCDF output (xarray + netCDF4): diagnostics on `time`, snapshots on (`snapshot`, `particle`).

write_run_file writes the run file without holding its frames: xarray creates every variable (the frame
variables from zero-stride placeholders, not written), then the frames are written one at a time; the file is
the one xarray's to_netcdf makes of build_dataset(...) (same variables, dims, attributes, encodings, values).

Writes are atomic: a temporary `.NAME.tmpPID` beside the target, then os.replace; a failed write removes its
temporary and raises OutputError (`cannot write PATH: reason`), so there is never a partial file at the target.
A process killed by SIGKILL leaves its temporary behind: remove_stale_temporaries(target) deletes those whose
writer (PID) no longer runs. solver_hash() identifies the solver sources a run came from."""
import contextlib
import errno
import functools
import hashlib
import os
import subprocess
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from .errors import OutputError

DIAG_META = {
    "kinetic_energy": ("energy", "kinetic energy of the fluid, sum m |v|^2 / 2"),
    "elastic_energy": ("energy", "elastic energy sum m u(rho), du/dt = P/rho^2 drho/dt (2.9.6)"),
    "viscous_energy": ("energy", "cumulative viscous dissipation (2.9.8), without the work of moving walls and lids"),
    "external_energy": ("energy", "cumulative work of the body force and the forcing on the fluid (2.9.9)"),
    "smoothing_energy": ("energy", "cumulative elastic energy removed by density re-initialisation (6.3.4) and by the "
                                     "mean-density constraint (mean_density fixed)"),
    "wall_energy": ("energy", "cumulative work of moving walls and sliding lids on the fluid"),
    "anticlump_energy": ("energy", "cumulative work of the anti-clumping force (2.10.1) on the fluid"),
    "shifting_energy": ("energy", "cumulative kinetic + elastic energy change made by particle shifting (the density follows the "
                                   "kernel sum the shift changes; the walls' elastic energy included)"),
    "total_energy": ("energy", "kinetic + elastic + viscous + smoothing - external - wall - anticlump - shifting - "
                                "boundary (boundary-force particles)"),
    "energy_residual": ("energy", "total_energy(t) - total_energy(0): what the booked terms do not explain "
                                  "(time discretisation only)"),
    "momentum_x": ("momentum", "fluid linear momentum, x"),
    "momentum_y": ("momentum", "fluid linear momentum, y"),
    "angular_momentum": ("angular momentum", "fluid angular momentum about the centre of the fluid region"),
    "mean_density": ("density", "mean fluid density"),
    "max_density_error": ("1", "max |rho/rho_fluid - 1| over the fluid"),
    "dt": ("time", "time step of the last step"),
    "pressure_power": ("power", "power of the pressure (and wall) forces on the fluid in the last step, sum m a_p . v "
                                "with v = (v^0 + v^1)/2: the exchange with the elastic energy"),
    "viscous_power": ("power", "power of the viscous forces on the fluid in the last step, sum m a_v . v (2.9.8)"),
    "enstrophy_dissipation": ("power", "nu sum m omega^2 over the fluid, omega the SPH curl of the velocity: the "
                                       "viscous dissipation of an incompressible flow (periodic or no-slip), measured "
                                       "from the field, beside -viscous_power (viscous runs only)"),
    "shift_kappa": ("1", "shifting's kappa of the last step, min(A U dt / h, 0.9 x 2/peak): below the cap the "
                         "strength is per unit time, at it per step (shifting runs only)"),
    "forcing_power": ("power", "power of the forcing on the fluid in the last step, sum m F . v (Fig. 6.3a; forced "
                               "scenes only)"),
    "forcing_energy": ("energy", "cumulative work of the forcing on the fluid, E_F (Fig. 6.3b; forced scenes only)"),
    # boundary-force particles (Section 2.6, solver/boundary_force.py)
    "boundary_power": ("power", "power of the boundary-force particles' repulsion (2.6.1) on the fluid in the last "
                                "step, sum m f . v (scenes with boundary-force particles only)"),
    "boundary_energy": ("energy", "cumulative work of the boundary-force particles' repulsion (2.6.1) on the fluid, "
                                  "subtracted in total_energy (scenes with boundary-force particles only)"),
    # the spinning box (Section 6.6, solver/frame.py)
    "frame_power": ("power", "power of the frame acceleration (Coriolis, centrifugal, Euler) on the fluid in the "
                             "last step, sum m a_frame . v (rotating frame only)"),
    "frame_energy": ("energy", "cumulative work of the frame acceleration on the fluid, part of external_energy "
                               "(rotating frame only)"),
    "frame_angle": ("angle", "angle theta(t) = (A/f)(1 - cos f t) by which the box has turned in the lab frame"),
    "frame_omega": ("frequency", "angular velocity Omega(t) = A sin(f t) of the box (6.6.1)"),
}
SNAP_META = {
    "x": ("length", "x position"), "y": ("length", "y position"),
    "u": ("velocity", "x velocity"), "v": ("velocity", "y velocity"),
    "rho": ("density", "density"), "p": ("pressure", "pressure (2.5.6)"),
    # with snapshot_accelerations: the accelerations of the last step's rate evaluation (at its half step)
    "ax": ("acceleration", "x acceleration, total (pressure + viscous + forcing + anti-clumping), last half step"),
    "ay": ("acceleration", "y acceleration, total, last half step"),
    "avx": ("acceleration", "x viscous acceleration, last half step"),
    "avy": ("acceleration", "y viscous acceleration, last half step"),
    "afx": ("acceleration", "x forcing acceleration F (6.1.7), last half step"),
    "afy": ("acceleration", "y forcing acceleration F (6.1.7), last half step"),
    "h": ("length", "smoothing length h_a = h_over_dp (m_a/rho_a)^(1/2) (2.8.1; smoothing_length variable only)"),
}


from .source_hash import SOLVER_DIR, SOLVER_HASH_DIGITS, solver_hash  # noqa: E402,F401  (re-exported)


def git_commit():
    try:
        here = Path(__file__).resolve().parent
        return subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True,
                              timeout=5).stdout.strip() or "unknown"
    except Exception:
        return "unknown"


def _unit(kind, units):
    L, T, V, R = units["length"], units["time"], units["velocity"], units["density"]
    if L == "1":
        return "1 (scene units)"
    return {"energy": "J m-1 (per unit depth)", "momentum": "kg m-1 s-1 (per unit depth)",
            "angular momentum": "kg s-1 (per unit depth)", "density": R, "time": T, "length": L,
            "velocity": V, "pressure": "Pa", "power": "W m-1 (per unit depth)", "acceleration": "m s-2",
            "angle": "rad", "frequency": "s-1", "1": "1"}[kind]


def _along(frames, first, key, placeholder):
    """frames[i][key] stacked along a new first axis, or (placeholder) a zero-stride array of that shape and dtype
    (first = frames[0]) that holds no memory, for write_run_file to fill one frame at a time."""
    if placeholder:
        a = np.asarray(first[key])
        return np.broadcast_to(np.zeros((), a.dtype), (len(frames),) + a.shape)
    return np.stack([np.asarray(f[key]) for f in frames])


def build_dataset(diag_rows, snapshots, attrs, units, tracks=None, placeholders=False):
    """The run file: diagnostics on `time`, snapshots on (`snapshot`, `particle`) and, with tracks = (ids, frames),
    the tracked positions on (`frame`, `track_particle`). `snapshots` and the tracks frames are sequences (len,
    [i], iteration) of dicts with a `time`; the particle ids and kinds are the first snapshot's. With
    placeholders, the variables along `snapshot` and `frame` hold zero-stride placeholders (STREAMED)."""
    times = np.array([r["time"] for r in diag_rows])
    data = {}
    for k, (kind, long) in DIAG_META.items():
        if k not in diag_rows[0]:  # a scene's optional diagnostics (the forcing's)
            continue
        data[k] = xr.Variable("time", np.array([r[k] for r in diag_rows]),
                              {"units": _unit(kind, units), "long_name": long})
    first = snapshots[0]
    snap_t = _along(snapshots, first, "time", placeholders)
    for k, (kind, long) in SNAP_META.items():
        if k not in first:
            continue
        data[k] = xr.Variable(("snapshot", "particle"), _along(snapshots, first, k, placeholders),
                              {"units": _unit(kind, units), "long_name": long})
    coords = {
        "time": ("time", times, {"units": _unit("time", units), "long_name": "simulation time"}),
        "snapshot_time": ("snapshot", snap_t, {"units": _unit("time", units), "long_name": "snapshot time"}),
        "particle": ("particle", first["id"], {"long_name": "stable particle id", "units": "1"}),
        "kind": ("particle", first["kind"], {"long_name": "particle kind", "flag_values": "0 1",
                                             "flag_meanings": "fluid wall", "units": "1"}),
    }
    if tracks is not None:
        ids, frames = tracks
        first_frame = frames[0]
        tx, ty = (_along(frames, first_frame, k, placeholders) for k in ("x", "y"))
        data["track_x"] = xr.Variable(("frame", "track_particle"), tx, {"units": _unit("length", units),
                                                                        "long_name": "x position of a tracked particle"})
        data["track_y"] = xr.Variable(("frame", "track_particle"), ty, {"units": _unit("length", units),
                                                                        "long_name": "y position of a tracked particle"})
        coords["frame_time"] = ("frame", _along(frames, first_frame, "time", placeholders),
                                {"units": _unit("time", units), "long_name": "time of a tracks frame"})
        coords["track_particle"] = ("track_particle", ids, {"long_name": "particle id of a track", "units": "1"})
    return xr.Dataset(data, coords=coords, attrs=attrs)


# the variables along a frame dimension: (dimension, variable) -> key of the frame dicts
STREAMED = {("snapshot", "snapshot_time"): "time", **{("snapshot", k): k for k in SNAP_META},
            ("frame", "frame_time"): "time", ("frame", "track_x"): "x", ("frame", "track_y"): "y"}


def _fill_frames(snapshots, tracks):
    """fill(nc) for write_netcdf: the streamed variables, one frame at a time (frames read once, in order)."""
    def fill(nc):
        for dim, frames in (("snapshot", snapshots), ("frame", tracks[1] if tracks else ())):
            names = {v: key for (d, v), key in STREAMED.items() if d == dim and v in nc.variables}
            targets = {v: nc.variables[v] for v in names}
            for t in targets.values():
                t.set_auto_maskandscale(False)
            for i, frame in enumerate(frames):
                for v, key in names.items():
                    targets[v][i] = frame[key]
    return fill


def write_run_file(path, diag_rows, snapshots, attrs, units, tracks=None):
    """build_dataset(...) written atomically (write_atomic) without holding the frames: the dataset is built
    with placeholders and its frame variables are written one frame at a time, so memory does not grow with
    the number of frames. The file is the same as write_atomic(build_dataset(...)) writes (variables, dims,
    attrs, encodings, values)."""
    skeleton = build_dataset(diag_rows, snapshots, attrs, units, tracks=tracks, placeholders=True)
    write_atomic(skeleton, path, fill=_fill_frames(snapshots, tracks))


# ------------------------------------------------------------------------------------------ atomic writes
def temporary_path(path):
    """Where this process writes `path` before renaming it into place: `.NAME.tmpPID` in the same folder."""
    path = Path(path)
    return path.with_name(f".{path.name}.tmp{os.getpid()}")


def pid_alive(pid):
    """Whether a process with this id runs on this host. A zombie (killed, not yet reaped: an MPI rank whose launcher
    was killed too waits for init) writes nothing, so where /proc tells, it does not count as running."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    except OSError:
        return False
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return True  # no /proc (or it vanished): the signal said it exists
    return state != "Z"


def _temporary_pid(name, target):
    """PID of a temporary of `target` named `name`, or None: `.TARGET.tmpPID`, and the older checkpoint form
    `TARGET.tmpPID.npz`."""
    for prefix, suffix in ((f".{target}.tmp", ""), (f"{target}.tmp", ".npz")):
        if name.startswith(prefix) and name.endswith(suffix):
            pid = name[len(prefix):len(name) - len(suffix)]
            if pid.isdigit():
                return int(pid)
    return None


def remove_stale_temporaries(*targets):
    """Delete the temporaries of these targets whose writer no longer runs (left by a SIGKILL or a crash);
    returns the removed paths. A temporary of a running process (another run writing the same file) stays."""
    removed = []
    for target in map(Path, targets):
        try:
            entries = list(os.scandir(target.parent))
        except OSError:
            continue
        for entry in entries:
            pid = _temporary_pid(entry.name, target.name)
            if pid is None or pid_alive(pid):
                continue
            try:
                os.unlink(entry.path)
            except OSError:
                continue
            removed.append(Path(entry.path))
    return removed


def _nearest_existing(path):
    p = Path(os.path.abspath(path))
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def output_problem(path):
    """Why `path` cannot be written, found without touching the disk (None if nothing is seen): the target is a
    directory, or its nearest existing ancestor is not a directory or not writable."""
    path = Path(path)
    if path.is_dir():
        return os.strerror(errno.EISDIR)
    anc = _nearest_existing(path.parent)
    if not anc.is_dir():
        return os.strerror(errno.ENOTDIR)
    if not os.access(anc, os.W_OK | os.X_OK):
        return os.strerror(errno.EACCES)
    return None


def check_writable(path):
    """Before a run: make the folder of `path` and create (then remove) a temporary in it, so that an
    unwritable output stops the run before it starts. Raises OutputError with exit code 2."""
    path = Path(path)
    problem = output_problem(path)
    if problem is None:
        tmp = temporary_path(path)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644))
            os.unlink(tmp)
        except OSError as e:
            problem = e.strerror or str(e)
    if problem is not None:
        raise OutputError(path, problem, exit_code=2)


def _write_failure_reason(exc, folder, need):
    """The strerror of a failed write. netCDF/HDF5 report their own codes ("NetCDF: HDF error") without the
    errno: then a full file system is named as such when less than `need` bytes are free."""
    if isinstance(exc, OSError) and exc.errno and exc.errno > 0:
        return exc.strerror or os.strerror(exc.errno)
    text = str(exc) or type(exc).__name__
    try:
        st = os.statvfs(folder)
    except OSError:
        return text
    free = (st.f_bfree if os.geteuid() == 0 else st.f_bavail) * st.f_frsize
    return os.strerror(errno.ENOSPC) if free < need else text


@contextlib.contextmanager
def _atomic(path):
    """Yield the temporary to write; rename it onto `path` on success; never leave it behind."""
    path = Path(path)
    tmp = temporary_path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        yield tmp
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)


class _SkipStreamed:
    """An xarray ArrayWriter that writes every variable except the streamed ones (created, left for fill)."""

    def __init__(self, skip):
        from xarray.backends.common import ArrayWriter

        self.skip = set(skip)
        self.inner = ArrayWriter()

    def add(self, source, target, region=None):
        if getattr(target, "variable_name", None) not in self.skip:
            self.inner.add(source, target, region)

    def sync(self, *a, **kw):
        return self.inner.sync(*a, **kw)


def write_netcdf(ds, path, fill=None):
    """ds.to_netcdf(path) with netCDF4 (not atomic; write_atomic calls it on its temporary). With fill, the
    variables along a frame dimension (STREAMED) are created as to_netcdf creates them but not written from
    ds (their data may be placeholders); fill(nc) then writes them into the open netCDF4.Dataset."""
    if fill is None:
        ds.to_netcdf(path, engine="netcdf4")
        return
    from xarray.backends import NetCDF4DataStore

    skip = [v for (d, v) in STREAMED if v in ds.variables and d in ds[v].dims]
    store = NetCDF4DataStore.open(path, mode="w", format="NETCDF4")
    try:
        writer = _SkipStreamed(skip)
        ds.dump_to_store(store, writer=writer)
        writer.sync()
        fill(store.ds)
    finally:
        store.close()


def write_atomic(ds, path, fill=None):
    """Write a dataset to `path` atomically (write_netcdf; fill: its streamed variables); OutputError (exit
    code 3) on any write failure."""
    path = Path(path)
    try:
        with _atomic(path) as tmp:
            try:
                write_netcdf(ds, tmp, fill)
            except (OSError, RuntimeError) as e:  # netCDF4 raises RuntimeError for library (HDF5) errors
                raise OutputError(path, _write_failure_reason(e, path.parent, ds.nbytes)) from None
    except OSError as e:  # the folder or the rename
        raise OutputError(path, _write_failure_reason(e, path.parent, ds.nbytes)) from None


def write_npz_atomic(path, arrays):
    """np.savez to `path` atomically (a checkpoint); OutputError (exit code 3) on any write failure."""
    path = Path(path)
    try:
        with _atomic(path) as tmp:
            with open(tmp, "wb") as f:
                np.savez(f, **arrays)
    except OSError as e:
        raise OutputError(path, e.strerror or str(e)) from None


def config_yaml(params):
    return yaml.safe_dump(dict(params), sort_keys=False)
