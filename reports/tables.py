"""Table builders: analysis outputs in, display DataFrames out; each written as CSV and as an HTML fragment.

The CSV keeps full precision (it is the machine-readable record); the HTML fragment rounds for reading.
Every table that has a reference value (exact solution, Ghia et al. 1982, target) shows it beside ours.
"""
from __future__ import annotations

import html
import math
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.targets import TARGET_SCENES, check_target, meets, scene_tolerance
from analysis.literature import LITERATURE

# the shared cell helpers (also importable from here, as reports.tables.format_value etc.); this module never
# imports reports.captions: caption text in a cell is handed in by the caller (tests/test_layers.py)
from .format import _is_missing, format_value, is_met, pct, preset_columns, preset_label, run_status, stopped_mask

# ----------------------------------------------------------------------------------------------- formatting


RUN_COLUMN = "path"  # the run file a row came from: not shown, carried as the row's data-run attribute


def html_table(df, formats=None, caption=None, classes="data", status_column=None, headers=None):
    """An HTML <table> fragment of ``df`` (escaped; no inline styles, the report stylesheet styles it).

    ``status_column``: a column of booleans; its rows get class "pass" / "fail". ``headers``: display names of
    some columns (the CSV keeps the column names). A ``path`` column (the run file of the row) is not shown: it
    becomes the row's ``data-run`` attribute, by which the report marks rows that come from stale runs.
    """
    formats = formats or {}
    headers = headers or {}
    shown = [c for c in df.columns if c != RUN_COLUMN]
    out = [f'<table class="{html.escape(classes)}">']
    if caption:
        out.append(f"<caption>{html.escape(caption)}</caption>")
    out.append("<thead><tr>" + "".join(f"<th>{html.escape(str(headers.get(c, c)))}</th>" for c in shown)
               + "</tr></thead>")
    out.append("<tbody>")
    for _, row in df.iterrows():
        cls = ""
        if status_column is not None and status_column in df.columns and not _is_missing(row[status_column]):
            v = row[status_column]
            if is_met(v):
                cls = ' class="pass"'
            elif isinstance(v, str) and v.startswith("stopped at"):
                cls = ' class="fail stopped"'
            else:
                cls = ' class="fail"'
        run = row.get(RUN_COLUMN) if RUN_COLUMN in df.columns else None
        attr = f' data-run="{html.escape(str(run), quote=True)}"' if isinstance(run, str) and run else ""
        cells = "".join(f"<td>{html.escape(format_value(row[c], formats.get(c)))}</td>" for c in shown)
        out.append(f"<tr{cls}{attr}>{cells}</tr>")
    out.append("</tbody></table>")
    return "\n".join(out) + "\n"


def mark_stale_rows(fragment, stale):
    """The fragment with every row whose data-run is a stale run file (reports.provenance.stale_runs entries)
    marked: class "stale" and a leading "stale" label naming the solver that made it. Paths compare resolved."""
    import re

    bad = {str(Path(r["path"]).resolve()): r for r in stale}
    if not bad:
        return fragment

    def one(m):
        attrs, run = m.group(1), html.unescape(m.group(2))
        r = bad.get(str(Path(run).resolve()))
        if r is None:
            return m.group(0)
        if 'class="' in attrs:
            attrs = attrs.replace('class="', 'class="stale ', 1)
        else:
            attrs += ' class="stale"'
        label = (f'<span class="stale-mark" title="made by solver {html.escape(str(r["solver_hash"]))}, now '
                 f'{html.escape(str(r["current"]))}">stale</span> ')
        return f'<tr{attrs} data-run="{m.group(2)}"><td>{label}'

    return re.sub(r'<tr((?: class="[^"]*")?) data-run="([^"]*)"><td>', one, fragment)


def write_table(df, csv_path, html_path, formats=None, caption=None, status_column=None, headers=None):
    """Write the CSV (full precision) and the HTML fragment of one table (``headers``: HTML column names)."""
    Path(csv_path).parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(csv_path, index=False)
    Path(html_path).write_text(html_table(df, formats, caption, status_column=status_column, headers=headers))
    return df


# ----------------------------------------------------------------------------------------------- validation


def _statuses(df):
    return [run_status(r) for _, r in df.iterrows()]


