"""Chapter 6 captions (forced turbulence): what this profile reduced, and each figure's thesis numbers beside ours,
computed from the run summaries (analysis.forced_summary.run_summary). ``runs``: list of (name, summary), main first."""
from __future__ import annotations

import math

from analysis.literature import LITERATURE as L

from ..forced_tables import LADDER_MIN_TRANSFER
from .common import isfinite


def _f(v, fmt=".3g"):
    return format(float(v), fmt) if v is not None and isfinite(float(v)) else "–"


def forced_reduction(main):
    """What the main run reduced against the thesis' (300², t = 375)."""
    a = main.attrs
    n, t_end = int(a["n_side"]), float(a["t_end"])
    parts = []
    if n < L["ch6_n"].value:
        parts.append(f"{n}² fluid particles instead of {L['ch6_n']} (h = {float(a['h']):.3g} instead of 0.013; the "
                     f"forcing wavelength 2L/8 is {0.25 / float(a['dp']):.3g} particle spacings instead of 37.5)")
    if t_end < 375:
        parts.append(f"the walled run ends at t = {t_end:g} instead of 375 (the thesis' kinetic energy levels off "
                     f"only after t ≈ 180 and L̃ reaches {L['ch6_L_late']})")
    if not parts:
        return "The main run has the thesis' resolution and length."
    return "Reduced for this profile: " + "; ".join(parts) + "."


def forcing_reading(attrs):
    """'width' (our reading, L = 2 in (6.1.10)'s amplitude) or 'literal' (L = 1 as printed) from a run's attrs."""
    return "literal" if float(attrs.get("forcing_amplitude_length", 2.0)) < 1.5 else "width"


def forcing_power_bound_text(main):
    a = main.attrs
    bound, mean = float(a.get("forcing_power_bound", math.nan)), float(a.get("mean_forcing_power", math.nan))
    thesis = L["t61_fFv_walls"].value
    literal = forcing_reading(a) == "literal"
    printed = bound if literal else bound / 4.0
    text = (f"With A = {L['ch6_A']}, τ = {L['ch6_tau']} and the 108 integer vectors 7 ≤ |k| ≤ 9 the forcing as "
            f"printed (L = 1 in the amplitude of (6.1.10)) can give at most ⟨|F|²⟩τ = {printed:.3g} per unit mass (a "
            f"fluid at rest, no dissipation), {thesis / printed:.1f} times less than the thesis measured "
            f"(⟨f_F·v⟩ = {thesis:g}, Table 6.1): the printed forcing cannot deliver the thesis' power. ")
    if literal:
        text += (f"This run takes the forcing as printed (forcing_length: half_width, bound {bound:.3g}) and took "
                 f"{mean:.3g} on average, {mean / thesis:.2f} times the thesis' power.")
    else:
        text += (f"Our reading takes L in the amplitude as the box width 2 (forcing_length: width, twice the "
                 f"amplitude, bound {bound:.3g}); with it our main run took {mean:.3g} on average, "
                 f"{mean / thesis:.2f} times the thesis' power, so chapter 6 compares at matched power.")
    return text


def forced_power(runs):
    main = runs[0][1]
    return ("Forcing power per unit mass ⟨f_F·v⟩(t) (the last step's Σ m F·v over the fluid mass, every diagnostic "
            "step) and the cumulative forcing energy E_F (cf. thesis Fig. 6.3: 'the variance of this term is quite "
            "significant', with a steady mean). " + forcing_power_bound_text(main))


def early_energy_text(runs):
    """Fig. 6.5(a): each run's energies at t1 = min(3, t_end) and the shares of the forcing input over the last
    third of [0, t1] that went to viscosity and to kinetic energy."""
    import numpy as np

    from ..forced_figures import EARLY_T, early_window

    parts = [f"(a) 0 < t < {EARLY_T:g}: thesis: at first all the forcing energy becomes kinetic energy; once the "
             f"particles move and viscous stresses grow the kinetic energy's rise slows and most of the forcing power "
             f"is dissipated by the viscous term."]
    for name, s in runs:
        t1, t0 = early_window(s)
        t = np.asarray(s["time"].values, float)
        at = {v: [float(np.interp(x, t, np.asarray(s[v].values, float))) for x in (t0, t1)]
              for v in ("kinetic_energy", "elastic_energy", "forcing_energy", "viscous_energy")}
        d_in = at["forcing_energy"][1] - at["forcing_energy"][0]
        share = {v: (at[v][1] - at[v][0]) / d_in if d_in else float("nan")
                 for v in ("viscous_energy", "kinetic_energy")}
        parts.append(f"{name} at t = {t1:.3g}: E = {_f(at['kinetic_energy'][1])}, elastic "
                     f"{_f(at['elastic_energy'][1])}, E_F = {_f(at['forcing_energy'][1])}, D = {_f(at['viscous_energy'][1])}; over {t0:.3g} < t < "
                     f"{t1:.3g}, {100 * share['viscous_energy']:.0f} % of the forcing input went to viscosity and "
                     f"{100 * share['kinetic_energy']:.0f} % to kinetic energy"
                     + (f" (the run ends before t = {EARLY_T:g})." if t1 < EARLY_T else "."))
    return " ".join(parts)


