"""SPH transport in the twin-cam mixer beside the quasi-static Stokes reference (Chapter 3), particle by particle.

The reference flow (analysis.stokes) is the creeping flow of the cams turning steadily at omega. Stokes flow is
linear in the wall speed and has no memory, so the scene's sin^2 spin-up enters only through the cams' angle:
u(x, t) = (theta'(t) / omega) U(x, theta(t) / omega), with theta(t) the scene's own cam_angle_at and U the steady
field at that angle (`reference_velocity`). Tracers start at the SPH run's t = 0 fluid positions and are advected
by RK4 through it (`reference_positions`); the SPH positions at the same times, over the reference's displacement,
give the transport difference (`transport_difference`), the measure of the review at 40f5b76 (RMS over particles).
The reference's stroboscopic map over one period locates the flow's periodic points (`periodic_points`): the
hyperbolic one is where Fig. 3.8's stable and unstable manifolds meet. The cams' power of a run (`power_row`: the
work its moving walls booked, over its last period after the spin-up) stands beside the Stokes power at the same
angles and mu (Stokes: P = mu integral |grad u|^2 dA, proportional to mu omega^2). Its Poincare section
(`poincare_section`: the period map iterated from a lattice of seeds, each with a twin a hair away) tells the
chaotic sea, where the twins part exponentially, from the regular islands that do not mix.
"""
from __future__ import annotations

import math

import numpy as np

from solver.scenes import twin_cam as geometry

from . import stokes
from .stroboscopic import fixed_points, period_map, seed_minima
from .twin_cam import flow_period

# the scene keys the Stokes geometry takes (same names and units in both)
GEOMETRY_KEYS = ("width", "barrel_radius", "cam_radius", "cam_angle", "rotation", "rpm")


def geometry_of(params):
    """The Stokes keyword arguments of a twin_cam run's resolved keys."""
    return {k: params[k] for k in GEOMETRY_KEYS}


def spin_up_clock(t, omega, spin_up):
    """(tau, rate) of the spin-up: the steady flow's time tau = theta(t)/omega the cams have reached, and the speed
    ratio theta'(t)/omega = sin^2(pi t / (2 spin_up)) during the ramp, 1 after it."""
    tau = geometry.cam_angle_at(t, omega, spin_up) / omega if omega else t
    if spin_up <= 0.0 or t >= spin_up:
        return tau, 1.0
    return tau, math.sin(0.5 * math.pi * max(t, 0.0) / spin_up) ** 2


def reference_velocity(params, h=2.0, n_angles=24):
    """velocity(points, t) of the Stokes reference for a run's keys (`params`), the spin-up included."""
    flow = stokes.twin_cam_flow(n_angles=n_angles, h=h, **geometry_of(params))
    omega = 2.0 * math.pi * float(params["rpm"]) / 60.0
    spin_up = float(params.get("spin_up", 0.0))

    def velocity(points, t):
        tau, rate = spin_up_clock(t, omega, spin_up)
        return rate * flow(points, tau) if rate > 0.0 else np.zeros_like(points)
    return velocity


def reference_positions(params, x0, times, h=2.0, n_angles=24, dt=0.5):
    """(len(times), N, 2) positions of tracers that start at x0 (N, 2) at t = 0, advected through the Stokes
    reference (RK4, steps <= dt s) and read at each of the increasing `times`."""
    velocity = reference_velocity(params, h, n_angles)
    x, t, out = np.asarray(x0, float).reshape(-1, 2), 0.0, []
    for t1 in times:
        if t1 > t:
            x = stokes.advect(x, t, float(t1), dt, velocity=velocity)
            t = float(t1)
        out.append(x.copy())
    return np.array(out)


def rms_distance(a, b):
    """RMS over particles of |a - b| (N, 2)."""
    return float(np.sqrt(np.mean(np.sum((np.asarray(a, float) - np.asarray(b, float)) ** 2, axis=1))))