def _ordered(df, reference=None, by=("scene", "variant", "resolution")):
    df = df.copy()
    if reference is not None and "variant" in df.columns:
        df["_ref"] = (df["variant"].astype(str) != str(reference)).astype(int)
        keys = [k for k in by if k != "variant"]
        keys = keys[:1] + ["_ref", "variant"] + keys[1:] if keys else ["_ref", "variant"]
        df = df.sort_values([k for k in keys if k in df.columns], kind="stable").drop(columns="_ref")
    else:
        df = df.sort_values([k for k in by if k in df.columns], kind="stable")
    return df.reset_index(drop=True)


def validation_errors_table(errors, reference=None):
    """Every validation run: scene, variant, settings, resolution, size, error, run time, and why a run that a
    guard stopped has no error (column `failure`, empty for runs that finished)."""
    cols = ["scene", "variant", "method", "kernel", "h_over_dp", "viscosity", "wall_order", "resolution",
            "n_particles", "n_steps", "error", "signed_error", "wall_time_s", "loop_time_s", "status", "failure",
            "path"]
    df = _ordered(errors, reference)
    if not df.empty:
        df["status"] = [s or "finished" for s in _statuses(df)]
        stop = stopped_mask(df)
        if stop.any():  # the stop in place of the number
            df["error"] = df["error"].astype(object)
            df.loc[stop, "error"] = df.loc[stop, "status"]
    return df[[c for c in cols if c in df.columns]]


def validation_presets_table(errors, reference=None):
    """The validation error of every (scene, resolution) with one column per variant, the reference (sphmix
    preset) first and the thesis-preset variants next to it: the two methods side by side. The metric is each
    scene's (column `error` of the errors table); a variant not run at that resolution shows as missing."""
    if errors.empty:
        return pd.DataFrame(columns=["scene", "resolution"])
    cols = preset_columns(errors, reference)
    scenes = [s for s in ("taylor_green", "couette", "poiseuille", "lid_driven_cavity") if s in set(errors["scene"])]
    scenes += [s for s in dict.fromkeys(errors["scene"]) if s not in scenes]
    rows = []
    for scene in scenes:
        sub = errors[errors["scene"] == scene]
        for n in sorted(set(sub["resolution"].astype(int))):
            row = {"scene": scene, "resolution": n}
            for name, method in cols:
                hit = sub[(sub["variant"].astype(str) == name) & (sub["resolution"].astype(int) == n)]
                if len(hit) and run_status(hit.iloc[0]):
                    row[preset_label(name, method)] = run_status(hit.iloc[0])
                else:
                    row[preset_label(name, method)] = float(hit["error"].iloc[0]) if len(hit) else math.nan
            rows.append(row)
    return pd.DataFrame(rows, columns=["scene", "resolution"] + [preset_label(n, m) for n, m in cols])


def orders_table(orders, reference=None):
    cols = ["scene", "variant", "order", "C", "n_runs", "resolution_min", "resolution_max", "error_at_finest",
            "stopped"]
    df = _ordered(orders, reference, by=("scene", "variant"))
    if "finest_status" in df.columns:  # the finest run stopped: its stop in place of the number
        st = [v if isinstance(v, str) and v.startswith("stopped at") else "" for v in df["finest_status"]]
        df["error_at_finest"] = [v or e for v, e in zip(st, df["error_at_finest"].astype(object))]
    return df[[c for c in cols if c in df.columns]]


def decay_table(errors, targets, reference=None):
    """Taylor-Green kinetic-energy decay rate, measured against exact 16 pi^2 nu, with the target check at the
    target resolution and Reynolds number."""
    tg = errors[errors["scene"] == "taylor_green"].copy()
    if tg.empty:
        return pd.DataFrame(columns=["variant", "nx", "re", "decay_rate", "decay_rate_exact", "relative_error",
                                     "target", "meets_target"])
    tg["relative_error"] = (pd.to_numeric(tg["decay_rate"]) / pd.to_numeric(tg["decay_rate_exact"]) - 1.0).abs()
    at_target = (tg["resolution"].astype(int) == int(targets["taylor_green_nx"])) & np.isclose(
        pd.to_numeric(tg.get("re", np.nan), errors="coerce"), float(targets["taylor_green_re"]))
    tg["target"] = np.where(at_target, float(targets["taylor_green_decay_rel"]), np.nan)
    status = _statuses(tg)
    tg["meets_target"] = [(st if st else meets(e, t)) if at else (st or None)
                          for e, t, at, st in zip(tg["relative_error"], tg["target"], at_target, status)]
    tg["status"] = [st or "finished" for st in status]
    tg["signed_error"] = pd.to_numeric(tg["decay_rate"]) / pd.to_numeric(tg["decay_rate_exact"]) - 1.0
    tg = _ordered(tg, reference, by=("variant", "resolution"))
    out = tg.rename(columns={"resolution": "nx"})
    cols = ["variant", "method", "nx", "re", "decay_rate", "decay_rate_exact", "relative_error", "signed_error",
            "target", "meets_target", "status", "path"]
    return out[[c for c in cols if c in out.columns]]




