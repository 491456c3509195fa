"""Forced 2D turbulence (thesis Chapter 6): the summary of one forced_box run (netCDF layout of
docs/interfaces.md) as an xarray.Dataset -- energies and powers, <omega^2>, L~ and nu_eff per snapshot, the window
statistics of Table 6.1, the density check, spectra, structure functions, exit times and the pressure field.

The quantities are defined in analysis.forced_viscosity (powers, nu_eff, the vorticity fit's transfer),
analysis.forced_statistics (windows, blocks), analysis.forced_spectra, analysis.forced_pairs (S2, exit times,
pressure jumps) and analysis.forced_density (the kernel sum).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import yaml

from .forced_density import DENSITY_CHECKS, mean_kernel_sum
from .forced_pairs import exit_times, longitudinal_structure_function, neighbour_pressure_jumps, structure_fit, \
    structure_function
from .forced_spectra import (FORCING_K, NOISE_SPACINGS, co_spectrum, departure_wavenumber, literal_energy_spectrum,
                             peak_wavenumber, power_law_slope, scalar_spectrum, spectrum_slopes)
from .forced_statistics import block_nu_eff, mean_std, nearest_index, standard_error, window_mask
from .forced_viscosity import (effective_viscosity, mean_square_vorticity, parseval_enstrophy, powers_per_mass,
                               transfer_draws, window_means, window_picks)
from .spectra import energy_spectrum
from .turbulence import (angular_momentum, box_geometry, kinetic_energy, moment_of_inertia,
                         normalised_angular_momentum, vorticity)


def run_summary(ds, window=(20.0, 50.0), cascade_window=(10.0, 30.0), spectrum_times=(), spectrum_average=0.0,
                structure_time=None, figure_times=(), radius_factor=2.0, vorticity_h_over_dp=1.95, pressure_time=None,
                exit_pairs=100_000,
                exit_region=0.75, exit_p=1.2, structure_pairs=20_000):
    """Chapter-6 summary of one forced run as an xarray.Dataset (the module docstring says where each quantity is
    defined): series on `time` (energies, powers per unit mass), on `snapshot` (<omega^2>, L~ in both conventions,
    nu_eff), spectra on (`spectrum`, `k`) for the nearest snapshots to `spectrum_times` (instantaneous and averaged
    over `spectrum_average` time units around each), S2 on `r_bin` at `structure_time` (and S2_L from up to
    `structure_pairs` random pairs per bin), vorticity fields at
    `figure_times` (fluid only) and the window statistics of Table 6.1 as attributes.

    The steps, in the order they add variables and attributes: snapshot_series, run_attrs, window_statistics (with
    _estimator_correction and parseval_check), add_density_check, energy_shares, add_spectra,
    add_structure_functions, add_exit_times, add_pressure_field, viscous_slopes."""
    import xarray as xr

    run = ForcedRun.of(ds)
    # the vorticity fit's radius in particle spacings is the same in every run (radius_factor x 1.95 dp, the main
    # runs' 2h), so <omega^2> and nu_eff compare across h/dp (a fit over 2h = 8 dp at h/dp = 4 would average
    # over the forcing wavelength of 8 dp at 64^2 and take most of the vorticity away)
    h_w = vorticity_h_over_dp * run.dp
    per_snapshot, omega_fields = snapshot_series(run, h_w, radius_factor, figure_times)
    data = {**time_series(run), **{k: ("snapshot", v) for k, v in per_snapshot.items()}}
    coords = {"time": run.t, "snapshot_time": ("snapshot", run.ts)}
    attrs = run_attrs(run, radius_factor, vorticity_h_over_dp)

    # Table 6.1: window means (exact, from the cumulative terms), stds over the samples in the window
    stats, in_s = window_statistics(run, window, per_snapshot["omega2"], per_snapshot["nu_eff"], data)
    attrs.update(stats)
    attrs.update(_estimator_correction(attrs, run.cfg, run.snap, run.kind, run.ts, in_s, h_w, radius_factor, run.half,
                                       run.period, run.origin, float(run.ds.attrs["nu"])))
    if run.periodic and np.any(in_s):  # the cross-check: <omega^2> from the Parseval spectrum up to k = n/4
        attrs.update(parseval_check(run, in_s))
    add_density_check(run, data, coords, attrs)
    attrs.update(energy_shares(run, cascade_window, data))

    # spectra (Hann window in a walled box), k = 0..n/2
    kmax = max(attrs["n_side"] // 2, FORCING_K + 1)
    add_spectra(run, data, coords, attrs, spectrum_times, spectrum_average, kmax)
    if structure_time is not None and structure_time <= run.ts[-1] + 1e-9:
        add_structure_functions(run, data, coords, attrs, structure_time, structure_pairs)
    if "track_x" in ds and ds.sizes.get("frame", 0) > 1:
        add_exit_times(run, data, coords, attrs, exit_pairs, exit_region, exit_p)
    if pressure_time is not None and pressure_time <= run.ts[-1] + 1e-9:
        add_pressure_field(run, data, attrs, pressure_time)
    if "spectrum_viscous_avg" in data:
        attrs.update(viscous_slopes(np.asarray(data["spectrum_viscous_avg"][1][-1]), kmax, attrs["n_side"]))
    out = xr.Dataset(data, coords=coords, attrs=attrs)
    if omega_fields:
        out = add_ragged_fields(out, omega_fields, ("field_x", "field_y", "field_omega", "field_speed"))
        out = out.assign_coords(field_time=("field", run.ts[sorted(omega_fields)]))
    return out


@dataclass(frozen=True)
class ForcedRun:
    """One forced run's file and what every step of run_summary reads from it: the box (centre, half width, rho_ref,
    h, dp, particle mass m), the particle kinds, the periodic box if both directions wrap, the snapshot times ts, the
    diagnostic times t, the powers per unit mass pw and the resolved scene configuration cfg."""

    ds: object
    centre: tuple
    half: float
    rho_ref: float
    h: float
    dp: float
    m: float
    kind: np.ndarray
    fluid: np.ndarray
    periodic: bool
    period: tuple | None
    origin: tuple
    ts: np.ndarray
    t: np.ndarray
    pw: dict
    cfg: dict

    @classmethod
    def of(cls, ds):
        a = ds.attrs
        (xc, yc), half, rho_ref, h, dp = box_geometry(ds)
        kind = np.asarray(ds["kind"].values).astype(int)
        periodic = bool(int(a.get("periodic_x", 0))) and bool(int(a.get("periodic_y", 0)))
        period = (2 * half, float(a["domain_ymax"]) - float(a["domain_ymin"])) if periodic else None
        return cls(ds=ds, centre=(xc, yc), half=half, rho_ref=rho_ref, h=h, dp=dp, m=rho_ref * dp ** 2, kind=kind,
                   fluid=kind == 0, periodic=periodic, period=period,
                   origin=(float(a["domain_xmin"]), float(a["domain_ymin"])),
                   ts=np.asarray(ds["snapshot_time"].values, float), t=np.asarray(ds["time"].values, float),
                   pw=powers_per_mass(ds), cfg=yaml.safe_load(a.get("config", "")) or {})

    def snap(self, i):
        """x, y, u, v, rho of snapshot i."""
        s = self.ds.isel(snapshot=i)
        return tuple(np.asarray(s[k].values, float) for k in ("x", "y", "u", "v", "rho"))

    @property
    def n_side(self):
        return int(round(2 * self.half / self.dp))


def snapshot_series(run, h_w, radius_factor, figure_times):
    """Per snapshot: kinetic energy, <omega^2> of the least-squares vorticity (5.3.1) with fit length h_w, L~ in the
    thesis' convention and over the rigid-rotation moment, nu_eff (6.4.5) with the powers of the nearest diagnostic
    row; and {snapshot index: (x, y, omega, |v|) of the fluid} at the snapshots nearest figure_times."""
    m, kind, fluid, ts = run.m, run.kind, run.fluid, run.ts
    omega2, L_thesis, L_rigid, nu_eff, energy = [], [], [], [], []
    omega_fields = {}
    fig_idx = sorted({nearest_index(ts, ft) for ft in figure_times if ft <= ts[-1] + 1e-9})
    for i in range(ts.size):
        x, y, u, v, rho = run.snap(i)
        w = vorticity(x, y, u, v, h_w, radius_factor=radius_factor, period=run.period, origin=run.origin)
        w2 = mean_square_vorticity(w, kind)
        E = kinetic_energy(m, u, v, kind)
        L = angular_momentum(x, y, u, v, m, run.centre, kind)
        omega2.append(w2)
        energy.append(E)
        L_thesis.append(normalised_angular_momentum(L, E, convention="thesis", density=run.rho_ref))
        L_rigid.append(normalised_angular_momentum(L, E, moment_of_inertia(x, y, m, run.centre, kind)))
        j = nearest_index(run.t, ts[i])
        nu_eff.append(effective_viscosity(run.pw["forcing"][j], run.pw["total"][j], w2) if w2 > 0 else np.nan)
        if i in fig_idx:
            omega_fields[i] = (x[fluid], y[fluid], w[fluid], np.hypot(u[fluid], v[fluid]))
    series = {"snapshot_energy": np.asarray(energy), "omega2": np.asarray(omega2),
              "L_tilde_thesis": np.asarray(L_thesis), "L_tilde": np.asarray(L_rigid), "nu_eff": np.asarray(nu_eff)}
    return series, omega_fields


def time_series(run):
    """The run's energies and powers per unit mass on `time` (mean_density nan, forcing_energy 0 where absent)."""
    ds, t = run.ds, run.t
    return {
        "kinetic_energy": ("time", np.asarray(ds["kinetic_energy"].values, float)),
        "elastic_energy": ("time", np.asarray(ds["elastic_energy"].values, float)),
        "viscous_energy": ("time", np.asarray(ds["viscous_energy"].values, float)),
        "smoothing_energy": ("time", np.asarray(ds["smoothing_energy"].values, float)),
        "energy_residual": ("time", np.asarray(ds["energy_residual"].values, float)),
        "mean_density": ("time", np.asarray(ds["mean_density"].values, float) if "mean_density" in ds
                         else np.full(t.size, np.nan)),
        "forcing_energy": ("time", np.asarray(ds["forcing_energy"].values, float) if "forcing_energy" in ds
                           else np.zeros(t.size)),
        **{f"{k}_power": ("time", v) for k, v in run.pw.items()},
    }


