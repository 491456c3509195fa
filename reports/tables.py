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

# ----------------------------------------------------------------------------------------------- formatting


def _is_missing(value):
    if value is None:
        return True
    try:
        return bool(pd.isna(value))
    except (TypeError, ValueError):
        return False


def format_value(value, fmt=None):
    """Human-readable cell text: floats to 3 significant digits unless ``fmt`` says otherwise."""
    if isinstance(value, (list, tuple, dict)):
        return str(value)
    if _is_missing(value):
        return "–"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if fmt is not None:
        try:
            return format(value, fmt)
        except (TypeError, ValueError):
            return str(value)
    if isinstance(value, (int, np.integer)):
        return f"{int(value)}"
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isinf(v):
            return "∞" if v > 0 else "−∞"
        if v != 0 and (abs(v) < 1e-3 or abs(v) >= 1e5):
            return f"{v:.3e}"
        if float(v).is_integer() and abs(v) < 1e5:
            return f"{int(v)}"
        return f"{v:.4g}"
    return str(value)


def html_table(df, formats=None, caption=None, classes="data", status_column=None):
    """An HTML <table> fragment of ``df`` (escaped; no inline styles, the report stylesheet styles it).

    ``status_column``: a column of booleans; its rows get class "pass" / "fail".
    """
    formats = formats or {}
    out = [f'<table class="{html.escape(classes)}">']
    if caption:
        out.append(f"<caption>{html.escape(caption)}</caption>")
    out.append("<thead><tr>" + "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns) + "</tr></thead>")
    out.append("<tbody>")
    for _, row in df.iterrows():
        cls = ""
        if status_column is not None and status_column in df.columns and not _is_missing(row[status_column]):
            cls = ' class="pass"' if bool(row[status_column]) else ' class="fail"'
        cells = "".join(f"<td>{html.escape(format_value(row[c], formats.get(c)))}</td>" for c in df.columns)
        out.append(f"<tr{cls}>{cells}</tr>")
    out.append("</tbody></table>")
    return "\n".join(out) + "\n"


def write_table(df, csv_path, html_path, formats=None, caption=None, status_column=None):
    """Write the CSV (full precision) and the HTML fragment of one table."""
    Path(csv_path).parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(csv_path, index=False)
    Path(html_path).write_text(html_table(df, formats, caption, status_column=status_column))
    return df


# ----------------------------------------------------------------------------------------------- validation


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
    cols = ["scene", "variant", "kernel", "h_over_dp", "viscosity", "resolution", "n_particles", "n_steps",
            "error", "wall_time_s", "loop_time_s", "failure"]
    df = _ordered(errors, reference)
    return df[[c for c in cols if c in df.columns]]


def orders_table(orders, reference=None):
    cols = ["scene", "variant", "order", "C", "n_runs", "resolution_min", "resolution_max", "error_at_finest"]
    df = _ordered(orders, reference, by=("scene", "variant"))
    return df[[c for c in cols if c in df.columns]]


def fit_orders(errors, fit_order):
    """Per (scene, variant) convergence order p of error ~ C n^-p with ``fit_order`` (analysis.validation)."""
    rows = []
    for (scene, variant), sub in errors.groupby(["scene", "variant"], sort=False):
        sub = sub.sort_values("resolution")
        p, c = fit_order(sub["resolution"].to_numpy(float), sub["error"].to_numpy(float))
        rows.append({"scene": scene, "variant": variant, "order": p, "C": c, "n_runs": len(sub),
                     "resolution_min": int(sub["resolution"].min()), "resolution_max": int(sub["resolution"].max()),
                     "error_at_finest": float(sub["error"].iloc[-1])})
    return pd.DataFrame(rows, columns=["scene", "variant", "order", "C", "n_runs", "resolution_min",
                                       "resolution_max", "error_at_finest"])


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
    tg["meets_target"] = [bool(e <= t) if at else None
                          for e, t, at in zip(tg["relative_error"], tg["target"], at_target)]
    tg = _ordered(tg, reference, by=("variant", "resolution"))
    out = tg.rename(columns={"resolution": "nx"})
    return out[["variant", "nx", "re", "decay_rate", "decay_rate_exact", "relative_error", "target",
                "meets_target"]]


def channel_profile_errors_table(details, targets, reference=None):
    """Couette / Poiseuille profile error at every snapshot time, for every run (from run_error's
    profile_errors), with the target check."""
    rows = []
    for d in details:
        if d.get("scene") not in ("couette", "poiseuille"):
            continue
        for t, err in d.get("profile_errors") or []:
            rows.append({"scene": d["scene"], "variant": d["variant"], "resolution": d["resolution"],
                         "time": float(t), "error": float(err), "target": float(targets["profile_rel"]),
                         "meets_target": bool(float(err) <= float(targets["profile_rel"]))})
    df = pd.DataFrame(rows, columns=["scene", "variant", "resolution", "time", "error", "target",
                                     "meets_target"])
    if df.empty:
        return df
    return _ordered(df, reference, by=("scene", "variant", "resolution", "time"))


def cavity_centreline_table(centreline, target):
    """SPH centreline velocities at the Ghia et al. (1982) points, beside the published values."""
    g = centreline[centreline["kind"] == "ghia"].copy()
    g["deviation"] = (g["sph"] - g["ghia"]).abs()
    g["target"] = float(target)
    g["meets_target"] = g["deviation"] <= float(target)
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
