"""Chapter-6 tables: Table 6.1 (effective viscosity and the power budget) from run summaries, thesis beside ours."""
from __future__ import annotations

import math

import pandas as pd

from analysis.forced_statistics import extrapolate_in_resolution, resolution_ratio
from analysis.literature import LITERATURE as L


def _pm(mean, std):
    if mean is None or (isinstance(mean, float) and math.isnan(mean)):
        return "–"
    return f"{mean:.4g} ± {std:.2g}" if std is not None and not math.isnan(std) else f"{mean:.4g}"


def thesis_row(attrs):
    """Which of Table 6.1's rows a run compares with: the cubic spline, the modified ('tuned', q0 = 0.5, Ch. 7)
    cubic, or the Wendland kernel with walls or periodic."""
    kernel = str(attrs.get("kernel", "wendland_c2"))
    if kernel == "cubic_spline":
        return "cubic"
    if kernel == "generalised_cubic" and abs(float(attrs.get("q0", 1.0)) - 0.5) < 1e-9:
        return "tuned"
    return "periodic" if bool(int(attrs.get("periodic", 0))) else "walls"


def _thesis(row):
    return {k: L[f"t61_{k}_{row}"].text for k in ("nu_ratio", "fv", "fFv", "w2", "fpv")}


def thesis_own_nu_eff(row):
    """The thesis' nu_eff from its own Table 6.1 columns, (<f_F.v> - <f.v>) / <omega^2> (6.4.5)."""
    return (L[f"t61_fFv_{row}"].value - L[f"t61_fv_{row}"].value) / L[f"t61_w2_{row}"].value


THESIS_ROW_NAMES = {"cubic": "Cubic Spline", "tuned": "Modified Cubic Spline", "walls": "Wendland (no-slip)",
                    "periodic": "Wendland (periodic)"}


def _finite(x):
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def uncertainty_verdict(ours, se, thesis, k=2.0):
    """'reproduced' only when ours lies within k standard errors (of our mean) of the thesis' value; the thesis
    gives no uncertainty of its means (its ± is the window's scatter), so the bound is ours alone."""
    if not (_finite(ours) and _finite(thesis)) or not thesis:
        return "–"
    d = float(ours) - float(thesis)
    if _finite(se) and se > 0 and abs(d) <= k * se:
        return f"reproduced (within {k:g} s.e. = {k * se:.2g})"
    apart = f", {abs(d) / se:.1f} s.e. apart" if _finite(se) and se > 0 else " (no s.e.)"
    return f"not reproduced: ours {ours / thesis:.2f} × the thesis'{apart}"


LADDER_WINDOW_TOLERANCE = 0.5  # time units: a rung compares with the main run only over the same window
# a rung whose estimator keeps less than this share of the forcing-scale enstrophy is left out of the ladder: the
# correction <omega^2>/T is exact only for enstrophy in the forcing shell, and below it the smaller scales, which the
# fit damps even more, dominate (measured: T = 0.035 at 48^2, 0.17 at 64^2, 0.46 at 96^2, 0.82 at 192^2)
LADDER_MIN_TRANSFER = 0.3


def ladder_rungs(rows, ladder, main):
    """(n, nu_eff corrected, s.e., name) of the resolution ladder's runs (names in ``ladder``) with the main run's
    window and an estimator transfer of at least LADDER_MIN_TRANSFER, by n."""
    a0 = main.attrs
    out = []
    for name, _, s, _ in rows:
        a = s.attrs
        if name not in ladder or "nu_eff_corrected" not in a:
            continue
        if float(a.get("omega2_transfer", 1.0)) < LADDER_MIN_TRANSFER:
            continue
        if max(abs(float(a["window_t0"]) - float(a0["window_t0"])),
               abs(float(a["window_t1"]) - float(a0["window_t1"]))) > LADDER_WINDOW_TOLERANCE:
            continue
        out.append((int(a["n_side"]), float(a["nu_eff_corrected"]), float(a.get("nu_eff_corrected_se", math.nan)),
                    name))
    return sorted(out)


def ladder_columns(rows, ladder, main, thesis_nu_eff):
    """The main row's ladder columns: the largest rung's corrected nu_eff/nu (± s.e.), the a + b/n extrapolation to
    the thesis' 300² and its verdict against the thesis' own columns."""
    rungs = ladder_rungs(rows, ladder, main)
    nu = float(main.attrs["nu"])
    if not rungs:
        return {}
    n, y, se, _ = rungs[-1]
    cols = {"ladder: largest n, nu_eff/nu corrected ± s.e.": f"{_pm(y / nu, se / nu)} ({n}², {len(rungs)} rungs "
                                                             f"with the window and T ≥ {LADDER_MIN_TRANSFER:g})"}
    if len(rungs) < 3:
        cols[LADDER_AT_300] = (f"– (needs 3 rungs with the window and T ≥ "
                                                                f"{LADDER_MIN_TRANSFER:g}; this profile has {len(rungs)}: "
                                                                f"the workstation profile runs 48²–192²)")
        cols[CAUSE_SPLIT] = cause_split(main.attrs, rungs[-1], thesis_nu_eff)
        return cols
    v, v_se = extrapolate_in_resolution([r[0] for r in rungs], [r[1] for r in rungs], [r[2] for r in rungs])
    cols[LADDER_AT_300] = f"{_pm(v / nu, v_se / nu)} ({len(rungs)} rungs)"
    cols[LADDER_VERDICT] = uncertainty_verdict(v, v_se, thesis_nu_eff)
    cols[CAUSE_SPLIT] = cause_split(main.attrs, rungs[-1], thesis_nu_eff, (v, v_se))
    return cols