def forced_energy(runs):
    main = runs[0][1].attrs
    parts = [f"Energy budget (cf. Fig. 6.5): (a) kinetic, elastic, forcing input E_F and viscous loss D at early "
             f"times, (b) E_F and D with the ledger's residual × 100 over the whole run, (c) kinetic and elastic energy. "
             f"The thesis' main run has E(60) {L['ch6_E_t60']}, levels off at E "
             f"{L['ch6_E_steady']} (Molenaar et al.'s pseudo-spectral runs: E = {L['molenaar_E']}), an elastic energy "
             f"{L['ch6_elastic']} and loses {L['ch6_energy_loss']}."]
    parts.append(early_energy_text(runs))
    for name, s in runs:
        a = s.attrs
        parts.append(f"{name}: E({float(a['t_end']):g}) = {_f(a['kinetic_energy_end'])}, mean elastic energy over the "
                     f"second half {_f(a['elastic_energy_mean'])}, ledger residual / E_F = "
                     f"{_f(a['residual_over_forcing'], '.2e')}.")
    e_end = float(main["kinetic_energy_end"])
    if float(main["t_end"]) >= 60 and isfinite(e_end):
        ratio = e_end / L["ch6_E_t60"].value
        parts.append(f"At t = 60 our main run holds {ratio:.2g} times the thesis' kinetic energy.")
        parts.append(energy_gap_text(runs[0][1]))
    parts.append("With a background pressure (ρ0 < ρ, the thesis preset) much of the elastic energy is that pressure "
                 "times the volume error of the continuity density, which follows the kernel sum of a lattice the flow "
                 "has disordered (Fig. 6.26(b)'s ⟨ρ⟩): it measures particle disorder more than compression, and a run "
                 "without the background pressure (the sphmix preset) holds much less.")
    return " ".join(parts)


def energy_gap_text(s):
    """The main run's E(t >= 20) with its scatter and trend, beside the thesis' two E(60) values: its main run at
    dt = h/(25 v_m) and its quarter-step run of Sec. 6.3.1, which the thesis says strengthens the inverse cascade."""
    from analysis.forced_statistics import energy_window

    mean, std, trend = energy_window(s["time"].values, s["kinetic_energy"].values)
    if not isfinite(mean):
        return ""
    e60 = float(s.attrs["kinetic_energy_end"])
    near = min((("its main run", L["ch6_E_t60"].value), ("its quarter-step run", L["ch6_cs_E60"].value)),
               key=lambda x: abs(e60 - x[1]))
    return (f"Over t ≥ 20 our E is {mean:.4g} ± {std:.2g} (the run's scatter about its mean) with a trend of "
            f"{trend:+.3g} per unit time, so E(60) = {e60:.4g} lies {abs(e60 - L['ch6_E_t60'].value) / std:.1f} "
            f"scatters from the thesis' {L['ch6_E_t60']} at Δt = h/(25 v_m) and "
            f"{abs(e60 - L['ch6_cs_E60'].value) / std:.1f} from its {L['ch6_cs_E60']}: nearer {near[0]}'s. The thesis "
            f"itself found E(60) nearly doubled by a four times shorter step (Sec. 6.3.1, 'the change in timestep "
            f"size is improving the accuracy'), so its main-run E(60) carries a time-step effect: the "
            f"sound-speed sweep's time-step pair measures ours, the resolution sweep gives E against n.")


def forced_angular_momentum(runs):
    a = runs[0][1]
    late = float(a["L_tilde_thesis"].values[-1])
    return (f"Normalised angular momentum L̃ = L/√(4ρE) as the thesis defines it (solid) and by the rigid rotation of "
            f"the same mass and energy, √(16ρE/3) on the square (dashed; the thesis' normalisation is √(4/3) times "
            f"smaller, so its L̃ is larger). Thesis: rises to 0.1 at t ≈ 40, then {L['ch6_L_late']}; Molenaar et al. "
            f"{L['molenaar_L']}. Ours at t = {float(a.attrs['t_end']):g}: L̃ = {late:.2f} (thesis normalisation).")


def speed_text(s):
    """The |v| panels (Figs. 6.4 / 6.27 g-i): RMS and largest speed at each, and the thesis' v_rms of its steady
    E, sqrt(2 E / M)."""
    import numpy as np

    from ..forced_figures import SPEED_PANELS

    if "field_speed" not in s:
        return ""
    times = np.asarray(s["field_time"].values, float)
    idx = list(range(times.size))[-SPEED_PANELS:]
    sp = np.asarray(s["field_speed"].values, float)[idx]
    ours = ", ".join(f"{math.sqrt(np.nanmean(v ** 2)):.3g} (largest {np.nanmax(v):.3g}) at t = {times[i]:.3g}"
                     for i, v in zip(idx, sp))
    v_thesis = math.sqrt(2 * L["ch6_E_steady"].value / float(s.attrs["fluid_mass"]))
    return (f" The last row is the particle speed |v| on one colour scale; ours: RMS |v| {ours}; the thesis' steady "
            f"E {L['ch6_E_steady'].value:g} is v_rms = {v_thesis:.2g}.")


def forced_vorticity(main):
    return ("Vorticity of the main run, clipped at ±10 as the thesis' Fig. 6.4, at the snapshot nearest each figure "
            "time. Thesis: eddies grow over 0–30 and level off; three to four rotating sections over 30–70, seen in "
            "the speed |v| of its panels (g)–(i) more than in ω; one large velocity structure from t ≈ 65–70, ½ × ½ "
            "of the box growing to ⅔ × ⅔ by t ≈ 100; no monopole (Molenaar et al.: a monopole by t ≈ 10)."
            + speed_text(main) + " " + forced_reduction(main))


