"""Chapter 7 captions (kernels and particle clumping): the thesis' statements beside our numbers, computed from
the R_rho summaries (analysis.clumping.kernel_clumping_summary), the forced-run summaries and the kernels
themselves. ``run``: (name, label, clumping, summary)."""
from __future__ import annotations

import math

import numpy as np

from analysis import kernel_transforms as kt
from analysis.clumping import PEAK_BLOCKS, PREDICTION_TOLERANCE, clumping_prediction
from analysis.literature import LITERATURE as L

from ..kernel_tables import thesis_nu_eff_over_wendland
from .common import isfinite

FIG_7_9_THESIS = (f"thesis (Fig. 7.9c): {L['ch7_hdp13']}", f"thesis (Fig. 7.9d): {L['ch7_hdp4']}")
TENSILE_THESIS = ("cubic spline with the Wendland's q_m h/Δp (Sec. 7.4)",
                  "Wendland C2; thesis: equal criterion, yet only the cubic clumps")


def WENDLAND_LINES(attrs):
    """The thesis' peaks of the Wendland run's R_rho (Fig. 7.6b): at r = dp and 2 dp."""
    q = float(attrs["dp_over_h"])
    return [(q, "thesis peak: r = Δp"), (2 * q, "thesis peak: r = 2Δp")]


def _f(v, fmt=".3g"):
    return format(float(v), fmt) if v is not None and isfinite(float(v)) else "–"


def _c(run):
    return run[2].attrs


def _setting(run):
    a = _c(run)
    ac = f", anti-clumping ε = {float(a['anticlump']):g}" if float(a.get("anticlump", 0.0)) > 0 else ", no anti-clumping"
    q0 = f", q0 = {float(a['q0']):g}" if a.get("kernel") == "generalised_cubic" else ""
    return (f"{run[1]} ({a.get('kernel')}{q0}, h/Δp = {float(a['h_over_dp']):g}{ac}, {int(a['n_side'])}², "
            f"{a.get('method')} preset; R_ρ from {int(a['pairs_used']):,} pairs of {int(a['frames'])} snapshots "
            f"t = {float(a['from_time']):g}–{float(a['last_time']):g}, both particles within |x|, |y| ≤ "
            f"{float(a['region']):g})")


def _peak_q(a):
    """The R_rho peak position with its standard error from the window's blocks where there is one."""
    se = float(a.get("q_peak_se", float("nan")))
    return _f(a["q_peak"], ".2f") + (f" ± {se:.2f}" if isfinite(se) else "")


def _peak(run):
    a = _c(run)
    return f"peak of R_ρ at q = {_peak_q(a)} (R_ρ = {_f(a['R_peak'], '.2f')})"


def _minimum_between(run, lo, hi):
    """The q of the smallest R_rho strictly inside (lo, hi), or NaN when R_rho has no interior minimum there."""
    c = run[2]
    q, R = np.asarray(c["q"].values, float), np.asarray(c["R_rho"].values, float)
    idx = np.flatnonzero((q >= lo) & (q <= hi))
    if idx.size < 3:
        return np.nan
    i = int(idx[np.argmin(R[idx])])
    return float(q[i]) if idx[0] < i < idx[-1] else np.nan


def reduction(runs):
    """What this profile reduced against the thesis' 300² runs."""
    n = sorted({int(_c(r)["n_side"]) for r in runs})
    return (f"Chapter 7 runs on the forced box of chapter 6 (A = {L['ch6_A']}, τ = {L['ch6_tau']}, ν = "
            f"{L['ch6_nu']}, c = 20) at {', '.join(f'{k}²' for k in n)} (thesis {L['ch6_n']}); "
            f"{L['ch7_pairs']} pairs per R_ρ as Fig. 7.2. The chapter's own runs have no anti-clumping, as the thesis "
            f"says of its chapter-7 runs (Sec. 7.2); the chapter-6 cubic-spline run (thesis preset, anti-clumping "
            f"ε = 0.01) is shown beside it.")


