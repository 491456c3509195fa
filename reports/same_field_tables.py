"""Chapter 5 beyond the thesis: the same-field tables (SPH runs and coarser spectral runs against the spectral
reference from the same field; the observed order of the E/E(0) error in n)."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from analysis.same_field import observed_order


def _pct(x):
    return "–" if x is None or not np.isfinite(x) else f"{100 * x:+.1f} %"


def _option_keys(r):
    """The resolved keys of the run that tell the options apart (from its config)."""
    if r["option"] == "spectral":
        return "Legendre-Galerkin"
    parts = [str(r.get("cfg_kernel", "")), f"h/Δp {float(r.get('cfg_h_over_dp', math.nan)):g}",
             str(r.get("cfg_viscosity", ""))]
    if float(r.get("cfg_shifting", 0) or 0) > 0:
        parts.append(f"shifting {float(r['cfg_shifting']):g}")
    if str(r.get("cfg_mean_density", "free")) == "fixed":
        parts.append("mean ρ fixed")
    if float(r.get("cfg_anticlump", 0) or 0) > 0:
        parts.append(f"anti-clumping {float(r['cfg_anticlump']):g}")
    parts.append(f"wall order {int(r.get('cfg_wall_order', 1))}" if np.isfinite(float(r.get("cfg_wall_order", 1)))
                 else "")
    return ", ".join(p for p in parts if p)


def comparison_table(table, times):
    """One row per run: field, option, its keys, n, the E/E(0) error at each time, the <k^2> errors at t = 1 (the
    thesis' Z/E and the resolved Z/E_filtered), the noise fraction there, max density error, ledger, cost."""
    rows = []
    for _, r in table.iterrows():
        row = {"field": r["field"], "option": r["option"], "keys": _option_keys(r), "n": int(r["n"])}
        for t in times:
            row[f"E/E0 error t = {t:g}"] = _pct(r.get(f"err_E_t{t:g}", math.nan))
        for t in [t for t in times if t <= 1][-1:]:
            row[f"Z/E error t = {t:g}"] = _pct(r.get(f"err_k2_t{t:g}", math.nan))
            row[f"Z/E_filtered error t = {t:g}"] = _pct(r.get(f"err_k2res_t{t:g}", math.nan))
            noise = r.get(f"noise_t{t:g}", math.nan)
            row[f"noise fraction t = {t:g}"] = "–" if not np.isfinite(noise) else f"{noise:.3f}"
        dens = r.get("max_density_error", math.nan)
        row["max |ρ/ρ0 − 1|"] = "–" if not np.isfinite(dens) else f"{100 * dens:.2f} %"
        led = r.get("max_energy_residual_rel", math.nan)
        row["ledger |residual|/E(0)"] = "–" if not np.isfinite(led) else f"{led:.1e}"
        for key, head in (("shifting_rel", "shifting/E(0)"), ("density_fix_rel", "density fix/E(0)")):
            v = float(r.get(key, math.nan))
            row[head] = "–" if not np.isfinite(v) else f"{100 * v:+.2f} %"
        st = r.get("step_time_ms", math.nan)
        row["ms per step (1 thread)"] = "–" if not np.isfinite(st) else f"{st:.1f}"
        row["CPU s"] = f"{float(r.get('cost_cpu_s', math.nan)):.0f}"
        row["t_end"] = f"{float(r.get('t_end', math.nan)):g}" if np.isfinite(float(r.get("t_end", math.nan))) else "–"
        rows.append(row)
    return pd.DataFrame(rows)


def orders_table(table, times):
    """Observed order p of |E/E(0) error| ~ C n^-p per (field, option) with >= 2 resolutions, at each time."""
    rows = []
    sph = table[table["option"] != "spectral"]
    for (field, option), sub in sph.groupby(["field", "option"], sort=False):
        if sub["n"].nunique() < 2:
            continue
        row = {"field": field, "option": option, "n": ", ".join(str(int(n)) for n in sorted(sub["n"].unique()))}
        for t in times:
            col = f"err_E_t{t:g}"
            vals = sub[col].to_numpy(float) if col in sub else np.full(len(sub), math.nan)
            ok = np.isfinite(vals)
            p, _ = observed_order(sub["n"].to_numpy(float)[ok], vals[ok]) if ok.sum() >= 2 else (math.nan, math.nan)
            row[f"p at t = {t:g}"] = "–" if not np.isfinite(p) else f"{p:.2f}"
        rows.append(row)
    return pd.DataFrame(rows)