def forced_spectra(main):
    a = main.attrs
    pE, pL = a.get("first_spectrum_peak_E"), a.get("first_spectrum_peak_literal")
    t0 = float(main["spectrum_time"].values[0])
    which = ("the literal transform of ½mv² (its peak is at k̃ = 2, E(k)'s at the forcing)"
             if pL is not None and abs(float(pL) - 2) <= 0.5 and abs(float(pE) - 1) <= 0.25
             else "neither reading clearly")
    return (f"Kinetic-energy spectra against k̃ = k/8 (forcing at k̃ = 1), Hann-windowed in the walled box (4.5.5): "
            f"(a) the standard E(k) whose shells sum to E, (b) the shell mean of |F[½mv² − mean]|, the transform "
            f"Section 6.2.4 describes. The thesis' earliest spectrum 'is dominated by a peak at "
            f"{L['ch6_peak_t02']}'. At t = {t0:g} ours peaks (for k̃ ≥ 1) at k̃ = {_f(pE, '.3g')} in E(k) and at "
            f"k̃ = {_f(pL, '.3g')} in (b): the thesis' figure matches {which}. The thesis finds "
            f"{L['ch6_spectrum_slope']} at t = 47.3 and a flattening above k̃ = 4.5 (8.3 Δp); at {int(a['n_side'])}² "
            f"8.3 Δp is k̃ = {int(a['n_side']) / 8.3 / 8:.2g}." + spectrum_slopes_text(main))


def spectrum_slopes_text(main):
    """The late spectrum's slopes in both estimators beside the thesis' (analysis.forced_spectra.spectrum_slopes)."""
    a = main.attrs
    if "slope_literal_thesis_range" not in a:
        return ""
    t = float(main["spectrum_time"].values[-1])
    nk = float(a["slope_noise_k_tilde"])
    return (f" Slopes of the spectra averaged around t = {t:g}: over the thesis' 1 ≤ k̃ ≤ 4.5, "
            f"{_f(a['slope_literal_thesis_range'], '.2f')} in (b), the thesis' estimator (thesis "
            f"{L['ch6_spectrum_slope'].value:g}), and {_f(a['slope_E_thesis_range'], '.2f')} in E(k); a random-phase "
            f"field has s_E = 2 p_(b) + 1 (within about 0.3 on synthetic fields), here "
            f"{_f(a['slope_E_from_literal'], '.2f')}, so the thesis' {L['ch6_spectrum_slope'].value:g} in (b) would "
            f"be about {2 * L['ch6_spectrum_slope'].value + 1:.1f} in E(k). Over the resolved cascade "
            f"1 ≤ k̃ ≤ {max(nk, 2.0):.2g}: {_f(a['slope_literal_cascade'], '.2f')} in (b), "
            f"{_f(a['slope_E_cascade'], '.2f')} in E(k); above 8.3 Δp (k̃ ≥ {max(nk, 1.0):.2g}, where the thesis "
            f"finds {L['ch6_spectrum_flat']}): {_f(a['slope_literal_noise'], '.2f')} in (b), "
            f"{_f(a['slope_E_noise'], '.2f')} in E(k).")


def forced_structure(main):
    a = main.attrs
    return (f"Second-order structure function ⟨|v_a − v_b|²⟩ over every fluid pair (exact weighted dual-tree pair "
            f"counts), against r̃ = r/Δp, at t = {_f(a.get('structure_time'), 'g')}; r̃_f = "
            f"{_f(a.get('r_tilde_forcing'))} is the forcing wavelength. Theory: r² below r_f, r^(2/3) above. Thesis "
            f"(Fig. 6.11): slopes {L['ch6_S2_small']} and {L['ch6_S2_large']}. Ours (fits over 2 ≤ r̃ ≤ r̃_f and "
            f"r̃_f ≤ r̃ ≤ 4 r̃_f): {_f(a.get('S2_slope_small'), '.2f')} and {_f(a.get('S2_slope_large'), '.2f')}. The "
            f"longitudinal ⟨(δv·r̂)²⟩ (from up to 20,000 random pairs per bin; the projection is not a sum of "
            f"per-particle weights) has slopes {_f(a.get('S2L_slope_small'), '.2f')} and "
            f"{_f(a.get('S2L_slope_large'), '.2f')}; for a power law r^s isotropy gives ⟨|δv|²⟩ = (2 + s) ⟨(δv·r̂)²⟩, "
            f"so the two curves should be parallel.")


def forced_forcing_field(main):
    a = main.attrs
    return (f"The forcing acceleration F (6.1.7) of one half step of the main run (thesis Fig. 6.2: the whole "
            f"domain coloured by |F| and a close-up of the vectors; the thesis gives no numbers). Ours at t = "
            f"{_f(a.get('pressure_time'), 'g')}: ⟨|F|²⟩ = {_f(a.get('forcing_field_mean_square'))} over the fluid, "
            f"against {_f(a.get('forcing_mean_square'))} for every amplitude at its stationary A² (the amplitudes "
            f"fluctuate, so one snapshot differs from the mean).")


def forced_periodic_energy(runs):
    per = [(n, s) for n, s in runs if int(s.attrs.get("periodic", 0))]
    walls = [(n, s) for n, s in runs if not int(s.attrs.get("periodic", 0))]
    if not per:
        return ""
    parts = [f"Kinetic energy of the periodic box beside the walled runs (cf. Fig. 6.28, which the thesis calls "
             f"'normalised' without a normaliser; raw E here). Thesis (300², to t ≈ 210): the periodic energy grows "
             f"much faster than the walled one, with {L['ch6_periodic_kink']} and {L['ch6_periodic_steady']}."]
    for name, s in per + walls:
        tc = min(float(s.attrs["t_end"]), float(per[0][1].attrs["t_end"]))
        parts.append(f"{name}: E({tc:g}) = {_energy_at(s, tc):.3g}.")
    t_end = float(per[0][1].attrs["t_end"])
    if t_end < L["ch6_periodic_kink"].value:
        parts.append(f"Our periodic run ends at t = {t_end:g}, before the kink and the steady state: only the "
                     f"growth rates compare.")
    return " ".join(parts)


