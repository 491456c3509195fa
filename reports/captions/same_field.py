"""Captions of the same-field comparison (chapter 5 beyond the thesis): our numbers from the comparison table
(analysis.same_field, one row per run), the thesis' statements from analysis.literature."""
from __future__ import annotations

import math

import numpy as np

from analysis.literature import LITERATURE as L


def _pct(x):
    return "–" if x is None or not np.isfinite(float(x)) else f"{100 * float(x):+.1f} %"


def _row(table, field, option, n=None):
    sub = table[(table["field"] == field) & (table["option"] == option)].sort_values("n")
    if n is not None:
        sub = sub[sub["n"] == n]
    return None if sub.empty else sub.iloc[-1]


def ref_time(times):
    """The time the verdicts use: t = 1 (the issue's target) when reported, else the latest time before it."""
    times = [float(t) for t in times]
    return 1.0 if 1.0 in times else max([t for t in times if t <= 1.0] or times[:1])


def _errors(r, times):
    return " / ".join(_pct(r.get(f"err_E_t{t:g}", math.nan)) for t in times)


def _reference(table, field):
    sub = table[table["field"] == field]
    modes = int(sub["spectral_modes"].iloc[0])
    checks = sub[sub["option"] == "spectral"]
    text = f"the spectral reference (Legendre–Galerkin, N = {modes} modes per direction, solver/spectral.py)"
    if not checks.empty:
        c = checks.iloc[0]
        last = [k for k in c.index if k.startswith("err_E_t") and np.isfinite(float(c[k]))]
        if last:
            text += (f"; its own N = {int(c['n'])} run differs from it by {_pct(c[last[-1]])} at "
                     f"t = {last[-1][len('err_E_t'):]}")
    return text


def energy_caption(table, times, highlight, re=1500.0):
    fields = list(dict.fromkeys(table["field"]))
    parts = []
    for field in fields:
        best, thesis = _row(table, field, highlight), _row(table, field, "thesis")
        s = f"Field '{field}': against {_reference(table, field)}"
        if best is not None:
            s += (f", the {highlight} preset at n = {int(best['n'])} is off by {_errors(best, times)} at "
                  f"t = {' / '.join(f'{t:g}' for t in times)}")
        if thesis is not None:
            s += f"; the thesis' method at n = {int(thesis['n'])} by {_errors(thesis, times)}"
        parts.append(s + ".")
    main = fields[0]
    best = _row(table, main, highlight, 120) if (table["n"] == 120).any() else _row(table, main, highlight)
    verdict = ""
    if best is not None:
        e1 = float(best.get("err_E_t1", math.nan))
        e2 = float(best.get("err_E_t2", math.nan))
        if np.isfinite(e1):
            verdict = (f" Target: within 10 % of the spectral curve at t = 1 with n = {int(best['n'])}: "
                       + ("met" if abs(e1) <= 0.10 else "not met") + f" ({_pct(e1)})")
            if np.isfinite(e2):
                verdict += ("; goal within 5 % to t = 2: " + ("met" if abs(e2) <= 0.05 else "not met")
                            + f" ({_pct(e2)}).")
            else:
                verdict += "."
    return (f"Kinetic energy E(t)/E(0) of SPH runs and of the spectral solver started from the same velocity field "
            f"(the field file interpolated bicubically to the particles and projected onto the spectral basis; "
            f"Re = {float(re):g}). Top: E/E(0); bottom: SPH / spectral − 1 (dotted: ±10 %). Blue: the {highlight} "
            f"preset at each n; red dashed: the thesis' method. " + " ".join(parts) + verdict +
            f" The thesis compared with Clercx et al.'s ensemble only statistically; it concludes that "
            f"{L['ch5_excess_dissipation']} (Sec. 5.3) and that there is {L['ch5_converged']} (Sec. 5.7) — here the "
            "excess dissipation is measured directly, run against run, instead of ensemble against ensemble.")


def k2_caption(table, times, highlight):
    field = table["field"].iloc[0]
    out = []
    for option in (highlight, "thesis"):
        r = _row(table, field, option)
        if r is None:
            continue
        t = [t for t in times if t <= 1][-1]
        out.append(f"{option} at n = {int(r['n'])}, t = {t:g}: Z/E {_pct(r.get(f'err_k2_t{t:g}'))}, "
                   f"Z/E_filtered {_pct(r.get(f'err_k2res_t{t:g}'))} against the spectral Z/E, noise fraction "
                   f"1 − E_filtered/E = {float(r.get(f'noise_t{t:g}', math.nan)):.3f}")
    return ("Mean squared wavenumber ⟨k²⟩ = Z/E (5.6.2) in integer wavenumbers. Line: the spectral solver's exact "
            "Z/E; filled markers: the thesis' SPH measure, enstrophy from the least-squares vorticity (5.3.1) over the "
            "raw kinetic energy; open markers: the same enstrophy over the energy of the velocity filtered at the "
            "same 2h scale (Z/E_filtered). The least-squares fit filters the vorticity at the kernel scale while E "
            "keeps the energy of the sub-kernel particle noise, so Z/E reads low and can stall or even rise "
            "(the growth of ⟨k²⟩ seen at 56² is this artefact); Z/E_filtered compares like with like. Both SPH "
            "measures read low already at t = 0, before any noise: the 2h fit also smooths the field's own small "
            "scales and its gradients at the walls, whose particles carry no velocity. Bottom: the "
            "energy fraction the filter removes. " + "; ".join(out) + ".")