RUN_ATTRS = ("scene", "config", "solver_hash", "git_commit", "n_fluid", "n_boundary", "n_steps", "wall_time_s", "nu",
             "dp", "h", "fluid_mass", "rho_ref", "sound_speed", "forcing_power_bound", "forcing_mean_square",
             "forcing", "failure")  # the run file's attributes the summary carries on


def run_attrs(run, radius_factor, vorticity_h_over_dp):
    """The run's own attributes (RUN_ATTRS), its method, kernel and q0, and the box's resolution and end time."""
    a, cfg = run.ds.attrs, run.cfg
    attrs = {k: a[k] for k in RUN_ATTRS if k in a}
    attrs["method"] = str(cfg.get("method", "?"))
    attrs["kernel"] = str(cfg.get("kernel", "?"))
    attrs["q0"] = float(cfg.get("q0", 1.0))
    attrs["periodic"] = int(run.periodic)
    attrs["n_side"] = run.n_side
    attrs["t_end"] = float(run.t[-1])
    attrs["vorticity_radius_over_dp"] = radius_factor * vorticity_h_over_dp
    return attrs


def window_statistics(run, window, omega2, nu_eff, data):
    """Table 6.1 over the window: mean powers (exact, window_means), <omega^2> and nu_eff (6.4.5) of the window, the
    stds over the samples in it and the block standard error of nu_eff (block_nu_eff). Returns (attrs, the window's
    snapshot mask)."""
    ds, t, ts, pw = run.ds, run.t, run.ts, run.pw
    nu = float(ds.attrs["nu"])
    wm = window_means(ds, *window)
    in_t = window_mask(t, wm["t0"], wm["t1"])
    in_s = window_mask(ts, wm["t0"], wm["t1"])
    w2_mean = float(np.mean(omega2[in_s])) if np.any(in_s) else float("nan")
    nu_w = (wm["forcing"] - wm["total"]) / w2_mean if w2_mean > 0 else float("nan")
    attrs = {"window_t0": wm["t0"], "window_t1": wm["t1"], "window_snapshots": int(np.count_nonzero(in_s)),
             "fv_mean": wm["total"], "fFv_mean": wm["forcing"], "fvv_mean": wm["viscous"],
             "fpv_mean": wm["pressure"], "omega2_mean": w2_mean, "nu_eff_mean": nu_w,
             "fv_std": mean_std(pw["total"][in_t])[1], "fFv_std": mean_std(pw["forcing"][in_t])[1],
             "fpv_std": mean_std(pw["pressure"][in_t])[1], "omega2_std": mean_std(omega2[in_s])[1],
             "nu_eff_std": mean_std(nu_eff[in_s])[1]}
    attrs["nu_eff_over_nu"] = nu_w / nu
    attrs["nu_eff_over_nu_std"] = attrs["nu_eff_std"] / nu
    blocks = block_nu_eff(t, data["forcing_energy"][1], data["kinetic_energy"][1], ts, omega2,
                          float(ds.attrs["fluid_mass"]), wm["t0"], wm["t1"])
    attrs["nu_eff_blocks"] = int(blocks.size)
    attrs["nu_eff_se"] = standard_error(blocks)  # the uncertainty of the window's nu_eff (block means)
    attrs["nu_eff_over_nu_se"] = attrs["nu_eff_se"] / nu
    return attrs, in_s