def headline(runs):
    """The chapter's finding, from the kernels' exact 2D transforms and the measured R_rho peaks, per resolution:
    how many runs with a spline point (the generalised cubic and the cubic spline) or none (Wendland) clump where
    Ŵ first turns negative (q*) and how many at q0 (the thesis' Fig. 7.3). A resolution at which the peaks move
    to q0 would make the thesis' reading a regime of the flow; peaks that stay at q* make it the kernel's."""
    by_n = {}
    for r in runs:
        a = _c(r)
        if a.get("kernel") not in ("generalised_cubic", "cubic_spline", "wendland_c2") or abs(
                float(a.get("h_over_dp", 1.95)) - 1.95) > 1e-9:
            continue
        qs, qp, verdict = clumping_prediction(a)
        spline = a.get("kernel") != "wendland_c2"
        row = by_n.setdefault(int(a["n_side"]), [0, 0, 0, 0])  # predicted, runs, at q0, runs with a spline point
        row[0] += verdict == "predicted"
        row[1] += 1
        if spline:
            row[2] += isfinite(qp) and abs(qp - _q0_of(a)) <= PREDICTION_TOLERANCE
            row[3] += 1
    if not by_n:
        return ""
    pieces = [f"at {n}² (forcing wavelength {n / 8:g} Δp) {p} of {k} runs clump where the exact 2D transform "
              f"predicts (q* = 1/k̄ at Ŵ's first negative k̄, or not at all for a positive Ŵ) and {q} of {m} with a "
              f"spline point peak at q0" for n, (p, k, q, m) in sorted(by_n.items())]
    return ("Headline: the thesis' mechanism, clumping at the longest wavelength where the kernel's Fourier "
            "transform is negative, holds with the exact transform and fails with the printed (7.5.2), so Fig. "
            "7.3's peaks at q0 are not what the mechanism gives. Measured: " + "; ".join(pieces) + ".")


def fig7_1(run):
    a = _c(run)
    return (f"Particles of {_setting(run)} at t = {float(a['last_time']):g}, the central 0.5 × 0.5 (cf. Fig. 7.1; "
            f"the red bar is h). Thesis: clumps of two or more particles separated by voids. Ours: "
            f"{100 * float(a['nn_close_fraction']):.1f} % of the particles have their nearest neighbour closer than "
            f"0.5 Δp (a lattice has none), the closest pair {float(a['nn_min_nn_dp']):.2f} Δp apart.")


def fig7_2(run):
    a = _c(run)
    qmin = _minimum_between(run, 0.25, max(float(a["q_peak"]), 0.3))
    ok = abs(float(a["q_peak"]) - L["ch7_cubic_peak"].value) <= 0.15
    return (f"(a) Histogram of the pair separations and (b) R_ρ (7.1.1) of {_setting(run)} (cf. Fig. 7.2). Thesis: "
            f"peak at q {L['ch7_cubic_peak']}, minimum at q {L['ch7_cubic_min']} (about Δp/h). Ours: {_peak(run)}, "
            + (f"minimum at q = {qmin:.2f}" if isfinite(qmin) else "no minimum between q = 0.25 and the peak (R_ρ rises "
                "to it)") + f", Δp/h = {float(a['dp_over_h']):.2f}: the thesis' clumping at q ≈ 1 is "
            f"{'reproduced' if ok else 'not reproduced'}.")


def _q0_of(a):
    return float(a["q0"]) if a.get("kernel") == "generalised_cubic" else 1.0


def fig7_3(runs):
    parts, at_q0, pred = [], 0, 0
    for r in runs:
        a = _c(r)
        q0 = _q0_of(a)
        qs, qp, verdict = clumping_prediction(a)
        pred += verdict == "predicted"
        at_q0 += isfinite(qp) and abs(qp - q0) <= PREDICTION_TOLERANCE
        want = f"q* = {qs:.2f}" if isfinite(qs) else "no clumping (Ŵ > 0)"
        parts.append(f"q0 = {q0:g}: peak at q = {_peak_q(a)} (R_ρ = {_f(a['R_peak'], '.2f')}), "
                     f"predicted {want}: {verdict}")
    n = len(runs)
    return (f"R_ρ of the generalised cubic (7.2.2) at several spline points q0 (cf. Fig. 7.3; dashed: q0; ▼: the "
            f"largest R_ρ at q ≥ 0.15). Thesis: {L['ch7_q0_peak']}, widening with q0, and q0 = Δp/h removes the "
            f"clumping. The thesis' own mechanism, taken with the exact 2D (Hankel) transform of each kernel instead "
            f"of (7.5.2): the longest wavelength at which Ŵ < 0 sets the pair separation, q* = 1/k̄ at Ŵ's first "
            f"negative k̄ (analysis.kernel_transforms.clumping_length), and a kernel whose Ŵ stays positive does not "
            f"clump. Ours ({int(_c(runs[0])['n_side'])}², Δp/h = {float(_c(runs[0])['dp_over_h']):.2f}): "
            + "; ".join(parts) + f" (± the standard error of the peak over up to {PEAK_BLOCKS} consecutive blocks of "
            f"the window's snapshots). The mechanism predicts {pred} of {n} (peak within {PREDICTION_TOLERANCE:g} h "
            f"of q*, or, where none is predicted, no peak above 1.2 or the peak at Δp/h: regular); the thesis' observation, a peak at q0, holds for "
            f"{at_q0} of {n}: what fails is Fig. 7.3's reading, which follows from the printed (7.5.2), not the "
            f"mechanism.")