def targets_table(errors, targets, reference, note=None):
    """The validation rows of the at-a-glance table: one per scene with the target, our number and the verdict
    (analysis.targets.check_target: met True / False; a stopped run's "stopped at t = T: cause" stands in place
    of both the number and the verdict), the run file it came from (path) and the caption's sentence (note).

    ``note``: the caption's sentence of a scene, called as note(errors, scene, targets, reference) (the report
    passes captions.target_sentence); without it the note column is empty."""
    from .style import scene_title

    rows = []
    for scene in [s for s in TARGET_SCENES if s in set(errors["scene"])]:
        c = check_target(errors, scene, targets, reference)
        ours = c.status or pct(c.value)
        met = c.status or c.met
        rows.append({"scene": scene_title(scene), "target": pct(c.tolerance), "ours": ours,
                     "run": f"{reference}, {c.where}", "meets_target": met, "path": c.path or "",
                     "note": note(errors, scene, targets, reference) if note is not None else ""})
    return pd.DataFrame(rows, columns=["scene", "target", "ours", "run", "meets_target", "path", "note"])


BUDGET_COLUMNS = ["total_error", "operator_error", "linear_part", "lattice_floor", "linear_minus_floor", "w_part",
                  "remainder"]


def tg_budget_table(budget, reference=None):
    """The Taylor-Green error budget (analysis.error_budget) in percent: per variant and nx the run's decay-rate
    error, the t = 0 operator error split into its linear part (beside the analytic lattice floor) and the |w|
    part, and the remainder (time stepping, disorder, shifting)."""
    cols = ["variant", "method", "viscosity", "viscosity_calibration", "nx"]
    df = _ordered(budget.rename(columns={"nx": "resolution"}), reference, by=("variant", "resolution"))
    df = df.rename(columns={"resolution": "nx"})
    out = df[[c for c in cols if c in df.columns]].copy()
    for c in BUDGET_COLUMNS:
        out[f"{c}_pct"] = 100.0 * pd.to_numeric(df[c], errors="coerce")
    return out.reset_index(drop=True)


def anticlump_table(summary):
    """One row per anti-clumping case: its settings, the clumping of the final snapshot, the Taylor-Green
    decay-rate error and the ledger residual (from analysis/anticlump.csv)."""
    cols = ["case", "anticlump", "anticlump_form", "anticlump_tension", "close_fraction", "n_close", "R_close",
            "min_nn_dp", "mean_nn_dp", "decay_rate_error", "residual_rel"]
    return summary[[c for c in cols if c in summary.columns]].reset_index(drop=True)


ANTICLUMP_HEADERS = {"anticlump": "ε", "anticlump_form": "form", "anticlump_tension": "tension",
                     "close_fraction": "clumped", "n_close": "n clumped", "min_nn_dp": "min nn / Δp",
                     "mean_nn_dp": "mean nn / Δp", "decay_rate_error": "decay-rate error",
                     "residual_rel": "ledger residual"}
ANTICLUMP_FORMATS = {"close_fraction": ".3f", "R_close": ".3f", "min_nn_dp": ".3f", "mean_nn_dp": ".3f",
                     "decay_rate_error": "+.3f", "residual_rel": ".1e"}


LEDGER_COLUMNS = ["residual_rel", "kinetic_energy_rel", "elastic_energy_rel", "viscous_energy_rel",
                  "external_energy_rel", "wall_energy_rel", "anticlump_energy_rel", "shifting_energy_rel",
                  "smoothing_energy_rel", "boundary_energy_rel", "non_physical_rel"]