def forced_table(runs):
    radius = float(runs[0][1].attrs.get("vorticity_radius_over_dp", float("nan"))) if runs else float("nan")
    return ("Table 6.1: effective viscosity ν_eff = (⟨f_F·v⟩ − ⟨f·v⟩)/⟨ω²⟩ (6.4.5) and the spatial averages per unit "
            "mass. Window means are exact time averages from the cumulative energies (⟨f·v⟩ = ΔE/Δt, ⟨f_F·v⟩ = ΔE_F/Δt,"
            " ⟨f_v·v⟩ from the dissipation, ⟨f_p·v⟩ the rest, which is the elastic exchange); ± is the standard "
            "deviation of the samples in the window (diagnostic steps for the powers, snapshots for ⟨ω²⟩ and ν_eff). "
            f"⟨ω²⟩ is the least-squares vorticity (5.3.1) fitted over {radius:.2g} Δp in every run (2h at h/Δp = 1.95, so "
            "that runs of other h/Δp compare), which biases it low and ν_eff high; at these resolutions most of the "
            "enstrophy sits within a few particle spacings, so ⟨ω²⟩ depends strongly on that radius and ν_eff/ν is an "
            "order of magnitude, while ratios between runs at one resolution compare (the kernel sweep's caption). "
            "The estimator's transfer T is measured on each run's own positions: fields of the forcing's shape "
            "(the shell 7 ≤ |k| ≤ 9, whose curl is known exactly) go through the same fit at three window snapshots, "
            "and T = ⟨ω_fit²⟩/⟨ω²⟩ (analysis.forced_viscosity.vorticity_transfer); the corrected columns are "
            "⟨ω²⟩/T and "
            "ν_eff T (± the window scatter and T's in quadrature), exact for a flow whose enstrophy sits in the "
            "forcing shell and too small a correction for one with enstrophy above it. 'viscous power / ⟨ω²⟩ "
            "corrected' is −⟨f_v·v⟩/(⟨ω²⟩/T), ν_eff from the viscous term alone; in the periodic box ⟨ω²⟩ is also "
            "taken from the velocity's Fourier transform (4.5.2), (2/M) Σ (π|k|/L)² E_k up to |k| = n/4, an "
            "estimator without the fit's smoothing. The thesis' ν_eff is also "
            "computed from its own columns, (⟨f_F·v⟩ − ⟨f·v⟩)/⟨ω²⟩, and 'power / thesis power' is our ⟨f_F·v⟩ "
            "over its row's: a comparison of ν_eff, E or r is like for like only where it is near 1. Each "
            "run is set beside the thesis row of its kernel and boundary (column 'thesis row': cubic spline, modified "
            "= tuned cubic q0 = 0.5, Wendland walls or periodic); runs shorter than the window use what of it they "
            "reach (column 'window'). The thesis' cubic-spline rows only add up with ν = 3e-4, not the 5e-4 the text "
            "states, so ν_eff is shown absolute too. Uncertainties of the means ('± s.e.') are standard errors "
            "from the window's five blocks (the spread of ν_eff block by block, over √5; T's own error in "
            "quadrature for the corrected value); a verdict says 'reproduced' only when the thesis' value, from its "
            "own columns, lies within 2 s.e. of ours (the thesis gives no error of its means). The main row also "
            "carries the resolution ladder: the corrected ν_eff of the largest n with the same window (rungs whose "
            f"transfer T is below {LADDER_MIN_TRANSFER:g} are left out: the correction is exact only for enstrophy "
            "in the forcing shell, and at T ≪ 1 the smaller scales, damped even more, dominate) and, with three "
            "rungs or more, its weighted fit ν_eff = a + b/n evaluated at the thesis' 300² (± the fit's "
            "error, scaled by the reduced χ² when above 1), and it splits its fitted ν_eff over the thesis' (from "
            "its columns) into measured factors: the estimator 1/T, resolution (its corrected ν_eff over the "
            "largest rung's) and the remainder at that rung and at 300² (the power, the third cause, is matched "
            "where 'power / thesis power' is near 1). Every other row is moved to 300² along the main ladder's line, "
            "its own corrected ν_eff × f(300)/f(n) at its n: an assumption named in its cell (that its kernel or "
            "boundary converges as the main run does), with no value where its own T is below the bound. The power bound ⟨|F|²⟩τ of the forcing as "
            "stated is beside the measured mean power (the bound holds for the zero-mean part of the walk only: the "
            "printed Gaussian phase adds a steady pattern whose strength grows as Δt^(−1/2); the sphmix preset draws "
            "a zero-mean phase); r = ΔE/ΔE_F over the cascade window (thesis periodic: "
            f"{L['ch6_r_periodic']}; Tran & Bowman {L['tran_bowman_r']}). The last columns are the ledger's "
            "non-physical terms over the forcing input: the energy shifting changed (+ a source, − a sink) and "
            "the energy a density fix removed (re-initialisation or the mean-density constraint), which ν_eff would "
            "otherwise count as viscosity; the residual closes by construction for every booked term and tests the "
            "pressure–continuity pair's time discretisation only.")


def _energy_at(summary, t):
    import numpy as np

    return float(np.interp(t, summary["time"].values, summary["kinetic_energy"].values))