def parseval_check(run, in_s):
    """<omega^2> from the Parseval spectrum up to k = n/4 (parseval_enstrophy) at the window snapshots the transfer
    is measured at (window_picks): mean, std and the k it stops at."""
    kmax = run.n_side // 4
    w2p = []
    for i in window_picks(in_s):
        x, y, u, v, rho = run.snap(int(i))
        w2p.append(parseval_enstrophy(x, y, u, v, run.m, rho, kmax, run.half, run.centre, run.kind))
    mean, std = mean_std(np.asarray(w2p))
    return {"omega2_parseval_mean": mean, "omega2_parseval_std": std, "omega2_parseval_kmax": kmax}


def add_density_check(run, data, coords, attrs):
    """The continuity density against the kernel sum (2.5.3) of the same positions at DENSITY_CHECKS snapshots (the
    closed box's drift of <rho>): both series on `density_check` and their rises over the run."""
    ds, ts = run.ds, run.ts
    kernel = attrs["kernel"] if attrs["kernel"] != "?" else "wendland_c2"
    checks = np.unique(np.linspace(0, ts.size - 1, min(DENSITY_CHECKS, ts.size)).round().astype(int))
    ksum, rcont = [], []
    for i in checks:
        x, y, u, v, rho = run.snap(int(i))
        hh = np.asarray(ds["h"].values[i], float) if "h" in ds else run.h
        ksum.append(mean_kernel_sum(x, y, run.m, hh, kernel, attrs["q0"], run.kind, run.period, run.origin))
        rcont.append(float(np.mean(rho[run.fluid])))
    data["density_check_kernel_sum"] = ("density_check", np.asarray(ksum))
    data["density_check_continuity"] = ("density_check", np.asarray(rcont))
    coords["density_check_time"] = ("density_check", ts[checks])
    attrs["kernel_sum_rise"] = ksum[-1] / ksum[0] - 1.0
    attrs["continuity_density_rise"] = rcont[-1] / rcont[0] - 1.0