# short HTML headers of the ledger table (the CSV keeps the column names)
LEDGER_HEADERS = {"residual_rel": "max |residual|", "kinetic_energy_rel": "kinetic", "elastic_energy_rel": "elastic",
                  "viscous_energy_rel": "viscous", "external_energy_rel": "external", "wall_energy_rel": "wall",
                  "anticlump_energy_rel": "anticlump", "shifting_energy_rel": "shifting",
                  "smoothing_energy_rel": "smoothing", "boundary_energy_rel": "boundary force",
                  "non_physical_rel": "non-physical", "non_physical_ok": "non-physical ≤ bound",
                  "within_tolerance": "ok", "resolution": "res"}
BUDGET_HEADERS = {"viscosity_calibration": "calibration", "signal_velocity": "v_sig", "total_error_pct": "total %",
                  "operator_error_pct": "operator %", "linear_part_pct": "linear %", "lattice_floor_pct": "floor %",
                  "linear_minus_floor_pct": "linear − floor %", "w_part_pct": "|w| %", "remainder_pct": "remainder %"}


def energy_ledger_table(ledger, tolerance, non_physical_bound=0.01):
    """Every run's energy ledger (analysis.validation_ledger.energy_ledger) relative to its max kinetic energy, with
    the checks residual_rel <= tolerance (column within_tolerance) and non_physical_rel <= non_physical_bound
    (column non_physical_ok: the work of shifting and density fixes, bounded for the sphmix method's runs only; the
    thesis method's density re-initialisation is one of its studies; a ledger CSV without the column gets nan)."""
    cols = ["study", "scene", "variant", "method", "resolution"] + LEDGER_COLUMNS
    df = ledger.copy()
    df["tolerance"] = float(tolerance)
    df["within_tolerance"] = pd.to_numeric(df["residual_rel"], errors="coerce").map(
        lambda v: meets(v, tolerance)).astype(object)
    if "non_physical_rel" not in df.columns:
        df["non_physical_rel"] = np.nan
    df["non_physical_bound"] = float(non_physical_bound)
    df["non_physical_ok"] = (pd.to_numeric(df["non_physical_rel"], errors="coerce").abs()
                             .map(lambda v: meets(v, non_physical_bound))).astype(object)
    if "method" in df.columns:  # the bound is the sphmix method's; the thesis' own density smoothing is a study
        other = df["method"].astype(str) != "sphmix"
        df.loc[other, "non_physical_ok"] = "not bounded (thesis method)"
    stop = stopped_mask(df)
    if stop.any():  # a stopped run's ledger is never "ok": the stop in place of the verdict
        df.loc[stop, "within_tolerance"] = [run_status(r) for _, r in df[stop].iterrows()]
    order = {"validation": 0, "conservation": 1, "anticlump": 2, "decaying": 3}
    df["_o"] = df["study"].map(order).fillna(9)
    df = df.sort_values(["_o", "scene", "variant", "resolution"], kind="stable").drop(columns="_o")
    return df[[c for c in cols + ["non_physical_ok", "within_tolerance", "failure", "path"]
               if c in df.columns]].reset_index(drop=True)


def channel_profile_errors_table(details, targets, reference=None):
    """Couette / Poiseuille profile error at every snapshot time, for every run (from run_error's
    profile_errors), with the target check. A stopped run gets one row: its stop time, and "stopped at t = T:
    cause" in place of the error and the verdict."""
    tol = scene_tolerance("couette", targets)
    rows = []
    for d in details:
        if d.get("scene") not in ("couette", "poiseuille"):
            continue
        base = {"scene": d["scene"], "variant": d["variant"], "resolution": d["resolution"], "target": tol,
                "path": d.get("path", "")}
        status = d.get("status") or ""
        if isinstance(status, str) and status.startswith("stopped at"):
            rows.append({**base, "time": d.get("stopped_at", np.nan), "error": status, "meets_target": status})
            continue
        profile = d.get("profile_errors")
        for t, err in (profile if isinstance(profile, (list, tuple)) else []):
            rows.append({**base, "time": float(t), "error": float(err), "meets_target": meets(err, tol)})
    df = pd.DataFrame(rows, columns=["scene", "variant", "resolution", "time", "error", "target",
                                     "meets_target", "path"])
    if df.empty:
        return df
    return _ordered(df, reference, by=("scene", "variant", "resolution", "time"))


def cavity_centreline_table(centreline, target):
    """SPH centreline velocities at the Ghia et al. (1982) points, beside the published values."""
    g = centreline[centreline["kind"] == "ghia"].copy()
    g["deviation"] = (g["sph"] - g["ghia"]).abs()
    g["target"] = float(target)
    g["meets_target"] = [meets(d, target) for d in g["deviation"]]
    g = g.rename(columns={"s": "position"})
    return g[["line", "position", "sph", "ghia", "deviation", "target", "meets_target"]].reset_index(drop=True)


