"""Chapter 3's tables: the twin-cam runs (particles, cost per revolution beside the thesis' 22 minutes, density
error, energy ledger), and the mixing numbers (plateau time and early slope of the mean mixing measure per length
scale, for both colourings) beside what the thesis states."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import yaml

from analysis.literature import LITERATURE as L
from analysis.twin_cam import MIXING_COLOURINGS, blob_mismatch, panel_positions

THESIS_COUNTS = {160: "ch3_particles", 240: "ch3_particles_240", 400: "ch3_particles_400"}
HEADERS = {"fluid particles (thesis)": "N (thesis)", "CPU min per revolution": "CPU min / rev",
           "thesis min per revolution": "thesis min / rev", "max |ρ/ρ0 − 1|": "max |δρ/ρ0|",
           "ledger residual / max(work, KE)": "ledger", "blob mismatch at 120 s (mm)": "blob mismatch 120 s (mm)"}


def cpu_minutes_per_revolution(a):
    """Wall time x threads x ranks per cam revolution, in minutes."""
    revs = a["t_end"] / a["revolution_period"]
    return a["wall_time_s"] * a["threads"] * a["ranks"] / 60.0 / revs if revs > 0 else math.nan


def mismatch_reference(runs, r):
    """The run a run's blob is compared with: the main run for a resolution or method comparison, the first
    viscosity run for the other viscosity runs; None for the rest."""
    if r["role"] in ("resolution", "compare"):
        return next(((q, s) for q, s in runs if q["role"] == "main"), None)
    if r["role"] == "viscosity":
        first = next(((q, s) for q, s in runs if q["role"] == "viscosity"), None)
        return first if first is not None and first[0]["name"] != r["name"] else None
    return None


def mismatch_at(runs, r, s, t):
    """Blob mismatch (mm) of run r against its reference run at time t, or NaN."""
    ref = mismatch_reference(runs, r)
    if ref is None:
        return math.nan
    a, b = panel_positions(ref[1], t, "blob"), panel_positions(s, t, "blob")
    return blob_mismatch(*a, *b) if a is not None and b is not None else math.nan


def runs_table(runs, at=120.0):
    """``runs``: (run dict, summary) in config order. The blob mismatch at `at` s against the run it is compared
    with (a resolution or method run against the main run, a viscosity run against the first one) stands beside
    the cost: error against run time."""
    out = []
    for r, s in runs:
        a = s.attrs
        p = yaml.safe_load(a["scene_config"])
        key = THESIS_COUNTS.get(int(p["n_across"]))
        out.append({
            "run": r["name"], "role": r["role"], "method": p["method"], "boundary": p["boundary"],
            "kernel": p["kernel"], "h": p["smoothing_length"], "rotation": p["rotation"], "μ (Pa s)": p["mu"],
            "n across": int(p["n_across"]), "fluid particles": int(a["n_fluid"]),
            "fluid particles (thesis)": L[key].text if key else "–",
            "Δp (mm)": a["dp"], "c0 (mm/s)": a["sound_speed"], "t_end (s)": a["t_end"], "steps": int(a["n_steps"]),
            "CPU min per revolution": cpu_minutes_per_revolution(a),
            "thesis min per revolution": L["ch3_minutes_per_rev"].value if int(p["n_across"]) == 160 else math.nan,
            "max |ρ/ρ0 − 1|": a["max_density_error"],
            "compared with": (mismatch_reference(runs, r) or ({"name": "–"}, None))[0]["name"],
            f"blob mismatch at {at:g} s (mm)": mismatch_at(runs, r, s, at),
            "ledger residual / max(work, KE)": a["energy_residual_rel"],
            "stopped": a["failure"] or "",
        })
    return pd.DataFrame(out)


def slope_order(slopes):
    """+1 if the early slope rises with L at every step, -1 if it falls at every step, else 0."""
    d = np.diff(np.asarray(slopes, float))
    if d.size and np.all(d > 0):
        return 1
    if d.size and np.all(d < 0):
        return -1
    return 0


ORDER_TEXT = {1: "rises with L", -1: "falls with L", 0: "not monotonic in L"}
# the orders the thesis states (Sec. 3.6.3): the chambers' slope rises with L, the inner region's falls with L
THESIS_ORDER = {"chambers": 1, "inner": -1}


def judged_order(s, i):
    """The slope order of colouring i judged on the headroom used, (M - M0) / (M_ceil - M0), over the length
    scales the run resolves; the raw order where a summary predates the ceilings."""
    if "headroom_slope" not in s:
        return slope_order(s["initial_slope"].values[i])
    ok = np.asarray(s["resolved"].values, bool)
    return slope_order(s["headroom_slope"].values[i][ok])


def mixing_table(runs):
    """One row per (run with a mixing curve, colouring, L): plateau time and early slope, the thesis' statement."""
    out = []
    for r, s in runs:
        if r["role"] not in ("main", "long"):
            continue
        for i, c in enumerate(MIXING_COLOURINGS):
            slopes = s["initial_slope"].values[i]
            order = ORDER_TEXT[judged_order(s, i)]
            thesis_plateau = L["ch3_plateau"].text if c == "chambers" else L["ch3_inner_slow"].text
            thesis_order = L["ch3_slope_chambers"].text if c == "chambers" else L["ch3_slope_inner"].text
            judged = "headroom_slope" in s
            for j, Lm in enumerate(s["length"].values):
                pt = float(s["plateau_time"].values[i, j])
                ok = bool(s["resolved"].values[j]) if judged else True
                row = {"run": r["name"], "colouring": c, "L (mm)": float(Lm),
                       "mean M at the end": float(s["mean_mixing"].values[i, -1, j])}
                if judged:
                    row["M_ceil"] = float(s["mixing_ceiling"].values[i, j])
                    row["headroom used at the end"] = float(s["headroom_used"].values[i, -1, j]) if ok else math.nan
                if "segregation" in s:   # Danckwerts' I (beyond the thesis) and the part of its fall to the floor
                    row["Danckwerts I at the end"] = float(s["segregation"].values[i, -1, j])
                    row["I floor"] = float(s["segregation_floor"].values[i, j])
                    row["fall of I made"] = float(s["segregation_removed"].values[i, -1, j]) if ok else math.nan
                row.update({
                    "plateau time (s)": round(pt, 1) if np.isfinite(pt) else (
                        "not reached" if ok else f"L < {s.attrs.get('min_length_dp', 0):g} Δp: not judged"),
                    "plateau over 0-W s (W: s)": window_plateaus(s, i, j),
                    "thesis plateau": thesis_plateau,
                    f"slope 0-{s.attrs['slope_window']:g} s (1/s)": float(slopes[j]),
                    "slope order (ours)": order, "thesis": thesis_order,
                })
                if judged:
                    row[f"headroom slope 0-{s.attrs['slope_window']:g} s (1/s)"] = float(s["headroom_slope"].values[i, j])
                out.append(row)
    return pd.DataFrame(out)