def energy_shares(run, cascade_window, data):
    """The inverse-cascade fraction r over cascade_window, and the ledger over the forcing's input E_F(t_end): the
    residual, the non-physical sources and sinks, the mean forcing power, the final kinetic and the late elastic
    energy."""
    ds, t = run.ds, run.t
    cw = window_means(ds, *cascade_window)
    out = {"cascade_t0": cw["t0"], "cascade_t1": cw["t1"],
           "cascade_r": cw["total"] / cw["forcing"] if cw["forcing"] else float("nan")}
    ef = float(data["forcing_energy"][1][-1])
    out["residual_over_forcing"] = float(data["energy_residual"][1][-1]) / ef if ef else float("nan")
    # the non-physical sources (+) and sinks (-) of the ledger: shifting and density fixes (smoothing_energy is
    # booked as removed energy, so its share enters with the minus sign), over the forcing input
    for key, name, sign in (("shifting_over_forcing", "shifting_energy", 1.0),
                            ("smoothing_over_forcing", "smoothing_energy", -1.0)):
        out[key] = sign * float(np.asarray(ds[name].values, float)[-1]) / ef if (ef and name in ds) else 0.0
    out["mean_forcing_power"] = ef / (float(ds.attrs["fluid_mass"]) * float(t[-1])) if t[-1] > 0 else float("nan")
    out["kinetic_energy_end"] = float(data["kinetic_energy"][1][-1])
    out["elastic_energy_mean"] = float(np.mean(data["elastic_energy"][1][t >= 0.5 * t[-1]]))
    return out