# ----------------------------------------------------------------------------------------------- checks


def method_checks_table(reversibility=None, conservation=None):
    """Reversibility and conservation numbers as one (quantity, value, meaning) table."""
    rows = []
    if reversibility:
        r = reversibility
        ladder = r.get("ladder") or [r]
        for trip in ladder:
            rows.append({"check": "reversibility", "quantity": f"max |x1 - x0| / dp, N = {trip.get('n_steps')}",
                         "value": trip.get("max_distance_dp"),
                         "meaning": f"N steps forward, velocities reversed, N steps back (dt = "
                                    f"{format_value(r.get('dt'))}, nx = {r.get('nx')}, viscosity none)"})
        rows += [
            {"check": "reversibility", "quantity": f"RMS |x1 - x0| / dp, N = {r.get('n_steps')}",
             "value": r.get("rms_distance_dp"),
             "meaning": "RMS over all particles of the distance from the starting position"},
            {"check": "reversibility", "quantity": f"max |v1 + v0| / U, N = {r.get('n_steps')}",
             "value": r.get("max_velocity_error"),
             "meaning": "velocity mismatch after the round trip (sign flipped back), relative to U = 1"},
        ]
    if conservation:
        c = conservation
        what = {"momentum_x_drift": "max |P_x(t) - P_x(0)| / (M U)",
                "momentum_y_drift": "max |P_y(t) - P_y(0)| / (M U)",
                "mechanical_energy_drift": "max |E(t) - E(0)| / E(0), E = kinetic + elastic",
                "total_energy_drift": "max |E_tot(t) - E_tot(0)| / E_tot(0)"}
        for key, meaning in what.items():
            if key in c:
                rows.append({"check": "conservation", "quantity": key, "value": c[key],
                             "meaning": f"{meaning}; inviscid periodic Taylor–Green, nx = {c.get('nx')}, "
                                        f"t_end = {format_value(c.get('t_end'))}, {c.get('n_steps')} steps"})
    return pd.DataFrame(rows, columns=["check", "quantity", "value", "meaning"])


def stability_table(records):
    """One row per stability case: what we asked for, what we expected, what happened and the message."""
    rows = []
    for r in records:
        rows.append({
            "case": r.get("case"),
            "description": r.get("description", ""),
            "overrides": ", ".join(f"{k}={format_value(v)}" for k, v in sorted((r.get("overrides") or {}).items())),
            "expected": r.get("expect"),
            "outcome": r.get("outcome"),
            "exit_code": r.get("exit_code"),
            "as_expected": r.get("outcome") == r.get("expect"),
            "wall_time_s": r.get("wall_time"),
            "message": r.get("message", ""),
        })
    return pd.DataFrame(rows, columns=["case", "description", "overrides", "expected", "outcome", "exit_code",
                                       "as_expected", "wall_time_s", "message"])


# ----------------------------------------------------------------------------------------------- scaling


def scaling_runs_table(runs):
    """Every scaling run (per study): layout, size, time per step, cost per particle-step, speed-up,
    efficiency, ghost fraction and communication per rank (analysis.scaling.scaling_table)."""
    cols = ["study", "ranks", "threads", "decomposition", "particles", "particles_per_rank", "n_steps",
            "step_time_s", "core_ns_per_particle_step", "speedup", "efficiency", "ghost_fraction",
            "comm_bytes_per_rank_per_step", "comm_messages_per_rank_per_step", "cpu_cores_used",
            "step_time_source"]
    return runs[[c for c in cols if c in runs.columns]].reset_index(drop=True)


def scaling_model_table(model):
    """The cost model beside the measurement where there is one, and its extrapolation (model_table)."""
    cols = ["study", "ranks", "nx", "decomposition", "particles_per_rank", "measured_step_time_s",
            "model_step_time_s", "calibrated_step_time_s", "model_error", "speedup_calibrated",
            "efficiency_calibrated", "ghost_fraction_model", "comm_bytes_per_rank_per_step",
            "comm_messages_per_rank_per_step"]
    return model[[c for c in cols if c in model.columns]].reset_index(drop=True)


# ----------------------------------------------------------------------------------------------- chapter 5

L = LITERATURE  # the published numbers (analysis.literature), each with its source


