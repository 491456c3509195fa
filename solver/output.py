"""netCDF output (xarray + netCDF4): diagnostics on `time`, snapshots on (`snapshot`, `particle`).
Writes are atomic: a temporary file beside the target, then os.replace."""
import os
import subprocess
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

DIAG_META = {
    "kinetic_energy": ("energy", "kinetic energy of the fluid, sum m |v|^2 / 2"),
    "elastic_energy": ("energy", "elastic energy sum m u(rho), du/dt = P/rho^2 drho/dt (2.9.6)"),
    "viscous_energy": ("energy", "cumulative viscous dissipation (2.9.8), without the work of moving walls and lids"),
    "external_energy": ("energy", "cumulative work of the body force and the forcing on the fluid (2.9.9)"),
    "smoothing_energy": ("energy", "cumulative elastic energy removed by density re-initialisation (6.3.4)"),
    "wall_energy": ("energy", "cumulative work of moving walls and sliding lids on the fluid"),
    "anticlump_energy": ("energy", "cumulative work of the anti-clumping force (2.10.1) on the fluid"),
    "shifting_energy": ("energy", "cumulative kinetic + elastic energy change made by particle shifting"),
    "total_energy": ("energy", "kinetic + elastic + viscous + smoothing - external - wall - anticlump - shifting"),
    "energy_residual": ("energy", "total_energy(t) - total_energy(0): what the booked terms do not explain "
                                  "(time discretisation only)"),
    "momentum_x": ("momentum", "fluid linear momentum, x"),
    "momentum_y": ("momentum", "fluid linear momentum, y"),
    "angular_momentum": ("angular momentum", "fluid angular momentum about the centre of the fluid region"),
    "mean_density": ("density", "mean fluid density"),
    "max_density_error": ("1", "max |rho/rho_fluid - 1| over the fluid"),
    "dt": ("time", "time step of the last step"),
}
SNAP_META = {
    "x": ("length", "x position"), "y": ("length", "y position"),
    "u": ("velocity", "x velocity"), "v": ("velocity", "y velocity"),
    "rho": ("density", "density"), "p": ("pressure", "pressure (2.5.6)"),
}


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
            "velocity": V, "pressure": "Pa", "1": "1"}[kind]


def build_dataset(diag_rows, snapshots, attrs, units):
    times = np.array([r["time"] for r in diag_rows])
    data = {}
    for k, (kind, long) in DIAG_META.items():
        data[k] = xr.Variable("time", np.array([r[k] for r in diag_rows]),
                              {"units": _unit(kind, units), "long_name": long})
    snap_t = np.array([s["time"] for s in snapshots])
    for k, (kind, long) in SNAP_META.items():
        data[k] = xr.Variable(("snapshot", "particle"), np.stack([s[k] for s in snapshots]),
                              {"units": _unit(kind, units), "long_name": long})
    ids = snapshots[0]["id"]
    coords = {
        "time": ("time", times, {"units": _unit("time", units), "long_name": "simulation time"}),
        "snapshot_time": ("snapshot", snap_t, {"units": _unit("time", units), "long_name": "snapshot time"}),
        "particle": ("particle", ids, {"long_name": "stable particle id", "units": "1"}),
        "kind": ("particle", snapshots[0]["kind"], {"long_name": "particle kind", "flag_values": "0 1",
                                                    "flag_meanings": "fluid wall", "units": "1"}),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def write_atomic(ds, path):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def config_yaml(params):
    return yaml.safe_dump(dict(params), sort_keys=False)