def attractive_core(q0):
    """The q below which the generalised cubic's dW/dq > 0 (0 when it is monotone): two particles closer than
    this are pulled together by a positive pressure through (7.4.1)."""
    q = np.linspace(1e-4, 1.0, 4001)
    d = kt.profile_derivative("generalised_cubic", q, q0)
    pos = np.flatnonzero(d > 0)
    return float(q[pos[-1]]) if pos.size and pos[0] == 0 else 0.0


def _evenness(a):
    r = float(a["R_inner"])
    return ("evenly spaced" if r < 0.25 else
            f"not evenly spaced: pairs closer than 0.25 h are {r:.2g} times as common as in a uniform random set")


def fig7_4(run):
    a = _c(run)
    q0 = float(a["q0"]) if a.get("kernel") == "generalised_cubic" else 1.0
    core = attractive_core(q0) if q0 < 1 else 0.0
    why = (f" With q0 = {q0:g} the kernel rises from q = 0 to its maximum (dW/dq(0) = 12/q0 − 12 > 0), so dW/dq > 0 "
           f"for q < {core:.2f}: through (7.4.1) a positive pressure pulls particles closer than {core:.2f} h "
           f"together, the pairing that R_ρ shows at small q." if core > 0 and float(a["R_inner"]) >= 0.25 else "")
    return (f"Particles of {_setting(run)} (cf. Fig. 7.4). Thesis: with {L['ch7_tuned_q0']} the particles are evenly "
            f"spaced. Ours: {100 * float(a['nn_close_fraction']):.1f} % with a neighbour closer than 0.5 Δp, "
            f"{_peak(run)}, mean R_ρ at q < 0.25 {float(a['R_inner']):.2f}: {_evenness(a)}." + why)


def fig7_5():
    return ("The kernels against q = r/h, 2D-normalised (h² W) (cf. Fig. 7.5, which the thesis calls one-dimensional: "
            "the radial profiles). (a) The thesis' four; (b) the Wendland family C2, C4, C6 (support 2h, Sec. 7.3 "
            "suggests them) and the quintic spline (support 3h). Thesis: the Wendland kernel lies between the cubic "
            "and the tuned cubic, slightly more concentrated at q = 0 than the cubic. The tuned cubic (q0 = 0.5) "
            "is not monotone: its maximum is at q ≈ 0.18, not at 0.")


def fig7_8():
    names = [n for n in ("cubic_spline", "wendland_c2", "gaussian", "tuned_cubic", "wendland_c4", "wendland_c6",
                         "quintic_spline") if n in kt.KERNELS]
    qm = "; ".join(f"{n} {kt.derivative_minimum(n):.3f}" for n in names)
    return (f"dW/dq of the kernels (cf. Fig. 7.8); dots: the minima q_m (W'' = 0, where Swegle's tensile criterion "
            f"changes sign). Thesis: q_m = {L['ch7_qm_cubic']} (cubic) and {L['ch7_qm_wendland']} (Wendland). Ours: "
            f"{qm}.")


def _first_negative(name, kbar):
    w = kt.transform_2d(name, 2 * np.pi * kbar)
    neg = np.flatnonzero(w < 0)
    return (float(kbar[neg[0]]) if neg.size else None), float(np.min(w))