def window_plateaus(s, i, j):
    """Colouring i's plateau at scale j over each window 0-W the run reaches, as 'W: time' ('–' still rising)."""
    if "plateau_window_time" not in s:
        return ""
    return "; ".join(f"{W:g}: {t:.0f}" if np.isfinite(t) else f"{W:g}: –" for W, t in
                     zip(s["plateau_window"].values, s["plateau_window_time"].values[i, :, j]))


TRANSPORT_CRITERION = 0.02  # issue 26: doubling c0 should move particles by < 2 % of their displacement per period
C0_STEP = "c0 step, SPH − SPH (% of displacement)"   # the pair that differs from its partner in c0 alone


def transport_table(ref):
    """The Stokes comparison (mixer_reference's dataset): per run its mu, Reynolds number, c0, walls and the
    particle-by-particle SPH - Stokes difference over one period, and beside it each pair the run heads (a
    against b: a's positions over b's displacement) with its verdict against the 2 % criterion where only c0
    differs."""
    names = [str(n) for n in ref["run_run"].values]
    pairs = {}
    for a, b, d in zip(ref["pair_run_a"].values if "pair_run_a" in ref else [],
                       ref["pair_run_b"].values if "pair_run_b" in ref else [],
                       ref["pair_difference"].values if "pair_difference" in ref else []):
        pairs.setdefault(str(a), []).append((str(b), float(d)))
    c0 = dict(zip(names, (float(v) for v in ref["run_sound_speed"].values)))
    rows = []
    for i, name in enumerate(names):
        cells, c0_step = [], float("nan")
        for b, d in pairs.get(name, []):
            only_c0 = c0[b] != c0[name] and all(
                ref[f"run_{k}"].values[i] == ref[f"run_{k}"].values[names.index(b)] for k in ("mu", "boundary"))
            verdict = ((" meets" if d < TRANSPORT_CRITERION else " misses") + f" the {100 * TRANSPORT_CRITERION:g} % "
                       f"c0 criterion" if only_c0 else "")
            cells.append(f"{100 * d:.1f} % against {b}{verdict}")
            c0_step = 100 * d if only_c0 else c0_step
        rows.append({"run": name, "μ (Pa s)": float(ref["run_mu"].values[i]),
                     "Re (ρ ω r² / μ)": float(ref["run_reynolds"].values[i]),
                     "c0 (tip speeds)": float(ref["run_sound_speed"].values[i]),
                     "walls": str(ref["run_boundary"].values[i]), "n across": int(ref["run_n_across"].values[i]),
                     "Stokes RMS displacement (mm)": float(ref["run_displacement_mm"].values[i]),
                     "SPH − Stokes (% of displacement)": 100 * float(ref["run_stokes_difference"].values[i]),
                     "median particle (% of displacement)": 100 * float(
                         ref["run_stokes_difference_median"].values[i]) if "run_stokes_difference_median" in ref
                     else float("nan"),
                     "SPH − SPH pair": "; ".join(cells) or "–", C0_STEP: c0_step})
        if "run_sph_power" in ref:   # the cams' power over the run's last period after the spin-up
            rows[-1].update({"cams' power, SPH (W/m)": float(ref["run_sph_power"].values[i]),
                             "Stokes power (W/m)": float(ref["run_stokes_power"].values[i]),
                             "SPH / Stokes power": float(ref["run_power_ratio"].values[i]),
                             "power window (s)": f"{float(ref['run_power_t0'].values[i]):g}–"
                                                 f"{float(ref['run_power_t1'].values[i]):g}"})
    return pd.DataFrame(rows)