def snapshot_spectra(run, j, kmax):
    """{name: shells k = 0..kmax} of snapshot j: E(k), the literal spectrum of 1/2 m v^2, the pressure spectrum and,
    with the viscous accelerations stored, the viscous co-spectrum (Hann window in a walled box)."""
    ds, m, kind, half, centre, window = run.ds, run.m, run.kind, run.half, run.centre, not run.periodic
    x, y, u, v, rho = run.snap(j)
    _, e = energy_spectrum(x, y, u, v, m, rho, kmax, half, centre, kind, window=window)
    _, lit = literal_energy_spectrum(x, y, u, v, np.full(x.size, m), rho, kmax, half, centre, window=window,
                                     kind=kind)
    p_ = np.asarray(ds["p"].values[j], float)
    _, ps = scalar_spectrum(x, y, p_, m, rho, kmax, half, centre, window=window, kind=kind)
    one = {"E": e, "literal": lit, "pressure": ps}
    if "avx" in ds:
        ax_, ay_ = (np.asarray(ds[k].values[j], float) for k in ("avx", "avy"))
        _, one["viscous"] = co_spectrum(x, y, (ax_, ay_), (u, v), m, rho, kmax, half, centre, window=window,
                                        kind=kind)
    return one


def add_spectra(run, data, coords, attrs, spectrum_times, spectrum_average, kmax):
    """The spectra (snapshot_spectra) at the snapshots nearest spectrum_times, instantaneous and averaged over the
    snapshots within spectrum_average / 2 of each, on (`spectrum`, `k`); the first spectrum's peaks, the last one's
    departure wavenumber and the slopes of the last averaged ones (spectrum_slopes). Nothing without a time."""
    ts = run.ts
    spec_idx = [nearest_index(ts, st) for st in spectrum_times if st <= ts[-1] + 1e-9]
    if not spec_idx:
        return
    rows = {}
    for i in spec_idx:
        group = [i] if spectrum_average <= 0 else \
            [j for j in range(ts.size) if abs(ts[j] - ts[i]) <= 0.5 * spectrum_average + 1e-9]
        acc = {"E": [], "literal": [], "pressure": [], "viscous": []}
        for j in group:
            for k_, v_ in snapshot_spectra(run, j, kmax).items():
                acc[k_].append(v_)
                if j == i:
                    rows.setdefault(k_, []).append(v_)
        for k_, v_ in acc.items():
            if v_:
                rows.setdefault(f"{k_}_avg", []).append(np.mean(v_, axis=0))
    for k_, v_ in rows.items():
        data[f"spectrum_{k_}"] = (("spectrum", "k"), np.asarray(v_))
    coords["k"] = np.arange(kmax + 1)
    coords["spectrum_time"] = ("spectrum", ts[spec_idx])
    attrs["spectrum_average"] = float(spectrum_average)
    first = np.asarray(rows["E"][0])
    # the thesis' test of which spectrum it plotted: where the first one peaks at or above the forcing scale
    attrs["first_spectrum_peak_E"] = peak_wavenumber(first, FORCING_K) / FORCING_K
    attrs["first_spectrum_peak_literal"] = peak_wavenumber(np.asarray(rows["literal"][0]), FORCING_K) / FORCING_K
    attrs["final_departure_k_tilde"] = departure_wavenumber(np.asarray(rows["E"][-1])) / FORCING_K
    attrs.update(spectrum_slopes(np.arange(kmax + 1) / FORCING_K,
                                 {k_: np.asarray(rows[f"{k_}_avg"][-1]) for k_ in ("E", "literal", "pressure")},
                                 attrs["n_side"] / NOISE_SPACINGS / FORCING_K))