def median_transport_difference(x0, x, x_ref):
    """Median over particles of |x - x_ref| over the reference's RMS displacement: the typical particle, where the
    RMS is dominated by the few that a small error puts on the other side of a separatrix (chaotic transport)."""
    d = rms_distance(x_ref, x0)
    gap = np.sqrt(np.sum((np.asarray(x, float) - np.asarray(x_ref, float)) ** 2, axis=1))
    return float(np.median(gap)) / d if d > 0 else float("nan")


def transport_difference(x0, x, x_ref):
    """RMS |x - x_ref| over the RMS displacement |x_ref - x0| of the reference: 0 for identical transport, ~1.4 for
    two uncorrelated ones of the same displacement."""
    d = rms_distance(x_ref, x0)
    return rms_distance(x, x_ref) / d if d > 0 else float("nan")


def reynolds_number(params, rho=geometry.RHO):
    """rho U r / mu with U the cam tip speed omega r and r the cam circumradius (mm -> m): 1.2e-3 at the
    experiment's 50 Pa s (Sec. 3.5), 12 at the thesis' 0.005 Pa s."""
    r = float(params["cam_radius"]) * 1e-3
    omega = 2.0 * math.pi * float(params["rpm"]) / 60.0
    return rho * omega * r * r / float(params["mu"])


def _lattice_key(params):
    """Runs with the same key start from the same fluid lattice and geometry: one reference advection serves them."""
    return (int(params["n_across"]), float(params["clearance"])) + tuple(geometry_of(params).values())


def transport_table(runs, period, pairs=(), h=2.0, n_angles=24, dt=0.5):
    """Per run (name -> (params, x0, x at `period`)): the SPH - Stokes transport difference over one period, and
    per pair (names a, b) the SPH - SPH difference over b's displacement. Returns (rows, pair_rows) of dicts."""
    refs = {}
    rows = []
    for name, (params, x0, x1) in runs.items():
        key = _lattice_key(params)
        if key not in refs:
            refs[key] = reference_positions(params, x0, [period], h, n_angles, dt)[0]
        ref = refs[key]
        rows.append({"run": name, "mu": float(params["mu"]), "sound_speed": float(params["sound_speed"]),
                     "boundary": str(params["boundary"]), "n_across": int(params["n_across"]),
                     "reynolds": reynolds_number(params), "displacement_mm": rms_distance(ref, x0),
                     "stokes_difference": transport_difference(x0, x1, ref),
                     "stokes_difference_median": median_transport_difference(x0, x1, ref)})
    pair_rows = []
    for a, b in pairs:
        (pa, _, xa), (pb, xb0, xb) = runs[a], runs[b]
        if _lattice_key(pa) != _lattice_key(pb):
            raise ValueError(f"mixer reference pair {a}, {b}: the runs start from different lattices")
        pair_rows.append({"run_a": a, "run_b": b, "difference": transport_difference(xb0, xa, xb)})
    return rows, pair_rows


def reference_panels(params, x0, spec, figure_times, background_every=8, h=2.0, n_angles=24, dt=0.5):
    """The blob and rectangle of Figs. 3.4-3.5 carried by the Stokes reference, as a dataset shaped like a mixer
    summary's panels (panel_time, panel_x, panel_y, colour_blob, colour_rectangle): the dyed particles of both and
    every `background_every`-th other particle as the undyed background (the figures need no more)."""
    import xarray as xr
    import yaml

    from .twin_cam import colour_fields

    x0 = np.asarray(x0, float)
    colours = colour_fields(x0[:, 0], x0[:, 1], params, spec)
    dyed = (colours["blob"] == 1) | (colours["rectangle"] == 1)
    keep = dyed | (np.arange(x0.shape[0]) % max(int(background_every), 1) == 0)
    times = sorted(float(t) for t in figure_times)
    pos = reference_positions(params, x0[keep], times, h, n_angles, dt)
    return xr.Dataset(
        {"panel_x": (("panel", "particle"), pos[:, :, 0]), "panel_y": (("panel", "particle"), pos[:, :, 1]),
         "colour_blob": ("particle", colours["blob"][keep]),
         "colour_rectangle": ("particle", colours["rectangle"][keep])},
        coords={"panel_time": ("panel", np.array(times))},
        attrs={"scene_config": yaml.safe_dump(dict(params)), "figure_times": np.array(times),
               "reference_h": h, "reference_n_angles": n_angles, "reference_dt": dt,
               "panel_marker_n": int(x0.shape[0])})


