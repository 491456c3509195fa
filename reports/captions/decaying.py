"""Chapter 5 captions (decaying wall-bounded turbulence): the reduction against the thesis' ensemble, the figure
captions of Sections 4.5 and 5.2–5.7, the comparison table's caption and its note column (comparison_notes)."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from analysis.literature import LITERATURE as L

from ..format import decaying_h
from .common import anticlump_text, isfinite, preset_text, wall_text


def _runs(n):
    return f"{int(n)} run{'s' if int(n) != 1 else ''}"


def _t(value, t_end):
    if value is None or not isfinite(value):
        return f"not reached by t = {float(t_end):g}"
    return f"t = {float(value):.3g}"


def decaying_reduction(ens):
    """What this profile reduced against the thesis' chapter 5 (300², t = 60, 12 runs), from the ensemble."""
    a = ens.attrs
    n, t_end, nr = int(a["n"]), float(a["t_end_common"]), int(a["n_runs"])
    parts = []
    if n < L["ch5_n"].value:
        parts.append(f"{n}² fluid particles instead of {L['ch5_n']} (h = {decaying_h(a):.3g} instead of "
                     f"{L['ch5_h']})")
    if t_end < L["ch5_t_L"].value:
        parts.append(f"runs end at t = {t_end:g} instead of t ≥ {L['ch5_t_L'].value:g}")
    if nr < 12:
        parts.append(f"{nr} seed{'s' if nr != 1 else ''} instead of 12")
    method = a.get("cfg_method")
    if method:
        how = (f" Method: the {method} preset ({wall_text(a.get('cfg_wall_order')).split(' (')[0]}, "
               f"{anticlump_text(a.get('cfg_anticlump'), a.get('cfg_anticlump_form'), a.get('cfg_anticlump_tension'))}"
               f", {a.get('cfg_kernel')}, {a.get('cfg_viscosity')})"
               + ("." if method == "thesis" else ", not the thesis' own method."))
    else:
        how = ""
    if not parts:
        return "This profile runs the thesis' own settings (300², t ≥ 60, 12 seeds)." + how
    return "Reduced against the thesis in this profile: " + "; ".join(parts) + "." + how


def decaying_initial_field(fields):
    n = int(fields.attrs.get("n", 0))
    return (f"Initial velocity field (thesis Fig. 5.1), seed {fields.attrs.get('initial_seed')}: arrows are the "
            f"velocity of the fluid particles on the {n}² lattice (at most 40 arrows per side), coloured by "
            "the vorticity from the least-squares gradient (5.3.1); the dots are the four layers of wall particles. "
            "The field is the 65 × 65 Chebyshev series (5.2.1)–(5.2.2), tapered by (5.2.3), projected onto its "
            "divergence-free part (5.2.5) and, unlike the thesis' recipe read literally, with its stream function "
            "tapered too, so that no slip velocity is left at the walls; U_rms = 1, E(0) = 2000.")


def decaying_vorticity(fields, group):
    cls = fields.attrs.get("classes", "")
    if f"{group}_omega" not in fields:
        what = "strong" if group == "strong" else "no or weak"
        return (f"The thesis' Fig. {'5.2' if group == 'strong' else '5.4'} shows a run with {what} spin-up; none of "
                f"our {fields.attrs.get('n_runs')} ensemble runs is in that class (classes {cls}), so there is "
                "nothing to show.")
    seed = fields.attrs.get(f"{group}_seed")
    times = ", ".join(f"{t:.3g}" for t in fields[f"{group}_time"].values)
    fluid = np.asarray(fields[f"{group}_kind"].values) == 0
    peak = np.nanmax(np.abs(np.asarray(fields[f"{group}_omega"].values, float)[:, fluid]), axis=1)
    pale = ""
    if peak.size > 1 and peak[-1] < 0.2 * 5.0:
        first_pale = float(fields[f"{group}_time"].values[int(np.argmax(peak < 1.0))])
        pale = (f" The largest |ω| falls from {peak[0]:.3g} at the first panel to {peak[-1]:.2g} at the last; with "
                f"the thesis' ±5 scale the panels from t = {first_pale:.3g} on are pale because the flow has lost "
                "most of its energy by then (Fig. 5.5), not because the field is missing.")
    if group == "strong":
        return (f"Vorticity of seed {seed}, the ensemble run with the largest |L̃| among the strong spin-up runs "
                f"(classes: {cls}), at t = {times}; colours clipped to ±5 as in the thesis' Fig. 5.2, where the "
                "initial field decays into one large vortex filling the box." + pale)
    other = fields.attrs.get("other_class")
    return (f"Vorticity of seed {seed}, the run with the least spin-up among the '{other}' runs (classes: {cls}), "
            f"at t = {times}; clipped to ±5. The thesis' Fig. 5.4 shows such a run decaying to a dipole rather than "
            "a single monopole." + pale)