def add_structure_functions(run, data, coords, attrs, structure_time, structure_pairs):
    """S2 over every fluid pair and S2_L from up to structure_pairs random pairs per bin at the snapshot nearest
    structure_time, on `r_bin` (r~ = r / dp), with their slopes below and above the forcing wavelength."""
    dp, half, fluid, n_side = run.dp, run.half, run.fluid, attrs["n_side"]
    i = nearest_index(run.ts, structure_time)
    x, y, u, v, rho = run.snap(i)
    edges = dp * np.geomspace(0.5, 2 * half / dp, 41)
    s2, npairs = structure_function(x[fluid], y[fluid], u[fluid], v[fluid], edges, period=run.period)
    r_tilde = np.sqrt(edges[1:] * edges[:-1]) / dp
    s2l, _, nl = longitudinal_structure_function(x[fluid], y[fluid], u[fluid], v[fluid], edges,
                                                 per_bin=structure_pairs, seed=int(run.cfg.get("seed", 0)),
                                                 period=run.period)
    data["S2"] = ("r_bin", s2)
    data["S2_pairs"] = ("r_bin", npairs)
    data["S2_longitudinal"] = ("r_bin", s2l)
    data["S2_longitudinal_pairs"] = ("r_bin", nl)
    coords["r_tilde"] = ("r_bin", r_tilde)
    r_f = 2 * half / FORCING_K / dp  # the forcing wavelength 2L/8 in particle spacings
    large = (r_f, min(4 * r_f, 0.5 * n_side))
    attrs.update({"structure_time": float(run.ts[i]), "r_tilde_forcing": r_f,
                  "S2_slope_small": structure_fit(r_tilde, s2, 2.0, r_f),
                  "S2_slope_large": structure_fit(r_tilde, s2, *large),
                  "S2L_slope_small": structure_fit(r_tilde, s2l, 2.0, r_f),
                  "S2L_slope_large": structure_fit(r_tilde, s2l, *large)})


def add_exit_times(run, data, coords, attrs, exit_pairs, exit_region, exit_p):
    """Pair-dispersion exit times from the tracks (Fig. 6.12; exit_times) on `exit_bin`, with their slopes below
    and above the forcing wavelength."""
    ds, dp = run.ds, run.dp
    ex = exit_times(ds["frame_time"].values, ds["track_x"].values, ds["track_y"].values, dp, p=exit_p,
                    n_pairs=exit_pairs, region=exit_region, seed=int(run.cfg.get("seed", 0)), period=run.period)
    for k_ in ("T_mean", "T_printed_mean", "pairs", "censored"):
        data[f"exit_{k_}"] = ("exit_bin", ex[k_])
    coords["exit_r_tilde"] = ("exit_bin", ex["r_tilde"])
    r_f = 2 * run.half / FORCING_K / dp
    attrs.update({"exit_t0": float(ds["frame_time"].values[0]), "exit_t1": float(ds["frame_time"].values[-1]),
                  "exit_frames": int(ds.sizes["frame"]), "exit_p": float(exit_p),
                  "exit_pairs_total": int(ex["pairs"].sum()), "exit_censored_total": int(ex["censored"].sum()),
                  "exit_slope_small": structure_fit(ex["r_tilde"], ex["T_mean"], 1.0, r_f),
                  "exit_slope_large": structure_fit(ex["r_tilde"], ex["T_mean"], r_f,
                                                    min(100.0, 0.5 * attrs["n_side"]))})


def add_pressure_field(run, data, attrs, pressure_time):
    """The pressure field (Fig. 6.9) of the fluid at the snapshot nearest pressure_time and its neighbour-to-neighbour
    jumps; with the accelerations stored also the forcing field (Fig. 6.2) and -grad P / rho (Fig. 6.9c)."""
    import xarray as xr

    ds, fluid = run.ds, run.fluid
    i = nearest_index(run.ts, pressure_time)
    x, y = (np.asarray(ds[k].values[i], float) for k in ("x", "y"))
    p_ = np.asarray(ds["p"].values[i], float)
    data["pressure_x"], data["pressure_y"], data["pressure_p"] = (("pressure_particle", a[fluid]) for a in (x, y, p_))
    q95, above = neighbour_pressure_jumps(x, y, p_, run.dp, run.kind)
    attrs.update({"pressure_time": float(run.ts[i]), "pressure_jump_p95": q95, "pressure_jump_above_1000": above})
    if "afx" in ds:  # the forcing field of that snapshot's half step (Fig. 6.2)
        fx, fy = (np.asarray(ds[k].values[i], float)[fluid] for k in ("afx", "afy"))
        data["forcing_fx"], data["forcing_fy"] = ("pressure_particle", fx), ("pressure_particle", fy)
        attrs["forcing_field_mean_square"] = float(np.mean(fx * fx + fy * fy))
    if "ax" in ds and "avx" in ds:  # Fig. 6.9(c): -grad P / rho (+ anti-clumping) = a - a_v - a_F
        pa = []
        for c in "xy":
            acc = np.asarray(ds[f"a{c}"].values[i], float) - np.asarray(ds[f"av{c}"].values[i], float)
            if f"af{c}" in ds:
                acc = acc - np.asarray(ds[f"af{c}"].values[i], float)
            pa.append(acc[fluid])
        for c, acc in zip("xy", pa):
            data[f"pressure_a{c}"] = xr.Variable(
                "pressure_particle", acc, {"long_name": f"{c} pressure acceleration -grad P / rho (+ anti-clumping)"
                                           " = a - a_v - a_F, last half step", "units": "1 (scene units)"})