def fig7_10():
    kbar = np.linspace(0.02, 4.0, 200)
    parts = []
    for n in ("cubic_spline", "tuned_cubic", "gaussian", "wendland_c2", "wendland_c4", "wendland_c6",
              "quintic_spline"):
        if n not in kt.KERNELS:
            continue
        first, lo = _first_negative(n, kbar)
        parts.append(f"{n}: " + (f"first negative at k̄ = {first:.2f} (min {lo:.2g})" if first is not None
                                 else f"positive to k̄ = 4 (min {lo:.2g})"))
    one = kt.transform_1d("cubic_spline", 2 * np.pi * np.array([1.0, 2.0, 3.0]))
    return (f"Normalised Fourier transforms against k̄ (k̄ = 1 at λ = h), |Ŵ| clipped below 10⁻³ as the thesis; "
            f"dashed where Ŵ < 0 (cf. Fig. 7.10). Thesis: the cubic has zeros at {L['ch7_ft_zeros_cubic']}, the tuned "
            f"cubic at {L['ch7_ft_zeros_tuned']}, {L['ch7_ft_positive']}. In 1D (a) we find the same (the cubic's "
            f"96 sin⁴(k/2)/k⁴ at k̄ = 1, 2, 3: {', '.join(f'{v:.1e}' for v in one)}). The 2D (Hankel) transform of the "
            f"kernels the solver uses (b, c) is not the 1D one: " + "; ".join(parts) + ".")


def fig7_11(runs=()):
    q0s = np.linspace(0.05, 1.95, 81)
    kbar = np.linspace(0.02, 4.0, 161)
    Q, K = np.meshgrid(q0s, 2 * np.pi * kbar, indexing="ij")
    exact = np.array([kt.generalised_cubic_transform_1d(2 * np.pi * kbar, q) >= 0 for q in q0s])
    printed = kt.printed_condition(K, Q)
    # the printed condition marks where W^ <= 0: it agrees with the transform where it holds exactly there
    agree = float(np.mean(printed == ~exact))
    return (f"Black: where the generalised cubic's transform is negative, over (k̄, q0) (top) and (λ̄ = λ/h, q0) "
            f"(bottom; dashed orange λ̄ = q0, red q0 = 1, blue q0 = 0.5) (cf. Fig. 7.11). Left: (7.5.2) as printed "
            f"(black where it says Ŵ_g ≤ 0); middle: the exact 1D transform; right: the 2D (Hankel) transform. "
            f"Thesis: {L['ch7_sign_band']}, bands widening with q0. The printed condition has q0² where the "
            f"transform gives q0³ and drops the term q0²(q0 − 1)k²/2 from the cusp of (7.2.2) at q = 0, and its "
            f"inequality is reversed: it agrees with the exact 1D sign on {100 * agree:.0f} % of the (k̄, q0) grid. "
            f"The exact 1D map has zeros only at q0 = 1 and negative regions that grow with |q0 − 1|; in 2D the "
            f"negative regions are bands, not zeros. " + _prediction_text(runs))


def _prediction_text(runs):
    """The exact 2D transform's predicted clumping lengths q* (clumping_length) at the thesis' spline points, and
    beside them the measured R_rho peaks of the q0 sweep (Fig. 7.3) where it ran."""
    measured = {round(_q0_of(_c(r)), 3): _c(r) for r in runs}
    parts = []
    for q0 in (0.5, 0.75, 1.0, 1.5):
        qs = kt.clumping_length("tuned_cubic", q0)
        txt = f"q0 = {q0:g}: " + (f"q* = {qs:.2f}" if isfinite(qs) else "none (Ŵ > 0)")
        if q0 in measured:
            txt += f", measured peak {_peak_q(measured[q0])}"
        parts.append(txt)
    return ("The thesis' mechanism with the 2D transform (the longest wavelength where Ŵ < 0 sets the pair "
            "separation q* = 1/k̄): " + "; ".join(parts) + " (Fig. 7.3's caption gives each run's verdict).")


def fig7_6(run):
    a = _c(run)
    q = np.asarray(run[2]["q"].values, float)
    R = np.asarray(run[2]["R_rho"].values, float)
    dq = float(a["dp_over_h"])
    at = [float(np.interp(x, q, R)) for x in (dq, 2 * dq)]
    return (f"(a) Particles and (b) R_ρ of {_setting(run)} (cf. Fig. 7.6). Thesis: evenly spaced, "
            f"{L['ch7_wendland_peaks']} (q = {dq:.2f} and {2 * dq:.2f} here). Ours: {_peak(run)}; R_ρ = "
            f"{at[0]:.2f} at Δp and {at[1]:.2f} at 2Δp; {100 * float(a['nn_close_fraction']):.1f} % of the "
            f"particles with a neighbour closer than 0.5 Δp.")