def decaying_angular_momentum(ens, runs_table):
    a = ens.attrs
    level, by, t_end = float(a["strong_level"]), float(a["strong_by"]), float(a["t_end_common"])
    reached = pd.to_numeric(runs_table["t_L"], errors="coerce").dropna()
    when = (f"|L̃| reaches {level:g} at a median t = {reached.median():.3g} in {len(reached)} runs"
            if len(reached) else f"no run reaches |L̃| = {level:g} by t = {t_end:g}")
    by_thesis = float(a.get("strong_by_thesis", by))
    short = (f" Our runs end at t = {t_end:g}, so a run that would reach {level:g} between t = {t_end:g} and "
             f"{by:g} counts as weak or none here." if t_end < by else "")
    if by < by_thesis:
        short += (f" The thesis' rule (strong by t = {by_thesis:g}, the end of its runs) is scaled to our runs: "
                  f"strong by t = {by:g}, their end; a later spin-up is not seen and counts as weak or none.")
    return (f"Normalised angular momentum L̃(t) of each of the {_runs(a['n_runs'])} (thesis Fig. 5.3), from the "
            f"diagnostics at every diag step. Left: L/L_R with L_R = √(2EI), I = 8ρ/3, a rigid rotation of the "
            "same mass and energy (the definition the thesis states); right: the thesis' printed L_n = √(4ρE), "
            "which is √(4/3) = 1.155 times smaller, so the same run reads 15% higher. Thick lines: runs with no "
            f"or weak spin-up (colours: the class from the left-hand, rigid-rotation L̃, in both panels). Classes (|L̃| ≥ {level:g} by t = {by:g} strong, max |L̃| < "
            f"{0.3:g} none, weak between): {int(a['counts_strong'])} strong, {int(a['counts_weak'])} weak, "
            f"{int(a['counts_none'])} none; the thesis found {L['ch5_strong']} strong, {L['ch5_none'].value} "
            f"little or none, Clercx et al. (1999) {L['clercx_strong'].value} strong, {L['clercx_weak'].value} "
            f"weak, {L['clercx_none'].value} none. The thesis' strong runs reach {L['ch5_L_level']} by "
            f"t {L['ch5_t_L']} (Clercx {L['clercx_t_L']}); "
            f"here {when}.{short} {decaying_reduction(ens)}")


def decaying_energy(ens, conv_table=None):
    a = ens.attrs
    t_end, level = float(a["t_end_common"]), float(a["energy_level"])
    t_e = float(a.get("t_E", math.nan))
    e_end = float(ens["energy_norm_mean"].values[-1])
    text = (f"Ensemble mean of E(t)/E(0) over {_runs(a['n_runs'])} (thick; each run thin), E(0) = 2000 (thesis "
            f"Fig. 5.5). The thesis and Clercx et al. (1999) decay from 1 to {L['ch5_E_level']} over about "
            f"{L['clercx_t_E'].value:g} time units at Re = {L['ch5_re']}. "
            + (f"Ours reaches {level:g} at t = {t_e:.3g}" if isfinite(t_e)
               else f"Ours does not reach {level:g}: not reached by t = {t_end:g}")
            + f"; E/E(0) = {e_end:.3g} at t = {t_end:g}.")
    if isfinite(t_e) and t_e < 0.75 * L["ch5_t_E"].value and int(a["n"]) < L["ch5_n"].value:
        text += (f" The decay is much faster than the thesis'. At {int(a['n'])}² the smoothing length is "
                 f"{decaying_h(a):.3g} (thesis {L['ch5_h']}); a possible explanation, consistent with the thesis' "
                 "finding of strong numerical dissipation at its lowest resolution (Sec. 5.7), is that the energetic "
                 "Chebyshev modes of order ~8 (wavelength ~0.5) span only a few h and are dissipated numerically "
                 "within a few time units; the resolution runs (Fig. 5.7) show how the decay changes with n.")
    return text + " " + decaying_reduction(ens)