# the scene's energy unit: mass RHO dp^2 (kg/m^3 mm^2, per unit depth) times (mm/s)^2 = 1e-12 J per metre of depth
ENERGY_TO_J_PER_M = 1e-12


def _booked(ds, names):
    return sum(np.asarray(ds[n].values, float) for n in names if n in ds)


def power_row(ds, params, h=2.0, n_angles=24, samples=400):
    """The cams' mean power (W/m) over the last flow period of a run after its spin-up (shorter if the run is): the
    work the moving walls booked on the fluid (wall_energy, and boundary_energy for boundary-force walls), the
    viscous dissipation over the same time, and the Stokes power at the same cam angles and speeds (P scales with
    the speed squared during the spin-up) and the run's mu (P is linear in mu)."""
    t = np.asarray(ds["time"].values, float)
    spin_up = float(params.get("spin_up", 0.0))
    t1 = float(t[-1])
    t0 = max(t1 - flow_period(params), spin_up, float(t[0]))
    if t1 - t0 <= 0.0:
        raise ValueError(f"run ends at {t1:g} s, before its spin-up ends ({spin_up:g} s): no power window")

    def mean_rate(names):
        e = _booked(ds, names)
        return ENERGY_TO_J_PER_M * (np.interp(t1, t, e) - np.interp(t0, t, e)) / (t1 - t0)
    omega = 2.0 * math.pi * float(params["rpm"]) / 60.0
    ts = np.linspace(t0, t1, samples)
    clock = np.array([spin_up_clock(x, omega, spin_up) for x in ts])
    p50 = stokes.twin_cam_power(clock[:, 0], n_angles=n_angles, h=h, **geometry_of(params))   # at mu = 50 Pa s
    stokes_power = float(np.mean(clock[:, 1] ** 2 * p50)) * float(params["mu"]) / stokes.TWIN_CAM["mu"]
    sph = mean_rate(("wall_energy", "boundary_energy"))
    return {"power_t0": t0, "power_t1": t1, "sph_power": sph, "sph_dissipation": mean_rate(("viscous_energy",)),
            "stokes_power": stokes_power, "power_ratio": sph / stokes_power if stokes_power > 0 else math.nan}


def run_positions(ds, t):
    """(params, x at t = 0, x at the snapshot nearest t) of a twin_cam run's fluid particles (N, 2)."""
    import yaml

    params = yaml.safe_load(ds.attrs["config"])
    fluid = np.asarray(ds["kind"].values) == 0
    ts = np.asarray(ds["snapshot_time"].values, float)
    k = int(np.argmin(np.abs(ts - t)))
    if abs(ts[k] - t) > 1e-6 * max(1.0, t):
        raise ValueError(f"run has no snapshot at t = {t:g} s (nearest {ts[k]:g})")

    def at(i):
        return np.column_stack([ds["x"].values[i], ds["y"].values[i]])[fluid]
    return params, at(0), at(k)


def fluid_lattice(params, spacing, angle, margin):
    """A uniform `spacing`-mm lattice over the mixer's bounding box, cut to the fluid at least `margin` mm from every
    wall at cam angle `angle` (rad): the points (N, 2)."""
    geo = geometry_of(params)
    width, radius = float(params["width"]), float(params["barrel_radius"])
    X, Y = np.meshgrid(np.arange(0.5 * spacing, width, spacing), np.arange(0.5 * spacing, 2 * radius, spacing))
    lattice = np.column_stack([X.ravel(), Y.ravel()])
    return lattice[stokes.fluid_mask(lattice, angle, margin, **geo)]