def time_or_not_reached(value, t_end, fmt=".3g"):
    """A crossing time as text, or "not reached by t = ..." when the run ended first (nan)."""
    if _is_missing(value) or not np.isfinite(float(value)):
        return f"not reached by t = {float(t_end):g}"
    return format(float(value), fmt)


def exponent_or_reason(attrs, name):
    p = attrs.get(f"p_{name}")
    if p is not None and np.isfinite(float(p)):
        return f"{float(p):.2f} (fit over {float(attrs[f'p_{name}_from']):g}–{float(attrs[f'p_{name}_to']):g})"
    return f"not measured: {attrs.get(f'p_{name}_why', 'no samples')}"


def _median_time(runs, col):
    vals = pd.to_numeric(runs[col], errors="coerce").dropna() if col in runs else pd.Series(dtype=float)
    return (float(vals.median()), len(vals)) if len(vals) else (math.nan, 0)


def ours_column(ens):
    """Column name of one preset's results in the comparison table: ours_<method> (or ours without a method)."""
    m = ens.attrs.get("cfg_method")
    return f"ours_{m}" if m else "ours"


def _ours_cells(ens, runs, acc=None):
    """The 'ours' cell of every comparison row for one ensemble (keys as in decaying_comparison_table)."""
    a = ens.attrs
    nr, n, t_end = int(a["n_runs"]), int(a["n"]), float(a["t_end_common"])
    cells = {"ensemble": f"{nr} run{'s' if nr != 1 else ''}, {n}², t_end = {t_end:g}",
             "strong": f"{int(a['counts_strong'])} of {nr}", "weak": f"{int(a['counts_weak'])} of {nr}",
             "none": f"{int(a['counts_none'])} of {nr}",
             "thesis_counts": f"{int(a['counts_strong_thesis'])} / {int(a['counts_weak_thesis'])} / "
                              f"{int(a['counts_none_thesis'])}"}
    for col in ("t_L", "t_L_thesis"):
        med, k = _median_time(runs, col)
        cells[col] = (f"{med:.3g} (median of {k} runs that reach it)" if k else time_or_not_reached(math.nan, t_end))
    cells["t_E"] = time_or_not_reached(float(a.get("t_E", math.nan)), t_end)
    cells["p_clercx"] = exponent_or_reason(a, "clercx")
    cells["p_late"] = exponent_or_reason(a, "late")
    if acc is not None:
        aa = acc.attrs
        cells["fourier"] = (f"k = {int(aa['k_accurate'])} = {float(aa['k_accurate_over_n']):.2f} N (N = "
                            f"{int(aa['n_per_side'])}, t = {float(aa['snapshot_time']):g})")
    return cells