def decaying_k2(ens):
    a = ens.attrs
    parts = [f"Ensemble mean of <k²> = Ω/E (5.6.2) in integer wavenumbers (λ = 2L/k), from the snapshots "
             f"(thesis Fig. 5.6; thin: each run). Dashed: Clercx et al.'s t^{L['clercx_p']} over 0.7 < t < 10 "
             f"and the thesis' t^{L['ch5_p_late'].value:g} after t ≈ 20; dotted: our least-squares fits over the "
             "same windows."]
    for name, who in (("clercx", "0.7 < t < 10"), ("late", "t > 20")):
        p = a.get(f"p_{name}")
        if p is not None and isfinite(p):
            parts.append(f"{who}: p = {float(p):.2f} (samples {float(a[f'p_{name}_from']):g}–"
                         f"{float(a[f'p_{name}_to']):g}).")
        else:
            parts.append(f"{who}: not measured ({a.get(f'p_{name}_why')}).")
    p = a.get("p_clercx")
    if p is not None and isfinite(p) and float(p) > 0:
        parts.append("Our <k²> GROWS over the Clercx window instead of falling. A possible explanation, not "
                     "measured here: the energetic eddies are dissipated faster than the inverse cascade moves "
                     "energy to large scales, and what enstrophy is left sits in the wall boundary layers and in "
                     "particle-scale noise, so Ω/E rises.")
    return " ".join(parts) + " " + decaying_reduction(ens)


def decaying_spectra(ens, runs, acc=None):
    times = ", ".join(f"{t:.3g}" for t in runs[0]["spectrum_time"].values) if runs else ""
    text = (f"Kinetic energy spectra E(k)/E(0), mean of {int(ens.attrs['n_runs'])} runs, at t = {times}: the SPH "
            "Fourier transform (4.5.2) of the fluid velocities after the mean removal and radial Hann window "
            "(4.5.5) of walled boxes, summed over shells k − 1 < |k| ≤ k (so that the shells add up to the "
            "windowed energy); dashed k^−3 for reference.")
    if acc is not None:
        ka = int(acc.attrs["k_accurate"])
        text += (f" Dotted: k = {ka}, up to which the transform is within {100 * float(acc.attrs['tol']):g}% on "
                 "these particle positions (Section 4.5 test); beyond it the shells are not a reliable measure of the "
                 "flow, and a rise of E(k) towards k = N/2 is consistent with particle-scale velocity noise rather "
                 "than flow structure.")
    return text + " " + decaying_reduction(ens)


def _accuracy_source(a):
    if a.get("scene") == "forced_box" and int(a.get("periodic", 0)):
        return "the forced periodic run of chapter 6 (as the thesis)"
    return ("a decaying run (the thesis used the forced periodic run's positions, which this profile does not "
            "have at that time)")


def decaying_spectrum_accuracy(acc):
    a = acc.attrs
    n, ka, ratio = int(a["n_per_side"]), int(a["k_accurate"]), float(a["k_accurate_over_n"])
    text = (f"Accuracy of the SPH Fourier transform (thesis Figs. 4.4–4.5): the test field (4.5.3) with modes "
            f"up to {int(a['kmax_field'])} sampled on the fluid particle positions of {_accuracy_source(a)} (seed "
            f"{a.get('seed')}, t = {float(a['snapshot_time']):g}, N = {n} per side), transformed with (4.5.2) and "
            f"shell averaged (4.5.4), against the same average of the exact transform. Within "
            f"{100 * float(a['tol']):g}% up to k = {ka} = {ratio:.2f} N; the thesis finds {L['ch4_k_accurate']}.")
    if ratio < 0.2:
        text += (" Ours is lower. A possible cause, not tested here: disorder at the particle scale (near the walls "
                 "and in the boundary layers the arrangement is not a smooth deformation of the lattice) would leak "
                 "power from the energetic k < 8 modes into every shell (analysis.spectra), and more so at small N.")
    return text


def _monotone(values):
    d = np.diff(np.asarray(values, float))
    return "increasing" if np.all(d > 0) else ("decreasing" if np.all(d < 0) else "not monotonic")