def periodic_points(params, t0s, h=2.0, n_angles=24, dt=0.5, grid=3.0, margin=2.0, keep=12):
    """The fixed points of the Stokes reference's period map from each t0 in `t0s` (after the spin-up: the steady
    rate), found by Newton from the smallest local residuals |P(x) - x| over a `grid`-mm lattice of seeds in the
    fluid (at least `margin` mm from every wall) at the first t0; at the later ones Newton starts where the flow
    carries the points found (a periodic orbit's multiplier is the same at every phase), and searches the lattice
    again if that fails. Only points that lie in the fluid at least margin / 4 from the
    walls and move (a wall point is fixed trivially) are kept. Returns rows (t0, x, y, kind, lam, residual)."""
    geo = geometry_of(params)
    flow = stokes.twin_cam_flow(n_angles=n_angles, h=h, **geo)  # the same cached solves as reference_velocity
    omega = 2.0 * math.pi * float(params["rpm"]) / 60.0
    period = flow_period(params)
    rows, orbit, t_prev = [], None, None
    for t0 in sorted(float(t) for t in t0s):
        angle = omega * t0
        P = period_map(flow, period, dt, t0=t0)

        def search(guesses):
            found = fixed_points(P, guesses, eps=1e-3, tol=1e-6, step_cap=grid, merge=0.05)
            ok = stokes.fluid_mask(found["x"], angle, 0.25 * margin, **geo)
            if ok.any():  # a wall point is fixed trivially: keep the ones that move
                ok &= np.linalg.norm(flow(found["x"], t0), axis=1) > 1e-9
            return found, ok
        found, ok = (None, None) if orbit is None or not len(orbit) else search(
            stokes.advect(orbit, t_prev, t0, dt, velocity=flow))  # later phases first follow the orbits found
        if found is None or not ok.any():
            found, ok = search(seed_minima(P, fluid_lattice(params, grid, angle, margin), keep=keep))
        orbit, t_prev = found["x"][ok], t0   # in the fluid and moving (search)
        for k in np.flatnonzero(ok):
            rows.append((float(t0), float(found["x"][k, 0]), float(found["x"][k, 1]), str(found["kind"][k]),
                         float(found["lam"][k]), float(found["residual"][k])))
    return rows


# twins that part by more than this factor over the section's periods are chaotic: a regular orbit's twin drifts
# apart linearly by the shear (~10^2-10^3 over 100 periods), a chaotic one's by the multiplier per period (~17 at
# the hyperbolic point) until it saturates at the flow's size (~10^7 from 1e-6 mm)
CHAOS_GROWTH = 1e5


def poincare_section(params, t0, spacing=6.0, n_periods=100, margin=2.0, h=2.0, n_angles=24, dt=0.5, d0=1e-6):
    """The Stokes reference's period map iterated n_periods times from t0 (after the spin-up: the steady rate)
    for seeds on a `spacing`-mm lattice in the fluid (at least `margin` mm from every wall), each with a twin d0 mm
    away in x. Returns (points (n_periods + 1, N, 2), growth (N,): the twins' separation after the last period over
    d0, chaotic (N,): growth above CHAOS_GROWTH). The lattice is uniform, so the regular seeds' share is the
    islands' share of the fluid area."""
    geo = geometry_of(params)
    flow = stokes.twin_cam_flow(n_angles=n_angles, h=h, **geo)  # the same cached solves as reference_velocity
    period = flow_period(params)
    omega = 2.0 * math.pi * float(params["rpm"]) / 60.0
    seeds = fluid_lattice(params, spacing, omega * t0, margin)
    n = len(seeds)
    x = np.concatenate([seeds, seeds + np.array([d0, 0.0])])
    P = period_map(flow, period, dt, t0=t0)   # the flow is periodic: one map serves every iterate
    out = [seeds]
    for _ in range(int(n_periods)):
        x = P(x)
        out.append(x[:n])
    growth = np.linalg.norm(x[n:] - x[:n], axis=1) / d0
    return np.array(out), growth, growth > CHAOS_GROWTH