def _ratio_se(a, a_se, b, b_se):
    """a/b and its standard error (relative errors in quadrature)."""
    r = a / b
    return r, abs(r) * math.hypot(a_se / a, b_se / b)


def cause_split(a, top, thesis_nu_eff, at300=None):
    """The main run's fitted nu_eff over the thesis' (from its columns) as a product of measured factors: the
    estimator (1/T, the fit's transfer on the run's own positions), resolution (the main run's corrected nu_eff
    over the ladder's largest rung's, ``top`` = (n, nu_eff corrected, s.e., name)) and the remainder (that rung
    over the thesis); with ``at300`` = (nu_eff, s.e.) of the ladder's fit, the remainder at the thesis' 300²."""
    fit, fit_se = float(a["nu_eff_mean"]), float(a.get("nu_eff_se", math.nan))
    T, T_se = float(a.get("omega2_transfer", math.nan)), float(a.get("omega2_transfer_std", 0.0))
    y, y_se = float(a.get("nu_eff_corrected", math.nan)), float(a.get("nu_eff_corrected_se", math.nan))
    if not all(_finite(x) and x > 0 for x in (fit, T, y, thesis_nu_eff)):
        return "–"
    n, y_top, y_top_se, _ = top
    res, res_se = _ratio_se(y, y_se, y_top, y_top_se)
    rem, rem_se = y_top / thesis_nu_eff, y_top_se / thesis_nu_eff
    text = (f"×{fit / thesis_nu_eff:.3g} ± {fit_se / thesis_nu_eff:.2g} = estimator ×{1 / T:.3g} ± "
            f"{T_se / T ** 2:.2g} · resolution {int(a['n_side'])}²→{n}² ×{res:.3g} ± {res_se:.2g} · remainder at "
            f"{n}² ×{rem:.3g} ± {rem_se:.2g}")
    if at300 is not None and _finite(at300[0]):
        text += f" (at 300² by a + b/n: ×{at300[0] / thesis_nu_eff:.3g} ± {at300[1] / thesis_nu_eff:.2g})"
    return text


CAUSE_SPLIT = "nu_eff over the thesis' columns: the causes, measured"


LADDER_AT_300 = "ladder: a + b/n at 300², nu_eff/nu corrected"
LADDER_VERDICT = "ladder verdict (vs the thesis' columns)"


def scaled_ladder_columns(rows, ladder, main, run, thesis_nu_eff):
    """A row off the main run's ladder at 300²: its own corrected nu_eff moved by the main ladder's ratio
    f(300)/f(n) at its n (an assumption named in the cell: its kernel or boundary converges as the main run's
    does), the errors in quadrature; '–' with the reason where the ladder or the row's transfer cannot carry it."""
    a = run.attrs
    nu, n = float(a["nu"]), int(a["n_side"])
    if float(a.get("omega2_transfer", 1.0)) < LADDER_MIN_TRANSFER:
        return {LADDER_AT_300: f"– (T = {float(a['omega2_transfer']):.2f} < {LADDER_MIN_TRANSFER:g} at {n}²)"}
    if main is None:
        return {}
    rungs = ladder_rungs(rows, ladder, main)
    ratio, ratio_se = resolution_ratio([r[0] for r in rungs], [r[1] for r in rungs], [r[2] for r in rungs], n)
    if not _finite(ratio):
        return {LADDER_AT_300: f"– (the main run's ladder has {len(rungs)} rungs with the window and "
                               f"T ≥ {LADDER_MIN_TRANSFER:g}; 3 needed)"}
    y, y_se = float(a["nu_eff_corrected"]), float(a.get("nu_eff_corrected_se", math.nan))
    v = y * ratio
    v_se = abs(v) * math.sqrt((y_se / y) ** 2 + (ratio_se / ratio) ** 2) if y else math.nan
    return {LADDER_AT_300: f"{_pm(v / nu, v_se / nu)} (this {n}² row × the main ladder's f(300)/f({n}) = "
                           f"{ratio:.3f} ± {ratio_se:.2g}: assumes it converges as the main run)",
            LADDER_VERDICT: uncertainty_verdict(v, v_se, thesis_nu_eff)}