SWEEP_THESIS = {
    "sound_speed": lambda: (f"Thesis (300², Δt = h/(100 v_m) for every c): a higher sound speed weakens the inverse "
                            f"cascade, {L['ch6_cs_none']}; E(60) {L['ch6_cs_E60']}, against {L['ch6_E_t60']} in the "
                            f"main run at Δt = h/(25 v_m); Fig. 6.14: {L['ch6_cs_vort']}."),
    "resolution": lambda: (f"Thesis (spectra at t = 19.2 scaled to overlap): the spectrum leaves k⁻³ at "
                           f"{L['ch6_res_dev_300']} and {L['ch6_res_dev_1000']}."),
    "h_over_dp": lambda: (f"Thesis (300², to t = 60): {L['ch6_hdp4_gain']}; {L['ch6_hdp13_E']}; Fig. 6.18: "
                          f"{L['ch6_hdp13_vort']}; Fig. 6.19: {L['ch6_hdp4_pv']}."),
    "viscosity": lambda: (f"Thesis: {L['ch6_visc_monaghan']}; {L['ch6_visc_cleary']} (Cleary taken literally, which "
                          f"is 1.24 times as viscous as its calibration to ν: the run here uses cleary_literal)."),
    "kernel": lambda: (f"Thesis (Table 6.1, 300², 20 < t < 50): ν_eff/ν = {L['t61_nu_ratio_cubic']} with the cubic "
                       f"spline, {L['t61_nu_ratio_tuned']} with the modified (tuned, q0 = 0.5) cubic and "
                       f"{L['t61_nu_ratio_walls']} with the Wendland kernel; the rows are in the table below."),
    "smoothing_length": lambda: (f"Thesis (Sec. 6.3.5, 300², to t = 60): the same kinetic energy with a variable h "
                                 f"(2.8.1) as with a constant one, and a slow mass loss with variable h, "
                                 f"{L['ch6_vh_rho']}; panel (c) shows ⟨ρ⟩ instead of spectra."),
}


def _kernel_ratio(s, runs):
    """A run's nu_eff/nu over that of the Wendland run of the same sweep (resolution and window cancel), beside
    the same ratio of Table 6.1's rows."""
    from ..forced_tables import thesis_own_nu_eff, thesis_row

    ref = next((r for _, r in runs if r.attrs.get("kernel") == "wendland_c2"), None)
    row = thesis_row(s.attrs)
    if ref is None or row not in ("cubic", "tuned"):
        return ""
    ours = float(s.attrs.get("nu_eff_mean", float("nan"))) / float(ref.attrs.get("nu_eff_mean", float("nan")))
    thesis = thesis_own_nu_eff(row) / thesis_own_nu_eff("walls")
    return f", {ours:.2g} times the Wendland run's ν_eff (thesis, from its own columns: {thesis:.2g})"


def forced_sweep(sweep, runs):
    """Caption of one sweep figure: the thesis' finding, then ours at the runs' common end time."""
    from analysis.forced_spectra import departure_wavenumber

    if sweep == "smoothing":
        return forced_smoothing(runs)
    tc = min(float(s.attrs["t_end"]) for _, s in runs)
    ours = []
    for name, s in runs:
        text = f"{name}: E({tc:g}) = {_energy_at(s, tc):.3g}"
        if sweep == "resolution":
            import numpy as np

            times = np.asarray(s["spectrum_time"].values, float)
            i = int(np.argmin(np.abs(times - tc)))
            kd = departure_wavenumber(np.asarray(s["spectrum_E"].values[i], float)) / 8
            n = int(s.attrs["n_side"])
            text += (f", leaves k⁻³ at k̃ = {kd:.3g} ({n / (8 * kd):.3g} Δp)" if isfinite(kd)
                     else ", does not leave k⁻³ by a factor 2 within its range")
        if sweep == "kernel":
            text += f", ν_eff/ν = {_f(s.attrs.get('nu_eff_over_nu'), '.3g')} ({s.attrs.get('kernel', '?')})"
            text += _kernel_ratio(s, runs)
        if sweep == "smoothing_length":
            text += density_drift_text(s)
        ours.append(text)
    if sweep == "sound_speed":
        ours += time_step_pairs(runs)
    why = (" In a closed box of fixed mass and area ⟨ρ⟩ would stay put if the continuity density kept the volume; it "
           "follows instead the kernel sum (2.5.3) of the particles' positions, whose mean rises as the flow "
           "disorders the starting lattice (a disordered set has a larger mean kernel sum than a lattice), so the "
           "rise measures disorder at the particle scale, not mass. The kernel sum above is computed at the "
           "snapshot positions (analysis.forced_density.mean_kernel_sum)."
           if sweep == "smoothing_length" else "")
    return (f"{SWEEP_THESIS[sweep]()} Ours, each run to its own end, compared at t = {tc:g}: " + "; ".join(ours)
            + (("." + why) if why else "")
            + ("" if sweep == "smoothing_length" else
               ". The spectra (c) are the Parseval E(k) at the snapshot nearest that time")
            + ("; (d) the viscous-power co-spectra −P_v(k) of the runs that stored their accelerations"
               if sweep != "smoothing_length" and any("spectrum_viscous" in s for _, s in runs) else "")
            + ". The bottom row is each run's vorticity (clipped at ±10) at its field time nearest that time (cf. "
              "Figs. 6.14, 6.18; the field times are forced.figure_times and each run's end).")


