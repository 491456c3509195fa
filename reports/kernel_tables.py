"""Chapter 7's table: one row per run the chapter shows (clumping, effective viscosity, cost per step), each
beside the thesis' value where it has one."""
from __future__ import annotations

import math

import pandas as pd

from analysis.clumping import clumping_prediction
from analysis.literature import LITERATURE as L

from .forced_tables import _pm, thesis_own_nu_eff, uncertainty_verdict


def thesis_clumping(a):
    """What the thesis says of this run's R_rho (Secs. 7.1-7.4), or '–'."""
    kernel, hdp = a["kernel"], float(a["h_over_dp"])
    if kernel == "cubic_spline":
        return f"peak at q {L['ch7_cubic_peak']} (Figs. 7.2, 7.9c)" if hdp <= 2.0 else "–"
    if kernel == "generalised_cubic":
        q0 = float(a["q0"])
        return f"peak at q0 = {q0:g} (Fig. 7.3)" + (", evenly spaced (Fig. 7.4)" if abs(q0 - 0.5) < 1e-9 else "")
    if kernel == "wendland_c2":
        return ("peaks at Δp and 2Δp, q = " + f"{1 / hdp:.2f}, {2 / hdp:.2f} (Fig. 7.6)" if abs(hdp - 1.95) < 1e-9
                else f"{L['ch7_hdp4']} (Fig. 7.9d)")
    return "– (beyond the thesis)"


THESIS_ROW_OF_RATIO = {"t61_nu_ratio_cubic": "cubic", "t61_nu_ratio_tuned": "tuned", "t61_nu_ratio_walls": "walls"}


def thesis_nu_eff_over_wendland(ratio_ref):
    """The thesis' absolute nu_eff of a Table 6.1 row (from its own columns, (<f_F.v> - <f.v>) / <omega^2>) over
    its Wendland row's: cubic 1.27, tuned 0.96 (the nu_eff/nu ratios 3.4 / 1.6 mix nu = 3e-4 and 5e-4)."""
    row = next(k for k, v in L.items() if v is ratio_ref)
    return thesis_own_nu_eff(THESIS_ROW_OF_RATIO[row]) / thesis_own_nu_eff("walls")


def thesis_nu_ratio(a):
    """Table 6.1's nu_eff/nu for the thesis' kernels at h/dp 1.95 with walls, or None."""
    if abs(float(a["h_over_dp"]) - 1.95) > 1e-9:
        return None
    kernel = a["kernel"]
    if kernel == "cubic_spline":
        return L["t61_nu_ratio_cubic"]
    if kernel == "generalised_cubic" and abs(float(a["q0"]) - 0.5) < 1e-9:
        return L["t61_nu_ratio_tuned"]
    if kernel == "wendland_c2":
        return L["t61_nu_ratio_walls"]
    return None


# shorter column names for the HTML table (the CSV keeps the long ones)
HEADERS = {"q0 (spline point)": "q0", "mean R_ρ, q < 0.25": "R_ρ, q < 0.25", "close pairs (nn < 0.5 Δp)": "nn < 0.5 Δp",
           "ν_eff ÷ Wendland C2": "ν_eff ÷ C2", "ν_eff ÷ Wendland C2 s.e.": "s.e.",
           "thesis ν_eff ÷ Wendland C2": "thesis ÷ C2", "verdict, ratio vs the thesis'": "verdict",
           "ns per particle-step": "ns / particle-step", "step cost ÷ Wendland C2": "step ÷ C2",
           "cost per unit time ÷ Wendland C2": "per unit time ÷ C2"}


def kernels_table(runs, cost):
    """``runs``: (name, label, clumping, summary, path); ``cost``: bench_kernels' JSON (dict). The Wendland C2
    run at h/dp 1.95 is the reference of the ratios, ours and the thesis'."""
    base = cost.get("baseline")
    ref = next((s for n, _, _, s, _ in runs if n == base), None)
    ref_nu = float(ref.attrs["nu_eff_mean"]) if ref is not None else math.nan
    ref_rel = float(ref.attrs.get("nu_eff_se", math.nan)) / ref_nu if ref is not None and ref_nu > 0 else math.nan
    out = []
    for name, label, c, s, path in runs:
        a, sa = c.attrs, s.attrs
        th = thesis_nu_ratio(a)
        cr = cost.get("runs", {}).get(name, {})
        nu = float(sa.get("nu_eff_over_nu", math.nan))
        ratio = float(sa.get("nu_eff_mean", math.nan)) / ref_nu if ref_nu > 0 else math.nan
        # the s.e. of the ratio: both runs' block errors (analysis.forced_statistics.block_nu_eff), relative, in
        # quadrature
        ratio_se = abs(ratio) * math.hypot(float(sa.get("nu_eff_se", math.nan)) / float(sa["nu_eff_mean"]), ref_rel) \
            if float(sa.get("nu_eff_mean", 0.0) or 0.0) else math.nan
        thesis_ratio = thesis_nu_eff_over_wendland(th) if th is not None else math.nan
        out.append({
            "run": name, "label": label,
            "q0 (spline point)": float(a["q0"]) if a["kernel"] == "generalised_cubic" else
            (1.0 if a["kernel"] == "cubic_spline" else math.nan),
            "Δp/h": float(a["dp_over_h"]),
            "R_ρ peak q": float(a["q_peak"]), "R_ρ peak q s.e. (window blocks)": float(a.get("q_peak_se", math.nan)),
            "R_ρ peak": float(a["R_peak"]),
            "R_ρ peak s.e. (Poisson)": float(a.get("R_peak_se", math.nan)), "mean R_ρ, q < 0.25": float(a["R_inner"]),
            "mean R_ρ, q < 0.25 s.e. (Poisson)": float(a.get("R_inner_se", math.nan)),
            "predicted q* (2D transform)": clumping_prediction(a)[0],
            "mechanism": clumping_prediction(a)[2],
            "close pairs (nn < 0.5 Δp)": float(a["nn_close_fraction"]),
            "thesis R_ρ": thesis_clumping(a),
            "ν_eff/ν": _pm(nu, float(sa.get("nu_eff_over_nu_std", math.nan))),
            "thesis ν_eff/ν": th.text if th is not None else "–",
            "ν_eff": _pm(float(sa.get("nu_eff_mean", math.nan)), float(sa.get("nu_eff_std", math.nan))),
            "thesis ν_eff": f"{th.value * float(sa['nu']):.3g} (ν = {float(sa['nu']):g})" if th is not None else "–",
            "ν_eff ÷ Wendland C2": ratio,
            "ν_eff ÷ Wendland C2 s.e.": ratio_se,
            "thesis ν_eff ÷ Wendland C2": thesis_ratio,
            "verdict, ratio vs the thesis'": (uncertainty_verdict(ratio, ratio_se, thesis_ratio)
                                              if name != base else "– (the reference)"),
            "ns per particle-step": float(cr.get("ns_per_particle_step", math.nan)),
            "step cost ÷ Wendland C2": float(cr.get("ratio", math.nan)),
            "cost per unit time ÷ Wendland C2": float(cr.get("time_ratio", math.nan)),
            "E(t_end)": float(sa.get("kinetic_energy_end", math.nan)),
            "residual / E_F": float(sa.get("residual_over_forcing", math.nan)),
            "path": path,
        })
    return pd.DataFrame(out)