def viscous_slopes(pv, kmax, n_side):
    """Slopes of the last averaged viscous co-spectrum pv above the noise scale and over the cascade."""
    kk = np.arange(kmax + 1) / FORCING_K
    noise = n_side / NOISE_SPACINGS / FORCING_K  # k~ of 8.3 particle spacings, the thesis' noise band
    return {"viscous_slope_noise": power_law_slope(kk, pv, max(noise, 1.0), kk[-1]),
            "viscous_slope_cascade": power_law_slope(kk, pv, 1.0, max(noise, 2.0)),
            "noise_k_tilde": noise}

def _estimator_correction(attrs, cfg, snap, kind, ts, in_s, h_w, radius_factor, half, period, origin, nu):
    """The least-squares vorticity's transfer T at the forcing scale on the run's own positions (vorticity_transfer
    at TRANSFER_SNAPSHOTS window snapshots, two draws each; std over all) and what it corrects: <omega^2> / T,
    nu_eff T, and nu_eff from the viscous power alone, -<f_v.v> / (<omega^2> / T)."""
    pick = window_picks(in_s)
    if pick.size == 0 or not attrs["omega2_mean"] > 0:
        return {}
    kmin, kmax = int(cfg.get("forcing_kmin", 7)), int(cfg.get("forcing_kmax", 9))
    fluid = np.asarray(kind).ravel() == 0
    samples = []  # every draw at every picked snapshot
    for i in pick:
        x, y = snap(int(i))[:2]
        samples += transfer_draws(x, y, fluid, h_w, kmin, kmax, half, radius_factor, period, origin, 2,
                                  np.random.default_rng(int(i)))
    T, T_std = float(np.mean(samples)), float(np.std(samples, ddof=1)) if len(samples) > 1 else 0.0
    w2c = attrs["omega2_mean"] / T
    nu_c = attrs["nu_eff_mean"] * T

    def rel(nu_err, T_err):  # relative error of nu_eff T: nu_eff's and T's in quadrature
        return math.hypot(nu_err / attrs["nu_eff_mean"] if attrs["nu_eff_mean"] else 0.0, T_err / T if T else 0.0)

    se = rel(attrs.get("nu_eff_se", float("nan")), T_std / math.sqrt(len(samples)))  # of the mean
    return {"omega2_transfer": T, "omega2_transfer_std": T_std, "omega2_transfer_snapshots": int(pick.size),
            "nu_eff_corrected_se": abs(nu_c) * se, "nu_eff_corrected_over_nu_se": abs(nu_c) * se / nu,
            "omega2_corrected_mean": w2c, "omega2_corrected_std": attrs["omega2_std"] / T,
            "nu_eff_corrected": nu_c, "nu_eff_corrected_std": abs(nu_c) * rel(attrs["nu_eff_std"], T_std),
            "nu_eff_corrected_over_nu": nu_c / nu,
            "nu_eff_corrected_over_nu_std": abs(nu_c) * rel(attrs["nu_eff_std"], T_std) / nu,
            "nu_viscous_corrected": -attrs["fvv_mean"] / w2c, "nu_viscous_corrected_over_nu": -attrs["fvv_mean"]
            / w2c / nu}


def add_ragged_fields(out, fields, names):
    """Per-particle fields of several snapshots ({snapshot index: (array per name)}, in index order) as
    variables `names` on (`field`, `field_particle`), nan-padded to the longest."""
    order = sorted(fields)
    n_max = max(fields[i][0].size for i in order)
    for col, name in enumerate(names):
        arr = np.full((len(order), n_max), np.nan)
        for r_, i in enumerate(order):
            arr[r_, :fields[i][col].size] = fields[i][col]
        out[name] = (("field", "field_particle"), arr)
    return out