def time_step_pairs(runs):
    """Runs with the same n and sound speed but steps at least twice apart: E at the pair's common end time, the
    short step's over the long one's, the measured counterpart of the thesis' 'E(60) ~ 700 at h/(25 v_m), ~ 1300
    at h/(100 v_m)' (which is like for like when both runs reach t = 60)."""
    def dt(s):
        return float(s.attrs["t_end"]) / max(int(s.attrs["n_steps"]), 1)

    out = []
    for i, (na, a) in enumerate(runs):
        for nb, b in runs[i + 1:]:
            same = (int(a.attrs["n_side"]) == int(b.attrs["n_side"])
                    and abs(float(a.attrs["sound_speed"]) / float(b.attrs["sound_speed"]) - 1) < 1e-6)
            if not same or max(dt(a), dt(b)) < 2 * min(dt(a), dt(b)):
                continue
            (nl, long_), (ns, short) = sorted(((na, a), (nb, b)), key=lambda r: -dt(r[1]))
            tc = min(float(a.attrs["t_end"]), float(b.attrs["t_end"]))
            el, es = _energy_at(long_, tc), _energy_at(short, tc)
            out.append(f"time-step pair {nl} → {ns} (Δt × {dt(short) / dt(long_):.2g}, same c): E({tc:g}) "
                       f"{el:.3g} → {es:.3g} ({100 * (es / el - 1):+.0f} %; the thesis' pair at t = 60: "
                       f"{100 * (L['ch6_cs_E60'].value / L['ch6_E_t60'].value - 1):+.0f} %)")
    return out


def density_drift_text(s):
    """A run's rise of the mean continuity density beside the rise of the mean kernel sum of the same positions,
    and what of the rise was there by t = 5 (saturation)."""
    import numpy as np

    rho, t = np.asarray(s["mean_density"].values, float), np.asarray(s["time"].values, float)
    text = f", ⟨ρ⟩ {rho[0]:.6g} → {rho[-1]:.6g} ({100 * (rho[-1] / rho[0] - 1):+.2f} %"
    if t[-1] > 5.0 and rho[-1] != rho[0]:
        text += f"; {100 * (np.interp(5.0, t, rho) - rho[0]) / (rho[-1] - rho[0]):.0f} % of it by t = 5"
    text += ")"
    if "kernel_sum_rise" in s.attrs:
        text += (f", the mean kernel sum of its snapshot positions {100 * float(s.attrs['kernel_sum_rise']):+.2f} % "
                 f"(continuity density at the same snapshots {100 * float(s.attrs['continuity_density_rise']):+.2f} %)")
    return text


def smoothing_overlay_text(runs):
    """Fig. 6.25: the largest kinetic-energy difference of each run pair that differs only by the smoothing."""
    from ..forced_sweep_figures import smoothing_difference, smoothing_pairs

    text = ("The last panel overlays the kinetic energy with and without smoothing (cf. Fig. 6.25); thesis (300², "
            "none against every 50 steps): the differences are minor, 'the addition of density smoothing does not "
            "change the simulation significantly', and the spectra agree.")
    pairs = smoothing_pairs(runs)
    if not pairs:
        return text + " No two runs of this sweep differ only by the smoothing, so it shows every run's E."
    ours = []
    for (n0, s0), (n1, s1) in pairs:
        d = smoothing_difference(s0, s1)
        ours.append(f"{n1} against {n0}: the largest |ΔE| over 0 ≤ t ≤ {d['t_common']:g} is {100 * d['rel']:.2g} % of "
                    f"{n0}'s largest E ({d['e_max']:.3g}), at t = {d['t']:.3g}")
    return text + " Ours: " + "; ".join(ours) + "."


def forced_smoothing(runs):
    """Caption of the density-smoothing figure: the thesis' findings, then each run's split of the forcing input."""
    parts = [f"Energy budgets with and without the Shepard density re-initialisation (6.3.4) every 50 steps (cf. "
             f"Figs. 6.21–6.25). Thesis (150², τ = 1, ρ0 = ρ, ν = 3e-4): the kinetic energy saturates at "
             f"{L['ch6_smooth_sat']} in all three runs; with smoothing and viscosity the input is split equally "
             f"between elastic energy (removed by the smoothing) and viscosity; at the main parameters smoothing "
             f"removes {L['ch6_smooth_loss']}."]
    for name, s in runs:
        ef = float(s["forcing_energy"].values[-1])
        if not ef:
            continue
        share = {k: float(s[v].values[-1]) / ef for k, v in (("D", "viscous_energy"), ("S", "smoothing_energy"),
                                                              ("E", "kinetic_energy"))}
        parts.append(f"{name}: max E = {float(s['kinetic_energy'].max()):.3g}; of the input E_F = {ef:.3g} by "
                     f"t = {float(s.attrs['t_end']):g}, {100 * share['D']:.0f} % went to viscosity, "
                     f"{100 * share['S']:.0f} % to smoothing, {100 * share['E']:.0f} % is kinetic.")
    parts.append(smoothing_overlay_text(runs))
    literal = [(name, float(s["kinetic_energy"].max())) for name, s in runs if forcing_reading(s.attrs) == "literal"]
    if literal:
        parts.append(f"Deviation: {', '.join(n for n, _ in literal)} take the forcing as printed (forcing_length: "
                     f"half_width, a quarter of our reading's power): with τ = 1 and our width reading these runs "
                     f"cross the 10 % density guard by t ≈ 0.6 at 48², and with the printed forcing their kinetic "
                     f"energy reaches max E = {max(e for _, e in literal):.3g} (thesis {L['ch6_smooth_sat']}).")
    return " ".join(parts)