def verdict_runs(runs):
    """The runs the verdict table compares: all but the counter-rotating one."""
    return [(r, s) for r, s in runs if r["role"] != "counter"]


def common_window(runs):
    """The slope window every run reaches (s): the shortest run's end."""
    return min(float(s.attrs["t_end"]) for _, s in runs)


def common_lengths(runs):
    """The length scales every run resolves (each run's `resolved`; all where a summary predates it)."""
    ok = None
    for _, s in runs:
        r = np.asarray(s["resolved"].values, bool) if "resolved" in s else np.ones(s["length"].size, bool)
        ok = r if ok is None else ok & r
    return ok


def window_orders(s, t_max, ok):
    """Per colouring: the order in L of the headroom used's least-squares slope over 0 <= t <= t_max at the scales
    `ok`, and the headroom used at t_max for them."""
    t = np.asarray(s["time"].values, float)
    sel = t <= t_max + 1e-9
    used = s["headroom_used"].values
    out = {}
    for i, c in enumerate(MIXING_COLOURINGS):
        slopes = [np.polyfit(t[sel], used[i, sel, j], 1)[0] for j in np.flatnonzero(ok)] if sel.sum() > 1 else []
        at = [float(np.interp(t_max, t, used[i, :, j])) for j in np.flatnonzero(ok)]
        out[c] = (slope_order(slopes), at)
    return out