def angular_momentum_caption(table, highlight):
    field = table["field"].iloc[0]
    bits = []
    for option in (highlight, "thesis"):
        r = _row(table, field, option)
        if r is not None:
            bits.append(f"{option} at n = {int(r['n'])}: max |L̃_SPH − L̃_spectral| = "
                        f"{float(r['max_dL_tilde']):.3f} to t = {float(r['t_common']):g}")
    return ("Normalised angular momentum L̃ = L/√(2EI), I = 8ρ/3 (rigid rotation; Section 5.4) of the same runs "
            "beside the spectral solver's. The thesis reads spin-up from L̃ statistically over 12 seeds; from one "
            "field both solvers must give one curve. " + "; ".join(bits) + ".")


def errors_caption(table, orders, times, highlight):
    field = table["field"].iloc[0]
    sub = orders[(orders["field"] == field)] if orders is not None and not orders.empty else None
    order_text = ""
    if sub is not None and not sub.empty:
        order_text = " Observed order p of |error| ~ n^−p: " + "; ".join(
            f"{r['option']} (n = {r['n']}): " + ", ".join(f"{r[c]} at {c[len('p at '):]}" for c in r.index
                                                             if c.startswith("p at "))
            for _, r in sub.iterrows()) + "."
    var = table[(table["field"] == field) & (table["option"] != "spectral")]
    n_var = int(var.groupby("n")["option"].nunique().idxmax())
    at = var[var["n"] == n_var]
    t_ref = ref_time(times)
    col = f"err_E_t{t_ref:g}"
    best = at.loc[at[col].abs().idxmin()] if col in at and at[col].notna().any() else None
    best_text = (f" At n = {n_var} the option closest to the spectral curve at t = {t_ref:g} is '{best['option']}' "
                 f"({_pct(best[col])}, {float(best['step_time_ms']):.1f} ms per step)" if best is not None else "")
    plain = at[at["option"] == "previous"]
    if best is not None and not plain.empty:
        p0 = plain.iloc[0]
        best_text += (f"; the sphmix preset before this study ('previous': cubic spline, no shifting) "
                      f"{_pct(p0[col])} at {float(p0['step_time_ms']):.1f} ms per step")
    return ("Left: |E/E(0) error| against the particles per side n for the highlighted option and the thesis' "
            f"method at each time (dotted: 10 %). Right: every named option at n = {n_var}, its error up to t = 2 "
            "against its cost per step (one thread; each option's keys are in the table below)." + order_text
            + best_text + f". The thesis found that {L['ch7_wendland_dissipation']} (forced turbulence, Ch. 7).")


def vorticity_caption(table, highlight):
    return ("Vorticity from the same initial field: the spectral solver on its grid (top), then SPH (least-squares "
            f"vorticity, 5.3.1) with the {highlight} preset and with the thesis' method at the largest n of each; "
            "one colour range per column, ± the 98th percentile of the spectral |ω| at that time (the thesis' Fig. "
            "5.2 clips at ±5, which this field exceeds until t ≈ 4). The thesis saw boundary filaments lifted and "
            f"then erased: {L['ch5_excess_dissipation']}.")


def table_caption(times, highlight):
    return ("Every same-field run against the spectral reference of its field: the option's keys, the E/E(0) error "
            f"at t = {', '.join(f'{t:g}' for t in times)}, the ⟨k²⟩ errors (thesis measure and resolved), the "
            "noise fraction, the largest density error, the energy ledger's residual (every run closes it; it tests "
            "the pressure–continuity pair's time discretisation only), the energy shifting changed and a density fix "
            "removed by t_end over E(0) (non-physical sources +, sinks −: part of each E/E(0) error), ms per step on "
            "one thread and the run's CPU seconds: error against run time. Rows 'spectral' are the coarser spectral "
            "runs against the reference (its own convergence in N).")


def orders_caption():
    return ("Observed convergence order p of the E/E(0) error, |error| = C n^−p fitted over the resolutions of each "
            "option (least squares in log–log). The thesis' Fig. 5.7 shows the runs converging only by 300²; a "
            "small or negative p means the error is not yet in its asymptotic range or changes sign.")