def fig7_7(runs):
    parts = []
    for r in runs:
        s = r[3].attrs
        parts.append(f"{r[1]}: E(t_end) = {_f(s.get('kinetic_energy_end'))}, ν_eff/ν = {_f(s.get('nu_eff_over_nu'))}")
    e_end = [float(r[3].attrs.get("kinetic_energy_end", np.nan)) for r in runs]
    best = runs[int(np.nanargmax(e_end))][1] if np.any(np.isfinite(e_end)) else "–"
    return (f"(a) Kinetic energy and (b) spectra at the common end time of the chapter's three kernels (cf. Fig. 7.7). "
            f"Thesis: {L['ch7_cascade']}; {L['ch7_cubic_halts']}; spectra leave k⁻³ at k̃ {L['ch7_dev_wendland']} "
            f"(Wendland) and {L['ch7_dev_cubic']} (cubics). Ours: " + "; ".join(parts)
            + f". The largest energy at the end: {best}"
            + (" — the Wendland kernel, as the thesis found." if best.startswith("Wendland") else
               " — not the Wendland kernel, unlike the thesis."))


def fig7_9(runs):
    (c13, w4) = runs[:2]
    return (f"Left: {_setting(c13)}; right: {_setting(w4)} (cf. Fig. 7.9; the thesis' panel (b) says h/Δp = 4.5, its "
            f"(d) 4.0, a typo). Thesis: the cubic at Δp/h = 0.76 (above its q_m = {L['ch7_qm_cubic']}) still clumps "
            f"with the maximum at q = 1; the Wendland at Δp/h = 0.25 (below q_m = {L['ch7_qm_wendland']}) does not. "
            f"Ours: cubic {_peak(c13)}, {100 * float(_c(c13)['nn_close_fraction']):.1f} % with a neighbour closer than "
            f"0.5 Δp; Wendland {_peak(w4)}, {100 * float(_c(w4)['nn_close_fraction']):.1f} %.")


def difference_verdict(a, a_se, b, b_se, k=2.0):
    """'b lower/higher than a by d ± e' only outside k combined Poisson errors, else 'no difference outside ...'."""
    e = math.hypot(a_se, b_se) if isfinite(a_se) and isfinite(b_se) else math.nan
    d = b - a
    if isfinite(e) and abs(d) <= k * e:
        return f"no difference outside the sampling noise (Δ = {d:+.3f}, {k:g}σ = {k * e:.3f})"
    word = "lower" if d < 0 else "higher"
    return f"{word} by {abs(d):.3f} ± {e:.3f}" + (f" ({abs(d) / e:.1f}σ)" if isfinite(e) and e > 0 else "")


def anticlump(runs):
    off, on = runs[:2]
    co, cn = _c(off), _c(on)
    ra, rb = float(co["R_inner"]), float(cn["R_inner"])
    inner = difference_verdict(ra, float(co.get("R_inner_se", math.nan)), rb, float(cn.get("R_inner_se", math.nan)))
    peak = difference_verdict(float(co["R_peak"]), float(co.get("R_peak_se", math.nan)), float(cn["R_peak"]),
                              float(cn.get("R_peak_se", math.nan)))
    return (f"R_ρ without ({_setting(off)}) and with ({_setting(on)}) the anti-clumping term (2.10.2) (Sec. 7.2; the "
            f"thesis has no figure). Thesis: {L['ch7_anticlump']}. Ours: mean R_ρ at q < 0.25 {ra:.3f} without, "
            f"{rb:.3f} with: {inner}; {_peak(off)} without, {_peak(on)} with, the peak height {peak} (errors: "
            f"Poisson, R/√count of the sampled pairs).")


def tensile(runs):
    c, w = runs[:2]

    def qm_ratio(r):
        a = _c(r)
        name = "tuned_cubic" if a["kernel"] == "generalised_cubic" and abs(float(a["q0"]) - 0.5) < 1e-9 else a["kernel"]
        qm = kt.derivative_minimum(name, float(a["q0"]) if a["kernel"] == "generalised_cubic" else None) \
            if name in kt.KERNELS or a["kernel"] == "generalised_cubic" else np.nan
        return qm * float(a["h_over_dp"])

    return (f"The tensile-instability control of Sec. 7.4 (the thesis argues it without a figure): {_setting(c)} "
            f"and {_setting(w)}, with q_m h/Δp = {qm_ratio(c):.3f} and {qm_ratio(w):.3f}, so that Swegle's criterion "
            f"Σ W'' T is alike. Thesis: {L['ch7_tensile']}. Ours: cubic {_peak(c)}, mean R_ρ at q < 0.25 "
            f"{float(_c(c)['R_inner']):.3f}, {100 * float(_c(c)['nn_close_fraction']):.1f} % close pairs; Wendland "
            f"{_peak(w)}, {float(_c(w)['R_inner']):.3f}, {100 * float(_c(w)['nn_close_fraction']):.1f} %.")