def forced_periodic(runs, which):
    """Captions of the periodic run's figures (thesis Figs. 6.27, 6.29)."""
    per = next((s for _, s in runs if int(s.attrs.get("periodic", 0))), None)
    if per is None:
        return ""
    a = per.attrs
    if which == "vorticity":
        return (f"Vorticity of the periodic box (cf. Fig. 6.27), clipped at ±10: thesis: eddies grow to t ≈ 15 and "
                f"level off at t ≈ 30, elongated 'grain', a dipole from t ≈ 70 (like-signed eddies gathering and "
                f"large roughly circular structures in the speed |v| of its panels (g)–(i)), formed by t ≈ 100. Ours "
                f"runs to t = {float(a['t_end']):g} at {int(a['n_side'])}²." + speed_text(per))
    return (f"Kinetic-energy spectra of the periodic box (cf. Fig. 6.29; no window): thesis: k⁻³ by t = 6.6, "
            f"k^−5/3 below k̃ = 1 by t = 202, no condensation into k = 1; r = {L['ch6_r_periodic']}. Ours: r = "
            f"{_f(a.get('cascade_r'))} over {_f(a.get('cascade_t0'), 'g')} < t < {_f(a.get('cascade_t1'), 'g')}. "
            + forced_spectra(per).split(". ", 1)[1])


def pressure_closeup_text(main):
    """Fig. 6.9(b, c): the close-up square and the pressure acceleration's numbers (forced_spectra_figures)."""
    import yaml

    from ..forced_spectra_figures import (CORE_SMOOTHING, NEIGHBOUR_SPACINGS, pressure_acceleration_stats,
                                          pressure_region)

    r = pressure_region(main)
    where = (f"centred on ({r['xc']:.2f}, {r['yc']:.2f}), the lowest pressure averaged over {CORE_SMOOTHING:g} Δp "
             f"({r['p_core']:.3g} against the mean {r['p_mean']:.3g}), where a low-pressure vortex core would sit"
             if r["centre"] == "core" else "centred on the box centre (no square of that width fits off the walls)")
    text = (f" (b) Close-up of the pressure in the dashed square, {r['spacings']:.3g} Δp wide, {where}; thesis: the "
            f"pressure is quite variable between close particles. (c) The SPH pressure acceleration −∇P/ρ (Section "
            f"2.5.2) over the same square; thesis: the noisy pressure gives a large variation in the direction and strength of "
            f"−∇P/ρ between neighbours, likely behind the velocity fluctuations of the spectra.")
    st = pressure_acceleration_stats(main, r)
    if st is None:
        return text + " This run stored no accelerations (snapshot_accelerations: false), so (c) is empty."
    cfg = yaml.safe_load(main.attrs.get("config", "")) or {}
    clump = float(cfg.get("anticlump", 0.0) or 0.0)
    return text + (" Ours is a − a_v − a_F of the snapshot's last half step (the stored total, viscous and forcing "
                   "accelerations)" + (f", which includes the anti-clumping term (anticlump = {clump:g})" if clump
                                        else "; the run has no anti-clumping term") +
                   f": RMS |∇P/ρ| = {st['rms']:.3g} over the fluid and {st['rms_region']:.3g} in the square, against "
                   f"RMS |F| = {_f(st['rms_forcing'])} of the forcing; neighbours closer than "
                   f"{NEIGHBOUR_SPACINGS:g} Δp differ in direction by a median {st['median_angle']:.0f}° (0° for a smooth field, 90° for an "
                   f"uncorrelated one) and in magnitude by a median {100 * st['median_strength']:.0f} % of their mean.")


def forced_pressure(main):
    a = main.attrs
    n = int(a["n_side"])
    return (f"(a) The pressure field at t = {_f(a.get('pressure_time'), 'g')} (thesis Fig. 6.9 at t = 37.7: low-pressure "
            f"vortex cores and small-scale fluctuations, {L['ch6_P_jump']}); ours: 95 % of the neighbour pairs "
            f"(closer than 1.5 Δp) differ by less than {_f(a.get('pressure_jump_p95'), '.3g')}, and "
            f"{100 * float(a.get('pressure_jump_above_1000', float('nan'))):.2g} % by more than 1000."
            + pressure_closeup_text(main) +
            f" (d) The pressure spectrum, the shell mean of |F[P − ⟨P⟩]| (Hann window in the walled box), averaged as "
            f"the late energy spectrum; thesis (Fig. 6.10): near k^−7/3 and k^−5 (Jun 2006) around the forcing, a rise "
            f"above {L['ch6_P_rise']}, which at {n}² is k̃ = {n / 10.7 / 8:.2g}."
            + (f" Ours: slope {_f(a['slope_pressure_cascade'], '.2f')} over 1 ≤ k̃ ≤ "
               f"{max(float(a['slope_noise_k_tilde']), 2.0):.2g} and {_f(a['slope_pressure_noise'], '.2f')} above."
               if "slope_pressure_cascade" in a else ""))


def forced_viscous_power(main):
    a = main.attrs
    return (f"Kinetic-energy spectrum and viscous-power co-spectrum −P_v(k) (its shells sum to the viscous dissipation "
            f"rate; the main run stores the viscous accelerations in its snapshots), averaged around the last spectrum "
            f"time (cf. Fig. 6.8). Thesis: P_v follows k⁻¹ up to k̃ = 4.5 (8.3 Δp) and rises as "
            f"k^{L['ch6_Pv_slope'].value:g} above, where the excess velocity fluctuations dissipate. Ours: slope "
            f"{_f(a.get('viscous_slope_cascade'), '.2f')} over 1 ≤ k̃ ≤ {_f(a.get('noise_k_tilde'), '.2g')} (8.3 Δp at "
            f"{int(a['n_side'])}²) and {_f(a.get('viscous_slope_noise'), '.2f')} above.")