def decaying_convergence(table, by):
    """Captions of Figs. 5.7 (by n) and 5.8 (by h/dp) from the convergence table (tables.decaying_convergence_table;
    energy_early = E/E(0) at t_early if the table has it)."""
    df = table.copy()
    early = "energy_early" in df and df["energy_early"].notna().any()
    if by == "n":
        sub = df.sort_values("n")
        each = "; ".join(f"n = {int(r.n)}: " + (f"{float(r.energy_early):.3g} at t = {float(r.t_early):g}, " if early
                                                 else "") + f"{float(r.final_energy_norm):.3g} at t = {float(r.t_end):g}"
                         for r in sub.itertuples())
        trend = _monotone(sub["final_energy_norm"])
        text = ("Fig. 5.7: E(t)/E(0) of one initial field (same seed) at several resolutions, h/Δp fixed. The "
                "thesis finds strong numerical dissipation at its lowest resolution, less as n grows, and no "
                f"significant change beyond 300². Ours, E/E(0): {each}. The energy left at the end is {trend} in n")
        if trend != "increasing":
            text += (": possibly these coarse lattices are not yet in the thesis' regime. The initial field is "
                     "the same Chebyshev series sampled on each lattice and rescaled to U_rms = 1, so a finer "
                     "lattice holds more of its small-scale content; if that content decays within the first time "
                     "units, it would explain the trend (not tested here)")
        return text + "."
    each = "; ".join(f"h/Δp = {float(r.h_over_dp):g} (n = {int(r.n)}): E/E(0) = {float(r.final_energy_norm):.3g}"
                     for r in df.sort_values("h_over_dp").itertuples())
    text = ("Fig. 5.8: E(t)/E(0) of one initial field for several h/Δp, n chosen so that h = h/Δp · 2/n stays "
            f"(to rounding) fixed. The thesis (h = {L['ch5_h']}) finds h/Δp = 1.3 markedly more dissipative and "
            f"h/Δp ≥ 1.4 close to the spectral decay. Ours at the end of the runs: {each}.")
    if len(df) > 1:
        low = df.loc[df["final_energy_norm"].idxmin()]
        rest = df[df.index != low.name]["final_energy_norm"]
        text += (f" The most dissipative is h/Δp = {float(low.h_over_dp):g}, which keeps "
                 f"{float(rest.min()) / max(float(low.final_energy_norm), 1e-300):.2g} to "
                 f"{float(rest.max()) / max(float(low.final_energy_norm), 1e-300):.2g} times less energy than the others"
                 + (", as in the thesis." if np.isclose(float(low.h_over_dp), float(df["h_over_dp"].min())) else "."))
    return text


def _preset_sentence(ens):
    a = ens.attrs
    m = a.get("cfg_method", "?")
    nr = int(a["n_runs"])
    seeds = a.get("seeds")
    return (f"Column ours_{m}: the {m} preset, {nr} seed{'s' if nr != 1 else ''}"
            + (f" ({seeds})" if seeds not in (None, "") else "") + f": {preset_text(a)}")


def decaying_comparison(ens, others=()):
    """Caption of the comparison table: what each preset column is (wall treatment, kernel, anti-clumping,
    viscosity form, seeds), read from the runs' resolved config (ensemble attributes cfg_*)."""
    presets = [ens] + [o for o in others]
    text = (f"Chapter 5 at a glance: our ensembles beside the thesis' SPH runs ({L['ch5_n']}, Re = {L['ch5_re']}) "
            "and Clercx et al.'s (1999) pseudospectral ones. " + "; ".join(_preset_sentence(e) for e in presets if "cfg_method" in
                                                      e.attrs) + ". ")
    if len(presets) > 1 and all("counts_strong" in e.attrs for e in presets):
        text += ("Strong spin-up: " + ", ".join(f"{e.attrs.get('cfg_method', '?')} {int(e.attrs['counts_strong'])} "
                                                f"of {int(e.attrs['n_runs'])}" for e in presets)
                 + f" (thesis {L['ch5_strong']}, Clercx et al. {L['clercx_strong']}); E/E(0) reaches the energy "
                 "level at " +
                 ", ".join(f"{e.attrs.get('cfg_method', '?')} {_t(e.attrs.get('t_E'), e.attrs['t_end_common'])}"
                           for e in presets) + f" (thesis and Clercx {L['ch5_t_E']}). ")
    return (text + "The note column is about the first preset. 'Not reached by t = …' means the run ended before "
            "the threshold was crossed. " + decaying_reduction(ens))