def forced_table(rows, ladder=()):
    """``rows``: (name, role, summary, path) per run. One row per run: ours (mean ± std over the window) beside the
    thesis' Wendland row of the same boundary; nu_eff absolute too, because Table 6.1's cubic rows only add up
    with nu = 3e-4 (chapter inventory); the forcing's analytic power bound beside the measured mean power; the
    corrected nu_eff's verdict against the thesis' own columns (within 2 s.e. of block means); on the main row the
    resolution ladder (``ladder``: the names of its runs) at its largest n and extrapolated to 300², on every other row
    its value moved along the main ladder's line to 300² (``scaled_ladder_columns``)."""
    main = next((s for _, role, s, _ in rows if role == "main"), None)
    out = []
    for name, role, s, path in rows:
        a = s.attrs
        periodic = bool(int(a.get("periodic", 0)))
        row = thesis_row(a)
        th = _thesis(row)
        nu = float(a["nu"])
        thesis_ratio = L[f"t61_nu_ratio_{row}"].value
        out.append({
            "run": name, "role": role, "method": a.get("method", "?"), "kernel": a.get("kernel", "?"),
            "thesis row": THESIS_ROW_NAMES[row],
            "setting": f"{a.get('n_side', '?')}², {'periodic' if periodic else 'walls'}, t ≤ {float(a['t_end']):g}",
            "window": f"{float(a['window_t0']):g}–{float(a['window_t1']):g} ({int(a['window_snapshots'])} snapshots)",
            "nu_eff/nu": _pm(float(a["nu_eff_over_nu"]), float(a["nu_eff_over_nu_std"])),
            "thesis nu_eff/nu": th["nu_ratio"],
            "nu_eff/nu corrected": _pm(float(a.get("nu_eff_corrected_over_nu", float("nan"))),
                                       float(a.get("nu_eff_corrected_over_nu_std", float("nan")))),
            "estimator transfer T": _pm(float(a.get("omega2_transfer", float("nan"))),
                                        float(a.get("omega2_transfer_std", float("nan")))),
            "nu_eff": _pm(float(a["nu_eff_mean"]), float(a["nu_eff_std"])),
            "thesis nu_eff": f"{thesis_ratio * nu:.3g} (ν = {nu:g})",
            "thesis nu_eff (its columns)": f"{thesis_own_nu_eff(row):.3g} (= {thesis_own_nu_eff(row) / nu:.3g} ν)",
            "nu_eff corrected": _pm(float(a.get("nu_eff_corrected", float("nan"))),
                                    float(a.get("nu_eff_corrected_std", float("nan")))),
            "nu_eff/nu ± s.e. (block means)": _pm(float(a["nu_eff_over_nu"]),
                                                  float(a.get("nu_eff_over_nu_se", float("nan")))),
            "nu_eff/nu corrected ± s.e.": _pm(float(a.get("nu_eff_corrected_over_nu", float("nan"))),
                                              float(a.get("nu_eff_corrected_over_nu_se", float("nan")))),
            "verdict, corrected nu_eff vs the thesis' columns": uncertainty_verdict(
                float(a.get("nu_eff_corrected", float("nan"))), float(a.get("nu_eff_corrected_se", float("nan"))),
                thesis_own_nu_eff(row)),
            "viscous power / <omega^2> corrected, over nu": float(a.get("nu_viscous_corrected_over_nu",
                                                                         float("nan"))),
            "power / thesis power": float(a["fFv_mean"]) / L[f"t61_fFv_{row}"].value,
            "<f.v>": _pm(float(a["fv_mean"]), float(a["fv_std"])), "thesis <f.v>": th["fv"],
            "<f_F.v>": _pm(float(a["fFv_mean"]), float(a["fFv_std"])), "thesis <f_F.v>": th["fFv"],
            "<omega^2>": _pm(float(a["omega2_mean"]), float(a["omega2_std"])),
            "<omega^2> corrected": _pm(float(a.get("omega2_corrected_mean", float("nan"))),
                                       float(a.get("omega2_corrected_std", float("nan")))),
            "<omega^2> Parseval (periodic, k ≤ n/4)": _pm(float(a.get("omega2_parseval_mean", float("nan"))),
                                                          float(a.get("omega2_parseval_std", float("nan")))),
            "thesis <omega^2>": th["w2"],
            "<f_p.v>": _pm(float(a["fpv_mean"]), float(a["fpv_std"])), "thesis <f_p.v>": th["fpv"],
            "power bound <|F|^2> tau": float(a.get("forcing_power_bound", float("nan"))),
            "mean forcing power (whole run)": float(a.get("mean_forcing_power", float("nan"))),
            "r = <f.v>/<f_F.v>": float(a.get("cascade_r", float("nan"))),
            "residual / E_F": float(a.get("residual_over_forcing", float("nan"))),
            "shifting / E_F": float(a.get("shifting_over_forcing", float("nan"))),
            "density fix / E_F": float(a.get("smoothing_over_forcing", float("nan"))),
            "E(t_end)": float(a.get("kinetic_energy_end", float("nan"))),
            "path": path,
        } | (ladder_columns(rows, ladder, s, thesis_own_nu_eff(row)) if role == "main"
             else scaled_ladder_columns(rows, ladder, main, s, thesis_own_nu_eff(row))))
    return pd.DataFrame(out)
