"""Chapter 3's mixing verdicts under the analysis settings they do not study (issue 26): the main run's early slopes of
the headroom used, (M - M0) / (M_ceil - M0), recomputed with each setting moved on its own -- the ceiling's
permutation seed, the smallest scale judged (min_length_dp), the inner region's radius (the quartiles of its
ridge distances, the key, 16 mm) and the slope window. The verdict is the slope's order in L at the resolved scales
(reports.mixer_tables.slope_order); this module gives the numbers it reads.

Pure functions on a run's snapshots and its summary (analysis.twin_cam.mixer_summary).
"""
from __future__ import annotations

import numpy as np

from .mixing import headroom_used, initial_slope, mixing_and_segregation, permuted_colouring, resolved_lengths
from .twin_cam import MIXING_COLOURINGS, colour_fields, run_params

__all__ = ["settings_cases", "settings_sweep"]


def settings_cases(attrs, slope_window, t_end, seed, min_length_dp, other_radius=16.0):
    """The cases (name, changes) the sweep runs: the nominal settings, then each setting moved on its own.
    `attrs`: the summary's attrs (the inner radius, its source and quartiles)."""
    cases = [("nominal", {})]
    cases += [(f"ceiling seed {seed + k}", {"seed": seed + k}) for k in (1, 2)]
    cases += [(f"min_length_dp {f:g}", {"min_length_dp": f}) for f in (1.0, 2.5) if f != float(min_length_dp)]
    radii = [("q25", attrs.get("inner_radius_q25")), ("q75", attrs.get("inner_radius_q75")),
             ("key", attrs.get("inner_radius_key")), ("other", other_radius)]
    seen = {round(float(attrs["inner_radius"]), 6)}
    for label, r in radii:
        if r is not None and np.isfinite(float(r)) and round(float(r), 6) not in seen:
            seen.add(round(float(r), 6))
            cases.append((f"inner radius {float(r):.3g} mm ({label})", {"inner_radius": float(r)}))
    for f in (0.5, 2.0):
        w = min(float(slope_window) * f, float(t_end))
        if abs(w - min(float(slope_window), float(t_end))) > 1e-9:
            cases.append((f"slope window 0-{w:g} s", {"slope_window": w}))
    return cases


def settings_sweep(ds, summary, colourings, slope_window, seed, min_length_dp):
    """The main run's early headroom slopes per case of settings_cases, into the summary: settings_case (names),
    settings_slope (case, colouring, length), settings_used_end (case, colouring, length), settings_resolved
    (case, length), settings_window (case, s)."""
    params = run_params(ds)
    fluid = ds["kind"].values == 0
    st = np.asarray(ds["snapshot_time"].values, float)
    X, Y = ds["x"].values[:, fluid], ds["y"].values[:, fluid]
    dp = float(ds.attrs["dp"])
    lengths = np.asarray(summary["length"].values, float)
    a = summary.attrs
    nominal_curves = np.asarray(summary["mean_mixing"].values, float)   # (colouring, time, length)
    base = {"seed": int(seed), "min_length_dp": float(min_length_dp), "inner_radius": float(a["inner_radius"]),
            "slope_window": min(float(slope_window), float(st[-1]))}
    cases = settings_cases(a, slope_window, st[-1], int(seed), min_length_dp)
    slopes, used_end, resolved, windows = [], [], [], []
    ceilings = {}   # (colouring, seed, inner radius for the inner colouring): the same ceiling for every case
    for _, change in cases:
        c = {**base, **change}
        colours = colour_fields(X[0], Y[0], params, {**colourings, "inner_radius": c["inner_radius"]})
        ok = resolved_lengths(lengths, dp, c["min_length_dp"])
        s_row, u_row = [], []
        for i, name in enumerate(MIXING_COLOURINGS):
            curve = nominal_curves[i] if name != "inner" or "inner_radius" not in change else np.array(
                [mixing_and_segregation(X[k], Y[k], colours[name], lengths)[0] for k in range(st.size)])
            key = (name, c["seed"], c["inner_radius"] if name == "inner" else None)
            if key not in ceilings:
                ceilings[key] = mixing_and_segregation(X[0], Y[0], permuted_colouring(colours[name], c["seed"]),
                                                       lengths)[0]
            ceiling = ceilings[key]
            used = headroom_used(curve, curve[0], ceiling)
            s_row.append([initial_slope(st, used[:, j], c["slope_window"]) if ok[j] and np.isfinite(used[:, j]).all()
                          else np.nan for j in range(lengths.size)])
            u_row.append(np.where(ok, used[-1], np.nan))
        slopes.append(s_row)
        used_end.append(u_row)
        resolved.append(ok)
        windows.append(c["slope_window"])
    return summary.assign_coords(settings_case=[n for n, _ in cases]).assign(
        settings_slope=(("settings_case", "colouring", "length"), np.array(slopes)),
        settings_used_end=(("settings_case", "colouring", "length"), np.array(used_end)),
        settings_resolved=(("settings_case", "length"), np.array(resolved)),
        settings_window=("settings_case", np.array(windows)))