def forced_exit_time(main):
    a = main.attrs
    if "exit_pairs_total" not in a:
        return "The main run kept no tracks (forced.tracks.start is after its end), so there are no exit times."
    return (f"Mean exit time ⟨T⟩ for a pair to separate from r̃0 to p r̃0, p = 1.2 (cf. Fig. 6.12), from "
            f"{int(a['exit_pairs_total']):,} pairs stratified in log r̃0, both particles starting in |x|, |y| ≤ 0.75, "
            f"frames over {float(a['exit_t0']):.3g} ≤ t ≤ {float(a['exit_t1']):.3g} ({int(a['exit_frames'])} frames; "
            f"{int(a['exit_censored_total']):,} pairs never reached p r̃0 and are left out). λ from (6.2.5); T = ln p / λ, "
            f"not the printed ln p / (2λ) of (6.2.6), whose own derivation gives ln p / λ (only the level changes). "
            f"Thesis ({L['ch6_T_pairs']} pairs, 22.1 ≤ t ≤ 24.3): a bend at {L['ch6_T_bend']} instead of the forcing "
            f"scale 37.5, ⟨T⟩ ∝ r̃^{L['ch6_T_small']} below, r̃^2/3 above up to r̃ ≈ 100 (Rivera & Ecke: constant, "
            f"then r̃^{L['rivera_ecke_T']}). Ours: slopes {_f(a.get('exit_slope_small'), '.2f')} over 1 ≤ r̃ ≤ r̃_f and "
            f"{_f(a.get('exit_slope_large'), '.2f')} above.")


def _spinning_numbers(name, s):
    a = s.attrs
    return (f"{name} ({a.get('method', '?')}, {int(a['n_side'])}², {a.get('frame', '?')} frame, to t̃ = "
            f"{float(a['t_tilde_end']):.2g}; window {float(a['window_t0']):.2g} ≤ t̃ ≤ {float(a['window_t1']):.2g}): "
            f"δ = π δ_s = {_f(a.get('boundary_layer'))}, max |ω| away from the walls {_f(a.get('omega_max_lo'))}–"
            f"{_f(a.get('omega_max_hi'))} (mean {_f(a.get('omega_max_window'))}), strong vortices' radius "
            f"{_f(a.get('vortex_radius_window'))} and peak {_f(a.get('vortex_peak_window'))}, RMS vorticity "
            f"{_f(a.get('omega_rms_window'))}")


def spinning(runs, which):
    """Captions of the oscillating box (Section 6.6): the vorticity fields and the measures."""
    if not runs:
        return ""
    main = runs[0][1].attrs
    if which == "vorticity":
        return (f"Lab-frame vorticity of the oscillating box (cf. Fig. 6.30; Ω = {L['ch6_spin_A']} sin t, Re = "
                f"{L['ch6_spin_re']}), solved in the frame of the box (walls at rest, Coriolis, centrifugal and "
                f"Euler accelerations, their work booked in the ledger) and turned back into the lab; "
                f"ω_lab = ω_box + 2Ω. Thesis: after t̃ = 1 a strong negative boundary layer on all four walls, "
                f"rolled up at the corners; the interior dies away by t̃ ≈ 7. The initial field is chapter 5's at "
                f"RMS speed A L/4 (the thesis does not give its amplitude).")
    stokes = float(main.get("stokes_length_over_dp", float("nan")))
    parts = [f"Thesis (Sec. 6.6): wall layers {L['ch6_spin_delta']} against {L['ch6_spin_delta_pred']}; corner "
             f"vortices {L['ch6_spin_r']} against {L['ch6_spin_r_pred']}; {L['ch6_spin_wmax']} against Wells et "
             f"al.'s {L['wells_wmax']} and {L['ch6_spin_wmax_pred']}; {L['ch6_spin_wmean']} against Wells' "
             f"{L['wells_wmean']}. (6.6.4) as printed, |ω_max|/A ≈ 0.29 √(Re F), gives "
             f"{_f(main.get('predicted_omega_max'))} here; the thesis' 22.9 leaves out the factor A. The thesis' "
             f"dimensionless frequency 'F = f/A = 1.25' is not f/A of its own A = 0.75, f = 1 (1.33); its (6.6.2) and "
             f"(6.6.3) values use 1.25, ours use f/A = {_f(main.get('spin_F'))}: δ = "
             f"{_f(main.get('predicted_boundary_layer'))}, r = {_f(main.get('predicted_vortex_radius'))}."]
    parts += [_spinning_numbers(n, s) + "." for n, s in runs]
    parts.append(f"Definitions (analysis.spinning): δ is π times the e-folding length of the RMS over the window of "
                 f"the wall-averaged lab vorticity (Kundu's thickness of a Stokes layer, which (6.6.2) estimates); the "
                 f"strong vortices are the regions above half the snapshot's largest |ω| away from the walls, r = "
                 f"√(2 A_half/π) for a parabolic vortex; the thesis' 'average vortex amplitude' has no stated "
                 f"definition, so the RMS vorticity is given instead. At {int(main['n_side'])}² the Stokes length "
                 f"√(2ν/f) is {stokes:.2g} particle spacings: the layer is under-resolved and as thick as the kernel "
                 f"(2h = {2 * float(main['h']):.3g}) makes it.")
    return " ".join(parts)