def comparison_notes(attrs, reach, accurate_over_n=None):
    """The note column of the comparison table (tables.decaying_comparison_table), {row key: note}: why the main
    ensemble differs from the thesis where it does, from the data. ``attrs``: the ensemble's attributes;
    ``reach``: {"t_L": (median, count), "t_L_thesis": (median, count)} of the runs that reach |L̃| = strong_level;
    ``accurate_over_n``: k_accurate / N of the Fourier-transform test (None without one). Rows not listed get no
    note."""
    a = attrs
    nr, n, t_end = int(a["n_runs"]), int(a["n"]), float(a["t_end_common"])
    strong_by = float(a.get("strong_by_thesis", a.get("strong_by", 60.0)))  # the thesis' 60, before scaling
    e_level = float(a.get("energy_level", 1e-3))
    short = t_end < strong_by
    coarse = n < L["ch5_n"].value
    runs12 = int(L["ch5_runs"].value)
    notes = {"ensemble": "reduced from the thesis" if (coarse or short or nr < runs12) else "the thesis' settings"}

    def count_note(cls):
        if short and cls != "strong":
            return f"runs end at t = {t_end:g} < {strong_by:g}: a later spin-up is not seen and counts as weak/none"
        return ""

    notes["strong"] = (f"runs end at t = {t_end:g} < {strong_by:g}: the rule is scaled to strong by t = {t_end:g}, "
                       "their end" if short else "")
    notes["weak"] = count_note("weak")
    notes["none"] = count_note("none")
    notes["thesis_counts"] = "√(4ρE) is √(4/3) smaller than the rigid-rotation √(16ρE/3), so |L̃| reads 15% higher"
    t_e = float(a.get("t_E", math.nan))
    for col in ("t_L", "t_L_thesis"):
        med, k = reach.get(col, (math.nan, 0))
        why = (f"; the thesis suggests excess dissipation as a possible cause of its own earlier spin-up (than "
               f"Clercx et al.), and our mean E/E(0) reaches {e_level:g} at t = {t_e:.3g} (thesis {L['ch5_t_E']})"
               if np.isfinite(t_e) else "")
        notes[col] = (f"no run reaches it within t_end = {t_end:g}" if not k else
                      ("earlier than the thesis" + why if med < 0.8 * L["ch5_t_L"].value else ""))
    note = ""
    if np.isfinite(t_e) and t_e < 0.8 * L["ch5_t_E"].value:
        h_ours = decaying_h(a)
        h_text = f"h = {h_ours:.3g} vs {L['ch5_h']}" if np.isfinite(h_ours) else f"the thesis' h = {L['ch5_h']}"
        note = (f"faster decay than the thesis at {n}² particles ({h_text}); possibly numerical dissipation of "
                "the coarse lattice, as the thesis finds at its lowest resolution (compare the resolution runs, "
                "Fig. 5.7)" if coarse else "faster decay than the thesis")
    elif not np.isfinite(t_e):
        note = f"the runs end at t = {t_end:g}"
    notes["t_E"] = note
    p_c = float(a.get("p_clercx", math.nan))
    p_ref = float(L["clercx_p"].value)
    notes["p_clercx"] = (
        "" if not np.isfinite(p_c) else
        ("<k²> grows; possibly the large eddies are dissipated faster than the cascade moves energy up in scale "
         "while the boundary layers keep the enstrophy (not measured)" if p_c > 0 else
         ("shallower than Clercx, as in the thesis, which reads its shallower decay as a weaker inverse cascade"
          if p_c > p_ref
          else "steeper than Clercx")))
    p_l = float(a.get("p_late", math.nan))
    notes["p_late"] = (
        f"needs samples over t = {float(a.get('p_late_lo', 20)):g}–{1.5 * float(a.get('p_late_lo', 20)):g} at "
        f"least (ours end at {t_end:g})" if not np.isfinite(p_l) else
        (f"flatter than the thesis' {L['ch5_p_late'].value:g} (E/E(0) is below {e_level:g} by then; possibly too "
         "little flow is left to organise)"
         if p_l > -0.3 and np.isfinite(t_e) and t_e < float(a.get("p_late_lo", 20)) else
         (f"flatter than the thesis' {L['ch5_p_late'].value:g}" if p_l > -0.3 else "")))
    if accurate_over_n is not None:
        notes["fourier"] = "lower: see the Fig. 4.5 caption" if float(accurate_over_n) < 0.2 else ""
    return notes