def decaying_comparison_table(ens, runs, acc=None, others=None, notes=None):
    """Ours beside the thesis' SPH ensemble and Clercx et al. (1999): spin-up counts, crossing times, <k^2>
    exponents, spectrum accuracy. ``ens``, ``runs``: the main ensemble (column ours_<method>); ``others``: a list
    of (ensemble, runs) of other presets, one more column each. The note column says why the main ensemble
    differs from the thesis where it does, from the data; its wording is the caller's ``notes``, called as
    notes(ens.attrs, reach, accurate_over_n) -> {row key: note} (the workflow passes
    captions.decaying.comparison_notes); without it the note column is empty."""
    a = ens.attrs
    level, strong_by = float(a.get("strong_level", 0.6)), float(a.get("strong_by", 60.0))
    e_level = float(a.get("energy_level", 1e-3))
    ours = {ours_column(ens): _ours_cells(ens, runs, acc)}
    for o_ens, o_runs in others or []:
        ours.setdefault(ours_column(o_ens), _ours_cells(o_ens, o_runs))
    notes = {} if notes is None else notes(a, {col: _median_time(runs, col) for col in ("t_L", "t_L_thesis")},
                                           None if acc is None else acc.attrs["k_accurate_over_n"])
    rows = []

    def row(key, quantity, thesis, clercx):
        r = {"quantity": quantity, "thesis_sph": thesis, "clercx_1999": clercx}
        for col, cells in ours.items():
            r[col] = cells.get(key, "–")
        r["note"] = notes.get(key, "")
        rows.append(r)

    runs12 = int(L["ch5_runs"].value)
    row("ensemble", "ensemble", f"{runs12} runs, {L['ch5_n']}, t ≥ {L['ch5_t_L'].value:g}", f"{runs12} runs, spectral")
    row("strong", f"strong spin-up (|L̃| ≥ {level:g} by t = {strong_by:g})", str(L["ch5_strong"]),
        str(L["clercx_strong"]))
    row("weak", "weak spin-up", f"– ({L['ch5_none'].value} show little or no spin-up)", str(L["clercx_weak"]))
    row("none", "no spin-up", str(L["ch5_none"]), str(L["clercx_none"]))
    row("thesis_counts", "same counts with the thesis' L_n = √(4ρE)",
        f"{L['ch5_strong'].value} / – / {L['ch5_none'].value}",
        f"{L['clercx_strong'].value} / {L['clercx_weak'].value} / {L['clercx_none'].value}")
    for col, conv in (("t_L", "rigid rotation"), ("t_L_thesis", "thesis √(4ρE)")):
        row(col, f"time for |L̃| to reach {level:g} ({conv})", str(L["ch5_t_L"]), str(L["clercx_t_L"]))
    row("t_E", f"time for mean E/E(0) to reach {e_level:g}", str(L["ch5_t_E"]),
        f"{L['clercx_t_E']} (Re {L['ch5_re']})")
    row("p_clercx", "<k²> ~ t^p, 0.7 < t < 10", str(L["ch5_p_early"]), str(L["clercx_p"]))
    row("p_late", "<k²> ~ t^p, t > 20", str(L["ch5_p_late"]), "similar to the thesis")
    if acc is not None:
        row("fourier", f"SPH Fourier transform within {100 * float(acc.attrs['tol']):g}% up to",
            str(L["ch4_k_accurate"]), "–")
    return pd.DataFrame(rows, columns=["quantity", "thesis_sph", "clercx_1999", *ours, "note"])


def decaying_runs_table(runs):
    """One row per ensemble run: seed, class, crossing times (or not reached), exponents, cost."""
    cols = ["method", "seed", "n", "t_end", "spin_up", "spin_up_thesis", "max_abs_L", "final_L", "t_L", "t_L_thesis",
            "t_E", "final_energy_norm", "p_clercx", "p_late", "n_steps", "wall_time_s", "failure", "path"]
    df = runs[[c for c in cols if c in runs.columns]].copy()
    for c in ("t_L", "t_L_thesis", "t_E"):
        if c in df:
            df[c] = [time_or_not_reached(v, t) for v, t in zip(df[c], df["t_end"])]
    keys = [k for k in ("method", "seed") if k in df.columns]
    if "method" in df.columns:  # the main preset (first rows of the input) first
        first = list(dict.fromkeys(df["method"].astype(str)))
        df["_m"] = df["method"].astype(str).map({m: i for i, m in enumerate(first)})
        keys = ["_m", "seed"]
    return df.sort_values(keys, kind="stable").drop(columns=[c for c in ("_m",) if c in df]).reset_index(drop=True)


def decaying_convergence_table(summaries, figures=None):
    """The convergence runs (Figs. 5.7, 5.8): n, h/dp, h, E/E(0) at t = 2 and at the end, crossing time, spin-up
    class; ``figures`` (one label per summary, e.g. "5.7" / "5.8") goes into column `figure`, joined for a run
    that two figures share."""
    rows = []
    labels = list(figures) if figures is not None else [""] * len(summaries)
    for s, label in zip(summaries, labels):
        a = s.attrs
        t_early = min(2.0, float(a["t_end"]))
        rows.append({"seed": a["seed"], "n": a["n"], "h_over_dp": a["h_over_dp"], "h": a["h"], "t_end": a["t_end"],
                     "t_early": t_early,
                     "energy_early": float(np.interp(t_early, s["time"].values, s["energy_norm"].values)),
                     "final_energy_norm": a["final_energy_norm"],
                     "t_E": time_or_not_reached(a["t_E"], a["t_end"]), "spin_up": a["spin_up"],
                     "final_L": a["final_L"], "wall_time_s": a["wall_time_s"], "figure": label})
    df = pd.DataFrame(rows)
    key = ["n", "h_over_dp", "t_end"]
    joined = df.groupby(key, sort=False)["figure"].agg(lambda x: ", ".join(dict.fromkeys(v for v in x if v)))
    df = df.drop_duplicates(subset=key).drop(columns="figure").merge(joined.reset_index(), on=key)
    return df.sort_values(["h_over_dp", "n"]).reset_index(drop=True)