def beyond(runs, cost=None):
    parts = []
    for r in runs:
        s, a = r[3].attrs, _c(r)
        ratio = ((cost or {}).get("runs", {}).get(r[0], {}) or {}).get("ratio")
        reach = kt.KERNELS.get(a["kernel"], (None, 1.0, 2.0))[2] * float(a["h_over_dp"])
        parts.append(f"{r[1]} (support {reach:.3g} Δp): ν_eff/ν = {_f(s.get('nu_eff_over_nu'))}, {_peak(r)}, mean R_ρ "
                     f"at q < 0.25 {float(a['R_inner']):.2f}"
                     + (f", {ratio:.2f}× the Wendland C2 step" if ratio else ""))
    return ("Beyond the thesis: the higher Wendland orders that Sec. 7.3 suggests (same support 2h: 'no extra "
            "particles', the thesis says) and the quintic spline (support 3h; at h/Δp 1.3 it reaches as far as the "
            "Wendland kernels at 1.95: the same neighbours; the table gives the measured cost), on the same forced box: (a) R_ρ, (b) E(t), (c) "
            "spectra at each run's end; a run that ends before the window of Table 6.1 has no ν_eff. " + "; ".join(parts) + ".")


KERNEL_SHORT = {"cubic_spline": "cubic spline", "wendland_c2": "Wendland C2", "wendland_c4": "Wendland C4",
                "wendland_c6": "Wendland C6", "quintic_spline": "quintic spline", "generalised_cubic": "generalised cubic"}


def run_label(attrs):
    """A run's name in the chapter's figures, from its settings: kernel, q0, h/dp, anti-clumping."""
    k = attrs["kernel"]
    name = KERNEL_SHORT.get(k, k)
    if k == "generalised_cubic":
        name += f" q0 = {float(attrs['q0']):g}"
    name += f", h/Δp {float(attrs['h_over_dp']):g}"
    if float(attrs.get("anticlump", 0.0)) > 0:
        name += ", anti-clumping"
    return name


def table_caption(runs, cost):
    """The chapter's table: what each column is, and which kernel dissipates least per unit of cost."""
    base = cost.get("baseline", "?")
    rows = []
    for r in runs:
        nu = float(r[3].attrs.get("nu_eff_over_nu", np.nan))
        c = (cost.get("runs", {}).get(r[0]) or {}).get("ratio")
        if isfinite(nu) and c:
            rows.append((nu, c, run_label(_c(r))))
    best = ""
    cheap = [x for x in rows if x[1] <= 1.25]
    if cheap:
        nu, c, lab = min(cheap)
        best = (f" Lowest ν_eff/ν at a step cost within 25 % of the Wendland C2's: {lab} ({nu:.3g}, "
                f"{c:.2f}× the step).")
    if rows:
        nu, c, lab = min(rows)
        best += f" Lowest ν_eff/ν at any cost: {lab} ({nu:.3g}, {c:.2f}× the step)."
    n = cost.get("n", "?")
    return (f"Each run the chapter shows: the peak of R_ρ (7.1.1) beside the spline point q0 and Δp/h, the mean R_ρ "
            f"below q = 0.25 (what anti-clumping lowers) and the fraction of particles with a neighbour closer "
            f"than 0.5 Δp; ν_eff/ν over Table 6.1's window of each run (ours at this profile's resolution, the thesis' "
            f"at 300², so compare the ratios to the Wendland C2 run: on absolute ν_eff, ours and the thesis' from "
            f"its own columns, cubic {thesis_nu_eff_over_wendland(L['t61_nu_ratio_cubic']):.3g} and tuned "
            f"{thesis_nu_eff_over_wendland(L['t61_nu_ratio_tuned']):.2g}, since its rows mix ν = 3e-4 and 5e-4); "
            f"the predicted q* of "
            f"R_ρ's peak from the kernel's 2D transform (Fig. 7.3's caption); the cost of one step at {n}², one thread, "
            f"median of {cost.get('rounds', '?')} interleaved rounds of {cost.get('steps', '?')} steps in one "
            f"process, against the run {base}, and per unit simulated time (the tuned cubic's and q0 = 0.75's halved "
            f"dt doubles it). The thesis' columns are Table 6.1's and Secs. 7.1–7.4's statements." + best)