def verdict_groups(runs):
    """The run sets the verdict table compares, each over the window all its runs reach: every run but the
    counter-rotating one (the shortest window), then, where it is longer, the runs that go beyond that window (a
    transport run taken past its one flow period joins them)."""
    runs = verdict_runs(runs)
    groups = [runs]
    shortest = common_window(runs) if runs else 0.0
    longer = [(r, s) for r, s in runs if float(s.attrs["t_end"]) > shortest + 1e-9]
    if longer and len(longer) > 1 and common_window(longer) > common_window(runs) + 1e-9:
        groups.append(longer)
    return groups


def verdict_table(runs):
    """Chapter 3's verdicts against the settings they do not study: every run (μ, c0, walls, resolution, method),
    the slope order of each colouring's headroom used over the window all runs of its group reach (verdict_groups),
    at the scales all resolve, beside the thesis' orders and the main run's over the same window. The
    counter-rotating run is left out: its flow is another one (Fig. 3.9), not a setting."""
    runs = verdict_runs(runs)
    if not runs or any("headroom_used" not in s for _, s in runs):
        return pd.DataFrame()
    rows, windows = [], []
    for group in verdict_groups(runs):
        t_c, ok = common_window(group), common_lengths(group)
        windows.append((t_c, list(map(float, group[0][1]["length"].values[ok]))))
        main = next((s for r, s in group if r["role"] == "main"), None)
        ref = window_orders(main, t_c, ok) if main is not None else {}
        for r, s in group:
            rows.append(_verdict_row(r, s, t_c, ok, ref))
    out = pd.DataFrame(rows)
    out.attrs.update(window=windows[0][0], lengths=windows[0][1], windows=windows)
    return out


def _verdict_row(r, s, t_c, ok, ref):
    """One run's row of the verdict table over 0-t_c at the scales ok, against the main run's orders ref."""
    p = yaml.safe_load(s.attrs["scene_config"])
    row = {"run": r["name"], "window (s)": f"0-{t_c:g}", "role": r["role"], "n across": int(p["n_across"]),
           "μ (Pa s)": p["mu"], "c0 (tip speeds)": p["sound_speed"], "walls": p["boundary"],
           "method": p["method"], "rotation": p["rotation"],
           "inner radius (mm)": float(s.attrs.get("inner_radius", math.nan)),
           "inner region from": s.attrs.get("inner_source", "key")}
    for c, (order, at) in window_orders(s, t_c, ok).items():
        row[f"{c}: slope order"] = ORDER_TEXT[order]
        row[f"{c}: as the main run"] = ("–" if r["role"] == "main" or not ref else
                                        ("same" if order == ref[c][0] else "differs"))
        row[f"{c}: headroom used at the window's end"] = ", ".join(f"{v:.2f}" for v in at)
    return row


def settings_table(main):
    """The main run's verdicts under the analysis settings they do not study (analysis.mixer_settings): per case,
    each colouring's slope order in L of the headroom used at the scales it resolves, whether it is the nominal
    order, and the headroom used at the end."""
    if main is None or "settings_case" not in main:
        return pd.DataFrame()
    lengths = main["length"].values
    rows, nominal = [], {}
    for k, case in enumerate(str(c) for c in main["settings_case"].values):
        ok = np.asarray(main["settings_resolved"].values[k], bool)
        row = {"setting": case, "slope window (s)": f"0-{float(main['settings_window'].values[k]):g}",
               "scales judged, L (mm)": ", ".join(f"{v:g}" for v in lengths[ok])}
        for i, c in enumerate(MIXING_COLOURINGS):
            order = slope_order(main["settings_slope"].values[k, i][ok])
            nominal.setdefault(c, order)
            row[f"{c}: slope order"] = ORDER_TEXT[order]
            row[f"{c}: as nominal"] = "–" if k == 0 else ("same" if order == nominal[c] else "differs")
            row[f"{c}: headroom used at the end"] = ", ".join(
                f"{v:.2f}" for v in main["settings_used_end"].values[k, i][ok])
        rows.append(row)
    return pd.DataFrame(rows)

