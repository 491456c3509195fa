"""Chapter-6 figure builders: run summaries of analysis.forced_summary.run_summary in, matplotlib Figures out.

``runs`` is a list of (name, summary Dataset) with the main run first. Every figure draws the thesis' numbers
(analysis.literature) beside ours: reference lines or markers labelled "thesis".
"""
from __future__ import annotations

import numpy as np
from matplotlib.patches import Rectangle

from analysis.forced_spectra import FORCING_K
from analysis.literature import LITERATURE as L

from .style import PANEL_2x2, SINGLE, WIDE, new_figure, panel_grid, variant_styles


def _styles(runs):
    return variant_styles([name for name, _ in runs])


def _label(name, s):
    return f"{name} ({s.attrs.get('n_side', '?')}², {s.attrs.get('method', '?')})"


def _t(s):
    return np.asarray(s["time"].values, float)


def forced_power(runs):
    """Fig. 6.3: (a) forcing power per unit mass <f_F.v>(t) with the run's bound <|F|^2> tau and Table 6.1's
    mean; (b) cumulative forcing energy E_F(t)."""
    fig, ax = new_figure(WIDE, 1, 2)
    st = _styles(runs)
    for name, s in runs:
        t = _t(s)
        ax[0, 0].plot(t, s["forcing_power"].values, lw=0.5, alpha=0.7, color=st[name]["color"], label=_label(name, s))
        ax[0, 1].plot(t, s["forcing_energy"].values, color=st[name]["color"], label=_label(name, s))
    s0 = runs[0][1]
    bound = float(s0.attrs.get("forcing_power_bound", np.nan))
    ax[0, 0].axhline(bound, color="k", ls="--", lw=1, label=f"bound ⟨|F|²⟩τ = {bound:.3f}")
    thesis = L["t61_fFv_walls"].value
    ax[0, 0].axhline(thesis, color="0.4", ls=":", lw=1.2, label=f"thesis ⟨f_F·v⟩ = {thesis:g} (Table 6.1)")
    ax[0, 0].set(xlabel="t", ylabel="⟨f_F · v⟩ per unit mass", title="(a) forcing power")
    lo, hi = ax[0, 0].get_ylim()
    ax[0, 0].set_ylim(lo, hi + 0.45 * (hi - lo))  # room for the legend above the series
    t_end = float(_t(s0)[-1])
    tt = np.array([0.0, t_end])
    ax[0, 1].plot(tt, thesis * float(s0.attrs["fluid_mass"]) * tt, color="0.4", ls=":", lw=1.2,
                  label="thesis mean power × M t")
    ax[0, 1].set(xlabel="t", ylabel="E_F", title="(b) cumulative forcing energy")
    for a in ax[0]:
        a.legend(loc="best")
    return fig


EARLY_T = 3.0  # Fig. 6.5(a): the energies over 0 < t < 3


def early_window(s, t_early=EARLY_T):
    """(t1, t0) of Fig. 6.5(a)'s numbers: t1 = min(3, t_end), and the last third of it [t0, t1]."""
    t1 = min(t_early, float(_t(s)[-1]))
    return t1, t1 - t1 / 3.0


def forced_energy(runs, t_early=EARLY_T):
    """Fig. 6.5: (a) kinetic, elastic, forcing input E_F and viscous D over 0 < t < 3; (b) forcing in, viscous out
    and the ledger's residual; (c) kinetic and elastic energy over the whole run."""
    from matplotlib.lines import Line2D

    fig, ax = new_figure((14.0, 4.2), 1, 3, layout="constrained")
    st = _styles(runs)
    qty = (("kinetic_energy", "kinetic E", "-"), ("elastic_energy", "elastic", ":"),
           ("forcing_energy", "forcing E_F", "--"), ("viscous_energy", "viscous D", "-."))
    for name, s in runs:
        t, c = _t(s), st[name]["color"]
        early = t <= t_early + 1e-9
        for var, _, ls in qty:
            ax[0, 0].plot(t[early], np.asarray(s[var].values, float)[early], color=c, ls=ls)
        ax[0, 2].plot(t, s["kinetic_energy"].values, color=c, label=f"{_label(name, s)}: kinetic")
        ax[0, 2].plot(t, s["elastic_energy"].values, color=c, ls="--", lw=1, label="elastic")
        ax[0, 1].plot(t, s["forcing_energy"].values, color=c, label=f"{name}: forcing E_F")
        ax[0, 1].plot(t, s["viscous_energy"].values, color=c, ls="--", label=f"{name}: viscous D")
        ax[0, 1].plot(t, 100 * np.asarray(s["energy_residual"].values), color=c, ls=":", label=f"{name}: residual × 100")
    handles = [Line2D([], [], color="k", ls=ls, label=lab) for _, lab, ls in qty]
    handles += [Line2D([], [], color=st[name]["color"], label=name) for name, _ in runs] if len(runs) > 1 else []
    ax[0, 0].legend(handles=handles, loc="upper left", fontsize=7)
    ax[0, 0].set(xlabel="t", ylabel="energy", xlim=(0, min(t_early, max(float(_t(s)[-1]) for _, s in runs))),
                 title=f"(a) early times, 0 < t < {t_early:g} (cf. Fig. 6.5a)")
    ax[0, 2].axhline(L["ch6_E_steady"].value, color="0.4", ls=":", label=f"thesis E {L['ch6_E_steady']}")
    ax[0, 2].plot([60.0], [L["ch6_E_t60"].value], "k*", ms=9, label=f"thesis E(60) {L['ch6_E_t60']}")
    ax[0, 2].set(xlabel="t", ylabel="energy", title="(c) kinetic and elastic energy (cf. Fig. 6.5c)")
    ax[0, 1].set(xlabel="t", ylabel="energy", title="(b) forcing in, viscous out (cf. Fig. 6.5b)")
    lo, hi = ax[0, 2].get_ylim()
    ax[0, 2].set_ylim(lo, hi + 0.6 * (hi - lo))  # room for the legend above the thesis' line
    for a in ax[0, 1:]:
        a.legend(loc="upper left", fontsize=7)
    return fig


def forced_angular_momentum(runs):
    """Fig. 6.6: L~(t) in the thesis' normalisation sqrt(4 rho E) (solid) and the rigid rotation's (dashed), for
    the walled runs (a periodic box has no centre to turn about)."""
    fig, ax = new_figure(SINGLE)
    a = ax[0, 0]
    st = _styles(runs)
    for name, s in runs:
        if int(s.attrs.get("periodic", 0)):
            continue
        t = np.asarray(s["snapshot_time"].values, float)
        a.plot(t, s["L_tilde_thesis"].values, color=st[name]["color"], label=f"{_label(name, s)}, L/√(4ρE)")
        a.plot(t, s["L_tilde"].values, color=st[name]["color"], ls="--", lw=1, label="rigid-rotation normalisation")
    a.axhline(L["ch6_L_late"].value, color="0.4", ls=":", label=f"thesis {L['ch6_L_late']}")
    for sign in (1, -1):
        a.axhline(sign * L["molenaar_L"].value, color="0.7", ls="-.", lw=1,
                  label=f"Molenaar et al. {L['molenaar_L']}" if sign > 0 else None)
    a.set(xlabel="t", ylabel="L̃", ylim=(-1, 1), title="normalised angular momentum (cf. Fig. 6.6)")
    a.legend(loc="best", fontsize=7)
    return fig


SPEED_PANELS = 3  # Figs. 6.4 / 6.27 (g)-(i): |v| at the last three field times


def forced_vorticity(summary, clip=10.0, speed_panels=SPEED_PANELS):
    """Figs. 6.4 / 6.27: (a)-(f) vorticity (clipped at +-clip as the thesis) at the field times, and (g)-(i) the
    particle speed |v| at the last `speed_panels` of them, on one colour scale."""
    times = np.asarray(summary["field_time"].values, float)
    n = times.size
    ncols = min(n, 3)
    nrows = int(np.ceil(n / ncols))
    speed = list(range(n))[-speed_panels:] if "field_speed" in summary else []
    srows = int(np.ceil(len(speed) / ncols)) if speed else 0
    fig, ax = new_figure((3.2 * ncols + 0.6, 3.0 * (nrows + srows)), nrows + srows, ncols, layout="constrained")
    npart = int(summary.attrs.get("n_side", 100)) ** 2
    size = max(0.3, 4000.0 / npart)
    letters = iter("abcdefghijklmnopqrstuvwxyz")

    def frame(a, title):
        a.set(xlim=(-1, 1), ylim=(-1, 1), xticks=[], yticks=[], aspect="equal", title=title)
        a.spines[:].set_visible(True)
        a.grid(False)

    for i in range(nrows * ncols):
        a = ax[i // ncols, i % ncols]
        if i >= n:
            a.axis("off")
            continue
        x, y, w = (np.asarray(summary[k].values[i], float) for k in ("field_x", "field_y", "field_omega"))
        ok = np.isfinite(x)
        sc = a.scatter(x[ok], y[ok], c=np.clip(w[ok], -clip, clip), s=size, cmap="RdBu_r", vmin=-clip, vmax=clip,
                       linewidths=0, rasterized=True)
        frame(a, f"({next(letters)}) ω, t = {times[i]:.3g}")
    fig.colorbar(sc, ax=ax[:nrows].ravel().tolist(), shrink=0.8, label=f"vorticity ω (clipped at ±{clip:g})")
    if speed:
        sp = np.asarray(summary["field_speed"].values, float)[speed]
        top = float(np.nanmax(sp)) if np.any(np.isfinite(sp)) else 1.0
        for j, i in enumerate(speed):
            a = ax[nrows + j // ncols, j % ncols]
            x, y = (np.asarray(summary[k].values[i], float) for k in ("field_x", "field_y"))
            ok = np.isfinite(x)
            sc = a.scatter(x[ok], y[ok], c=sp[j][ok], s=size, cmap="viridis", vmin=0.0, vmax=top, linewidths=0,
                           rasterized=True)
            frame(a, f"({next(letters)}) |v|, t = {times[i]:.3g}")
        for j in range(len(speed), srows * ncols):
            ax[nrows + j // ncols, j % ncols].axis("off")
        fig.colorbar(sc, ax=ax[nrows:].ravel().tolist(), shrink=0.8, label="speed |v| (scene units, box [−1, 1]²)")
    return fig


def _power_line(ax, k0, k1, y0, p, kmax=np.inf, **kw):
    """y0 (k/k0)^p over k0..k1, cut at kmax (the data's range); nothing if the cut leaves no range."""
    k1 = min(k1, kmax)
    if k1 <= k0:
        return
    k = np.array([k0, k1])
    ax.plot(k, y0 * (k / k0) ** p, **kw)


def _k_ticks(ax, kmax):
    from matplotlib.ticker import FixedLocator, NullFormatter, NullLocator

    ticks = [t for t in (0.125, 0.25, 0.5, 1, 2, 4, 8) if t <= kmax * 1.01]
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.xaxis.set_major_formatter(lambda v, _: f"{v:g}")
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_minor_formatter(NullFormatter())


def forced_spectra(summary):
    """Fig. 6.7: the two readings of the 'kinetic energy spectrum' against k~ = k/8 at the spectrum times: the
    Parseval E(k) (left) and the literal shell mean of |F[1/2 m v^2]| that Section 6.2.4 describes (right), the
    late ones averaged over the summary's spectrum_average, with k^-5/3 and k^-3 lines."""
    fig, ax = new_figure(WIDE, 1, 2)
    k = np.asarray(summary["k"].values, float)
    kt = k / FORCING_K
    times = np.asarray(summary["spectrum_time"].values, float)
    avg = float(summary.attrs.get("spectrum_average", 0.0))
    st = variant_styles([f"{t:g}" for t in times])
    for j, (var, title) in enumerate((("E", "(a) E(k), Parseval"), ("literal", "(b) |F[½mv²]|, the thesis' text"))):
        a = ax[0, j]
        for i, t in enumerate(times):
            late = i == times.size - 1 and avg > 0
            y = np.asarray(summary[f"spectrum_{var}{'_avg' if late else ''}"].values[i], float)
            lab = f"t = {t:g}" + (f" (mean over {avg:g})" if late else "")
            a.loglog(kt[1:], y[1:], color=st[f"{t:g}"]["color"], label=lab)
        ref = np.asarray(summary[f"spectrum_{var}"].values[-1], float)
        y1 = ref[FORCING_K] if ref[FORCING_K] > 0 else np.nanmax(ref)
        top = kt[-1]
        _power_line(a, 1.0, 4.5, y1, -3.0, top, color="k", ls="--", lw=1, label="k⁻³")
        _power_line(a, 1.0, 4.5, y1, L["ch6_spectrum_slope"].value, top, color="0.5", ls=":", lw=1.2,
                    label=f"thesis {L['ch6_spectrum_slope']}")
        _power_line(a, 0.2, 1.0, y1 * 5 ** (5 / 3), -5 / 3, top, color="k", ls="-.", lw=1, label="k⁻⁵ᐟ³")
        if top >= 2.0:
            a.axvline(2.0, color="0.7", lw=0.8)
        _k_ticks(a, top)
        a.set(xlabel="k̃ = k/8", ylabel=var, title=title)
        a.legend(loc="lower left", fontsize=7)
    return fig


def forced_structure(summary):
    """Fig. 6.11: S2(r~) with the theory's r^2 and r^(2/3), the thesis' fitted 1.7 and 1.0, and our fits."""
    fig, ax = new_figure(SINGLE)
    a = ax[0, 0]
    r = np.asarray(summary["r_tilde"].values, float)
    s2 = np.asarray(summary["S2"].values, float)
    ok = np.isfinite(s2) & (s2 > 0)
    a.loglog(r[ok], s2[ok], "o-", ms=3, label=f"S2 at t = {summary.attrs.get('structure_time', float('nan')):g}")
    rf = float(summary.attrs["r_tilde_forcing"])
    a.axvline(rf, color="0.6", lw=0.8, label=f"r̃_f = {rf:.3g} (thesis 37.5 at 300²)")
    y_f = np.interp(rf, r[ok], s2[ok]) if np.any(ok) else 1.0
    for p0, p1, slope, style, label in (
            (2.0, rf, 2.0, "--", "r² (theory)"), (rf, 4 * rf, 2 / 3, "-.", "r^2/3 (theory)"),
            (2.0, rf, L["ch6_S2_small"].value, ":", f"thesis slope {L['ch6_S2_small']}"),
            (rf, 4 * rf, L["ch6_S2_large"].value, ":", f"thesis slope {L['ch6_S2_large']}")):
        rr = np.array([p0, p1])
        a.plot(rr, y_f * (rr / rf) ** slope, ls=style, color="0.3" if "theory" in label else "0.6", lw=1, label=label)
    if "S2_longitudinal" in summary:
        sl = np.asarray(summary["S2_longitudinal"].values, float)
        okl = np.isfinite(sl) & (sl > 0)
        a.loglog(r[okl], sl[okl], "s-", ms=2.5, color="C2", lw=0.8,
                 label=f"longitudinal ⟨(δv·r̂)²⟩ (slopes {summary.attrs.get('S2L_slope_small', np.nan):.2f} / "
                       f"{summary.attrs.get('S2L_slope_large', np.nan):.2f})")
    ours = (summary.attrs.get("S2_slope_small"), summary.attrs.get("S2_slope_large"))
    a.set(xlabel="r̃ = r/Δp", ylabel="⟨|δv|²⟩, ⟨(δv·r̂)²⟩",
          title=f"structure function (cf. Fig. 6.11); our slopes {ours[0]:.2f} / {ours[1]:.2f}")
    a.legend(loc="lower right", fontsize=7)
    return fig


SWEEP_TITLES = {"sound_speed": "sound speed (cf. Figs. 6.13, 6.15)", "smoothing": "density smoothing (cf. 6.21-6.25)",
                "resolution": "resolution (cf. Fig. 6.16)", "h_over_dp": "h/Δp (cf. Figs. 6.17, 6.19)",
                "viscosity": "viscosity form (cf. Fig. 6.20)", "kernel": "kernel (cf. Table 6.1)",
                "smoothing_length": "constant vs variable h (cf. Fig. 6.26a)"}


def common_time(runs):
    """The latest time every run of a sweep reached."""
    return min(float(s.attrs["t_end"]) for _, s in runs)


def spectrum_at(summary, t):
    """(k~, E(k)) of the summary's spectrum nearest time t."""
    times = np.asarray(summary["spectrum_time"].values, float)
    i = int(np.argmin(np.abs(times - t)))
    return (np.asarray(summary["k"].values, float) / FORCING_K,
            np.asarray(summary["spectrum_E"].values[i], float), float(times[i]))


def _field_at(summary, t):
    """(x, y, omega, time) of the summary's vorticity field nearest time t, or None."""
    if "field_time" not in summary.coords:
        return None
    times = np.asarray(summary["field_time"].values, float)
    i = int(np.argmin(np.abs(times - t)))
    x, y, w = (np.asarray(summary[k].values[i], float) for k in ("field_x", "field_y", "field_omega"))
    ok = np.isfinite(x)
    return x[ok], y[ok], w[ok], float(times[i])


def forced_sweep(sweep, runs, clip=10.0):
    """One Section 6.3 sweep: (a) E(t), (b) E_F(t), (c) E(k) at the runs' common end time (scaled to meet at the
    forcing scale for the resolution sweep, as the thesis' Fig. 6.16), (d) the viscous-power co-spectra where the
    runs stored their accelerations (Fig. 6.19), and below the vorticity of each run near that time (Figs. 6.14,
    6.18), with the thesis' numbers."""
    from matplotlib import pyplot as plt
    from matplotlib.gridspec import GridSpec

    from .style import apply_style

    apply_style()
    st = variant_styles([name for name, _ in runs])
    tc = common_time(runs)
    pv = [(n, s) for n, s in runs if "spectrum_viscous" in s]
    top = 4 if pv else 3
    ncols = max(top, len(runs))
    fig = plt.figure(figsize=(3.4 * ncols, 7.6))
    gs = GridSpec(2, ncols * top, figure=fig, height_ratios=[1.0, 0.95], hspace=0.35, wspace=4.0)
    span = ncols * top // top
    ax = np.array([[fig.add_subplot(gs[0, i * span:(i + 1) * span]) for i in range(3)]])
    if pv:
        d = fig.add_subplot(gs[0, 3 * span:4 * span])
        for name, s in pv:
            kt, _, ts = spectrum_at(s, tc)
            times = np.asarray(s["spectrum_time"].values, float)
            p_ = -np.asarray(s["spectrum_viscous"].values[int(np.argmin(np.abs(times - tc)))], float)
            ok = p_ > 0
            d.loglog(kt[ok], p_[ok], color=st[name]["color"], label=f"{name} (t = {ts:g})")
        d.set(xlabel="k̃ = k/8", ylabel="−P_v(k)", title="(d) viscous power (cf. Fig. 6.19)")
        _k_ticks(d, max(float(kt[-1]), 1.0))
        d.legend(loc="best", fontsize=7)
    sc = None
    width = ncols * top // max(len(runs), 1)
    for j, (name, s) in enumerate(runs):
        f = _field_at(s, tc)
        a = fig.add_subplot(gs[1, j * width:(j + 1) * width])
        a.set(xticks=[], yticks=[], aspect="equal", xlim=(-1, 1), ylim=(-1, 1))
        a.grid(False)
        if f is None:
            a.axis("off")
            continue
        x, y, w, tf = f
        sc = a.scatter(x, y, c=np.clip(w, -clip, clip), s=max(0.5, 40000.0 / max(x.size, 1)), cmap="RdBu_r",
                       vmin=-clip, vmax=clip, linewidths=0, rasterized=True)
        a.set_title(f"{name}, ω at t = {tf:.3g}", fontsize=8)
    if sc is not None:
        fig.colorbar(sc, ax=fig.axes[-len(runs):], shrink=0.8, label=f"ω (clipped ±{clip:g})")
    for name, s in runs:
        c = st[name]["color"]
        t = np.asarray(s["time"].values, float)
        ax[0, 0].plot(t, s["kinetic_energy"].values, color=c, label=name)
        ax[0, 1].plot(t, s["forcing_energy"].values, color=c, label=name)
        if sweep == "smoothing_length":  # Fig. 6.26(b): the mean density
            ax[0, 2].plot(t, s["mean_density"].values, color=c, label=name)
            continue
        kt, e, ts = spectrum_at(s, tc)
        if sweep == "resolution" and e[FORCING_K] > 0:
            e = e / e[FORCING_K]
        ax[0, 2].loglog(kt[1:], e[1:], color=c, label=f"{name} (t = {ts:g})")
    if sweep == "viscosity":
        for key in ("ch6_visc_monaghan", "ch6_visc_cleary"):
            ax[0, 0].axhline(L[key].value, color="0.5", ls=":", lw=1)
            ax[0, 0].annotate(f"thesis {L[key]}", (0.02, L[key].value), xycoords=("axes fraction", "data"),
                              fontsize=7, va="bottom")
    if sweep == "h_over_dp":
        ax[0, 0].axhline(L["ch6_hdp13_E"].value, color="0.5", ls=":", lw=1, label=f"thesis: {L['ch6_hdp13_E']}")
    if sweep == "sound_speed" and tc >= 60:
        ax[0, 0].plot([60.0], [L["ch6_cs_E60"].value], "k*", ms=9, label=f"thesis {L['ch6_cs_E60']}")
    if sweep == "resolution":
        for key in ("ch6_res_dev_300", "ch6_res_dev_1000"):
            ax[0, 2].axvline(L[key].value, color="0.5", ls=":", lw=1)
            ax[0, 2].annotate(f"thesis {L[key]}", (L[key].value, 0.97), xycoords=("data", "axes fraction"),
                              fontsize=7, rotation=90, va="top", ha="right")
    if sweep == "kernel":
        for key, ls in (("t61_nu_ratio_cubic", ":"), ("t61_nu_ratio_tuned", "-."), ("t61_nu_ratio_walls", "--")):
            ax[0, 0].plot([], [], color="0.5", ls=ls, label=f"thesis ν_eff/ν {L[key]}")
    ax[0, 0].set(xlabel="t", ylabel="kinetic energy E", title=f"(a) {SWEEP_TITLES.get(sweep, sweep)}")
    ax[0, 1].set(xlabel="t", ylabel="forcing energy E_F", title="(b) cumulative forcing energy")
    if sweep == "smoothing_length":
        lo, hi = L["ch6_vh_rho"].value
        ax[0, 2].plot([0.0, 60.0], [lo, hi], "k:", lw=1, label=f"thesis variable h: {L['ch6_vh_rho']}")
        ax[0, 2].set(xlabel="t", ylabel="⟨ρ⟩ over the fluid", title="(c) mean density (cf. Fig. 6.26b)")
    else:
        kmax = min(float(s["k"].values[-1]) for _, s in runs) / FORCING_K
        ax[0, 2].set(xlabel="k̃ = k/8", ylabel="E(k)" + (" / E(k̃ = 1)" if sweep == "resolution" else ""),
                     title=f"(c) spectra at t ≈ {tc:g}")
        _k_ticks(ax[0, 2], max(kmax, 1.0))
    for a in ax[0]:
        a.legend(loc="best", fontsize=7)
    return fig


# config keys that set what a run records, not its physics: runs differing only in these and reinit_every are the
# with / without density smoothing pairs of Fig. 6.25
RECORDING_KEYS = ("t_end", "snapshot_times", "n_snapshots", "snapshot_accelerations", "tracks_every", "tracks_start",
                  "tracks_end", "tracks_particles", "diag_every", "checkpoint_interval", "max_steps")


def _physics(s):
    import yaml

    cfg = dict(yaml.safe_load(s.attrs.get("config", "")) or {})
    for k in RECORDING_KEYS:
        cfg.pop(k, None)
    return int(cfg.pop("reinit_every", 0) or 0), cfg


def smoothing_pairs(runs):
    """[((name, summary) without smoothing, (name, summary) with the Shepard re-initialisation)] of the runs whose
    solver configs differ only by reinit_every (and what they record); each run in at most one pair."""
    keyed = [(r, *_physics(r[1])) for r in runs]
    pairs, used = [], set()
    for r1, every1, cfg1 in keyed:
        if not every1:
            continue
        for r0, every0, cfg0 in keyed:
            if not every0 and r0[0] not in used and cfg0 == cfg1:
                pairs.append((r0, r1))
                used.add(r0[0])
                break
    return pairs


def smoothing_difference(s0, s1):
    """Largest |E_1(t) - E_0(t)| over the pair's common times (E_1 interpolated to run 0's times up to the earlier
    end), relative to run 0's largest E there: dict(rel, t, t_common, e_max)."""
    tc = min(float(_t(s0)[-1]), float(_t(s1)[-1]))
    t = _t(s0)
    keep = t <= tc + 1e-9
    t, e0 = t[keep], np.asarray(s0["kinetic_energy"].values, float)[keep]
    e1 = np.interp(t, _t(s1), np.asarray(s1["kinetic_energy"].values, float))
    d = np.abs(e1 - e0)
    k = int(np.argmax(d))
    e_max = float(np.max(e0))
    return {"rel": float(d[k]) / e_max if e_max > 0 else float("nan"), "t": float(t[k]), "t_common": tc,
            "e_max": e_max}


def forced_smoothing(runs):
    """Figs. 6.21-6.25: the energy budget of each run of the density-smoothing sweep (one panel each): kinetic,
    elastic, forcing input E_F, viscous dissipation D and the elastic energy the Shepard re-initialisation (6.3.4)
    removed, S; the last panel (Fig. 6.25) overlays the kinetic energy of the runs that differ only by the
    smoothing (every run's when no such pair is in the sweep)."""
    fig, axes = panel_grid(len(runs) + 1)
    for a, (name, s) in zip(axes, runs):
        t = np.asarray(s["time"].values, float)
        for var, label, style in (("kinetic_energy", "kinetic", "-"), ("elastic_energy", "elastic", "-"),
                                  ("forcing_energy", "forcing E_F", "--"), ("viscous_energy", "viscous D", "--"),
                                  ("smoothing_energy", "smoothing S", ":")):
            a.plot(t, s[var].values, ls=style, label=label)
        a.set(xlabel="t", ylabel="energy", title=name)
        a.legend(loc="upper left", fontsize=7)
    a = axes[-1]
    pairs = smoothing_pairs(runs)
    st = variant_styles([str(i) for i in range(max(len(pairs), len(runs)))])
    if pairs:
        for i, ((n0, s0), (n1, s1)) in enumerate(pairs):
            c = st[str(i)]["color"]
            rel = smoothing_difference(s0, s1)["rel"]
            a.plot(_t(s0), s0["kinetic_energy"].values, color=c, label=f"{n0}")
            a.plot(_t(s1), s1["kinetic_energy"].values, color=c, ls="--", label=f"{n1} (max |ΔE| {100 * rel:.2g} %)")
        title = "E without (solid) and with smoothing (dashed)"
    else:
        for i, (name, s) in enumerate(runs):
            a.plot(_t(s), s["kinetic_energy"].values, color=st[str(i)]["color"], label=name)
        title = "E of every run (no pair differs only by smoothing)"
    a.set(xlabel="t", ylabel="kinetic energy E", title=f"(cf. Fig. 6.25) {title}")
    a.legend(loc="upper left", fontsize=7)
    return fig


REGION_SPACINGS = 12.0  # Fig. 6.9(b, c): width of the close-up in particle spacings
CORE_SMOOTHING = 3.0  # the pressure averaged over this many spacings picks the low-pressure vortex core
NEIGHBOUR_SPACINGS = 1.5  # neighbour pairs: closer than this many spacings (as analysis.forced_pairs' pressure jumps)


def pressure_region(summary, spacings=REGION_SPACINGS, smooth=CORE_SMOOTHING):
    """The close-up square of Fig. 6.9(b, c), `spacings` particle spacings wide (at most half the box), centred on
    the lowest pressure averaged over `smooth` spacings among the particles far enough from the walls for the square
    to fit (a low-pressure vortex core, Sec. 6.2.5), else on the box centre: dict(xc, yc, half, spacings, centre,
    p_core, p_mean)."""
    from scipy.spatial import cKDTree

    x, y, p = (np.asarray(summary[k].values, float) for k in ("pressure_x", "pressure_y", "pressure_p"))
    dp = float(summary.attrs["dp"])
    half = min(0.5 * spacings * dp, 0.5)
    pairs = cKDTree(np.c_[x, y]).query_pairs(smooth * dp, output_type="ndarray")
    total, count = p.copy(), np.ones_like(p)
    for i, j in ((0, 1), (1, 0)):
        np.add.at(total, pairs[:, i], p[pairs[:, j]])
        np.add.at(count, pairs[:, i], 1.0)
    ps = total / count
    fits = (np.abs(x) <= 1 - half - dp) & (np.abs(y) <= 1 - half - dp)
    out = {"half": half, "spacings": 2 * half / dp, "p_mean": float(np.mean(p))}
    if np.any(fits):
        k = int(np.flatnonzero(fits)[np.argmin(ps[fits])])
        out.update(xc=float(x[k]), yc=float(y[k]), centre="core", p_core=float(ps[k]))
    else:
        out.update(xc=0.0, yc=0.0, centre="box centre", p_core=float("nan"))
    return out


def _in_region(x, y, r):
    return (np.abs(x - r["xc"]) <= r["half"]) & (np.abs(y - r["yc"]) <= r["half"])


def pressure_acceleration_stats(summary, region=None):
    """Numbers of Fig. 6.9(c) from the summary's pressure acceleration (pressure_ax, pressure_ay = a - a_v - a_F), or
    None without it: RMS over the fluid and in the close-up, the forcing's RMS of the same half step, and between
    neighbours (closer than 1.5 spacings) the median angle and the median relative difference of the magnitudes."""
    from scipy.spatial import cKDTree

    if "pressure_ax" not in summary:
        return None
    region = region or pressure_region(summary)
    x, y, ax, ay = (np.asarray(summary[k].values, float) for k in ("pressure_x", "pressure_y", "pressure_ax",
                                                                     "pressure_ay"))
    mag = np.hypot(ax, ay)
    sel = _in_region(x, y, region)
    pairs = cKDTree(np.c_[x, y]).query_pairs(NEIGHBOUR_SPACINGS * float(summary.attrs["dp"]), output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    ok = (mag[i] > 0) & (mag[j] > 0)
    i, j = i[ok], j[ok]
    cos = np.clip((ax[i] * ax[j] + ay[i] * ay[j]) / (mag[i] * mag[j]), -1.0, 1.0)
    rms_f = (float(np.sqrt(np.mean(np.asarray(summary["forcing_fx"].values) ** 2
                                   + np.asarray(summary["forcing_fy"].values) ** 2)))
             if "forcing_fx" in summary else float("nan"))
    return {"rms": float(np.sqrt(np.mean(mag ** 2))), "rms_region": float(np.sqrt(np.mean(mag[sel] ** 2))),
            "rms_forcing": rms_f, "n_region": int(np.count_nonzero(sel)), "pairs": int(i.size),
            "median_angle": float(np.degrees(np.median(np.arccos(cos)))) if i.size else float("nan"),
            "median_strength": float(np.median(np.abs(mag[i] - mag[j]) / (0.5 * (mag[i] + mag[j]))))
            if i.size else float("nan")}


def forced_pressure(summary):
    """Figs. 6.9-6.10: (a) the pressure field at the summary's pressure time with the close-up square (dashed),
    (b) the close-up of the pressure, (c) the pressure acceleration -grad P / rho = a - a_v - a_F over the same
    square (when the run stored its accelerations), (d) the pressure spectrum averaged around the last spectrum
    time, with Jun's (2006) k^-7/3 below and k^-5 above the forcing scale."""
    fig, ax = new_figure(PANEL_2x2, 2, 2, layout="constrained")
    a = ax[0, 0]
    x, y, p = (np.asarray(summary[k].values, float) for k in ("pressure_x", "pressure_y", "pressure_p"))
    npart = max(x.size, 1)
    reg = pressure_region(summary)
    xc, yc, hw = reg["xc"], reg["yc"], reg["half"]
    sc = a.scatter(x, y, c=p, s=max(0.3, 4000.0 / npart), cmap="viridis", linewidths=0, rasterized=True)
    a.add_patch(Rectangle((xc - hw, yc - hw), 2 * hw, 2 * hw, fill=False, ec="r", ls="--", lw=1.2))
    a.set(xlim=(-1, 1), ylim=(-1, 1), xticks=[], yticks=[], aspect="equal",
          title=f"(a) pressure at t = {summary.attrs.get('pressure_time', float('nan')):g}")
    a.grid(False)
    fig.colorbar(sc, ax=a, shrink=0.85, label="P")
    sel = _in_region(x, y, reg)
    lim = dict(xlim=(xc - hw, xc + hw), ylim=(yc - hw, yc + hw), aspect="equal", xlabel="x", ylabel="y")
    dot = (0.75 * 220.0 / reg["spacings"]) ** 2  # marker area (pt²) of about 3/4 of a spacing on a ~3 in panel
    b = ax[0, 1]
    sc = b.scatter(x[sel], y[sel], c=p[sel], s=dot, cmap="viridis", linewidths=0)
    b.set(**lim, title=f"(b) close-up, {reg['spacings']:.3g} Δp wide (dashed in a)")
    b.grid(False)
    fig.colorbar(sc, ax=b, shrink=0.85, label="P (close-up scale)")
    c = ax[1, 0]
    c.set(**lim)
    c.set_title("(c) pressure acceleration −∇P/ρ", loc="left")
    if "pressure_ax" in summary:
        pax, pay = (np.asarray(summary[k].values, float)[sel] for k in ("pressure_ax", "pressure_ay"))
        q = c.quiver(x[sel], y[sel], pax, pay, angles="xy", color="0.15", width=0.005)
        rms = float(np.sqrt(np.mean(pax ** 2 + pay ** 2))) if pax.size else 1.0
        c.quiverkey(q, 0.97, 1.04, rms, f"RMS {rms:.3g}", labelpos="W", coordinates="axes",
                    fontproperties={"size": 7.5})
    else:
        c.text(0.5, 0.5, "no accelerations stored in this run\n(snapshot_accelerations: false)", ha="center",
               va="center", transform=c.transAxes)
    c.grid(False)
    d = ax[1, 1]
    kt = np.asarray(summary["k"].values, float) / FORCING_K
    ps = np.asarray(summary["spectrum_pressure_avg"].values[-1], float)
    t = float(summary["spectrum_time"].values[-1])
    d.loglog(kt[1:], ps[1:], label=f"|F[P]| around t = {t:g}")
    y1 = ps[FORCING_K] if ps[FORCING_K] > 0 else np.nanmax(ps)
    _power_line(d, 0.125, 1.0, y1 * 8 ** (7 / 3), -7 / 3, kt[-1], color="k", ls="--", lw=1, label="k^−7/3 (Jun 2006)")
    _power_line(d, 1.0, 8.0, y1, -5.0, kt[-1], color="k", ls="-.", lw=1, label="k^−5 (Jun 2006)")
    if kt[-1] >= L["ch6_P_rise"].value:
        d.axvline(L["ch6_P_rise"].value, color="0.6", ls=":", label=f"thesis rise above {L['ch6_P_rise']}")
    d.set(xlabel="k̃ = k/8", ylabel="|F[P − ⟨P⟩]| (shell mean)", title="(d) pressure spectrum (cf. Fig. 6.10)")
    _k_ticks(d, kt[-1])
    d.legend(loc="best", fontsize=7)
    return fig


def forced_viscous_power(summary):
    """Fig. 6.8: E(k) and the viscous-power co-spectrum -P_v(k) (its shells sum to the viscous dissipation rate),
    averaged around the last spectrum time, with the thesis' k^1 above k~ = 4.5 and the k^-1 of a k^-3 range."""
    fig, ax = new_figure(WIDE, 1, 2)
    kt = np.asarray(summary["k"].values, float) / FORCING_K
    t = float(summary["spectrum_time"].values[-1])
    e = np.asarray(summary["spectrum_E_avg"].values[-1], float)
    pv = -np.asarray(summary["spectrum_viscous_avg"].values[-1], float)
    ax[0, 0].loglog(kt[1:], e[1:], label=f"E(k) around t = {t:g}")
    _power_line(ax[0, 0], 1.0, 4.5, e[FORCING_K], -3.0, kt[-1], color="k", ls="--", lw=1, label="k⁻³")
    ok = pv > 0
    ax[0, 1].loglog(kt[ok], pv[ok], label="−P_v(k) (dissipation)")
    if np.any(~ok[1:]):
        ax[0, 1].loglog(kt[1:][~ok[1:]], -pv[1:][~ok[1:]], "x", ms=4, label="shells where P_v > 0")
    y1 = pv[FORCING_K] if pv[FORCING_K] > 0 else np.nanmax(pv)
    _power_line(ax[0, 1], 1.0, 4.5, y1, -1.0, kt[-1], color="k", ls="--", lw=1, label="k⁻¹ (k⁻³ range)")
    noise = float(summary.attrs.get("noise_k_tilde", 4.5))
    y2 = np.interp(noise, kt, np.where(pv > 0, pv, np.nan)) if noise <= kt[-1] else y1
    _power_line(ax[0, 1], noise, 8.0, y2, L["ch6_Pv_slope"].value, kt[-1], color="0.5", ls=":", lw=1.2,
                label=f"thesis k^{L['ch6_Pv_slope'].value:g} above k̃ = 4.5")
    for a, title in zip(ax[0], ("(a) kinetic energy", "(b) viscous power (cf. Fig. 6.8)")):
        a.set(xlabel="k̃ = k/8", title=title)
        _k_ticks(a, kt[-1])
        a.legend(loc="lower left", fontsize=7)
    return fig


def forced_exit_time(summary):
    """Fig. 6.12: mean exit time <T>(r~) of particle pairs (p = 1.2), the theory's constant below r_f and r^(2/3)
    above, the thesis' r^0.1 and Rivera & Ecke's r^0.83; the empty panel says why when the run kept no tracks."""
    fig, ax = new_figure(SINGLE)
    a = ax[0, 0]
    if "exit_T_mean" not in summary:
        a.text(0.5, 0.5, "no tracks in this run", ha="center", va="center", transform=a.transAxes)
        a.axis("off")
        return fig
    r = np.asarray(summary["exit_r_tilde"].values, float)
    T = np.asarray(summary["exit_T_mean"].values, float)
    ok = np.isfinite(T) & (T > 0)
    a.loglog(r[ok], T[ok], "o-", ms=3, label="⟨T⟩ = ln p / λ (6.2.5, 6.2.6 corrected)")
    rf = 2.0 / FORCING_K / float(summary.attrs["dp"])
    a.axvline(rf, color="0.6", lw=0.8, label=f"r̃_f = {rf:.3g} (thesis 37.5)")
    if np.any(ok):
        y_f = float(np.interp(rf, r[ok], T[ok]))
        for p0, p1, slope, style, label in ((1.0, rf, 0.0, "--", "constant (theory)"),
                                            (rf, 8 * rf, 2 / 3, "-.", "r^2/3 (theory)"),
                                            (1.0, rf, L["ch6_T_small"].value, ":", f"thesis r^{L['ch6_T_small']}"),
                                            (rf, 8 * rf, L["rivera_ecke_T"].value, ":",
                                             f"Rivera & Ecke r^{L['rivera_ecke_T']}")):
            rr = np.array([p0, p1])
            a.plot(rr, y_f * (rr / rf) ** slope, ls=style, lw=1, color="0.3" if "theory" in label else "0.6",
                   label=label)
    a.set(xlabel="r̃ = r0/Δp", ylabel="⟨T⟩",
          title=f"pair exit times, {summary.attrs.get('exit_t0', 0):.3g} ≤ t ≤ {summary.attrs.get('exit_t1', 0):.3g}")
    a.legend(loc="upper left", fontsize=7)
    return fig


def forced_forcing_field(summary, zoom=0.25):
    """Fig. 6.2: the forcing acceleration of one half step (the snapshot's afx, afy): (a) |F| over the box,
    (b) the vectors in a close-up of width 2 x `zoom` at the centre."""
    fig, ax = new_figure(WIDE, 1, 2)
    fig.subplots_adjust(wspace=0.35)
    x, y = (np.asarray(summary[k].values, float) for k in ("pressure_x", "pressure_y"))
    fx, fy = (np.asarray(summary[k].values, float) for k in ("forcing_fx", "forcing_fy"))
    t = summary.attrs.get("pressure_time", float("nan"))
    a = ax[0, 0]
    sc = a.scatter(x, y, c=np.hypot(fx, fy), s=max(0.3, 30000.0 / max(x.size, 1)), cmap="magma", linewidths=0,
                   rasterized=True)
    a.add_patch(Rectangle((-zoom, -zoom), 2 * zoom, 2 * zoom, fill=False, ec="c", lw=1))
    a.set(xlim=(-1, 1), ylim=(-1, 1), xticks=[], yticks=[], aspect="equal", title=f"(a) |F| at t = {t:g}")
    a.grid(False)
    fig.colorbar(sc, ax=a, shrink=0.8, label="|F| (per unit mass)")
    b = ax[0, 1]
    sel = (np.abs(x) <= zoom) & (np.abs(y) <= zoom)
    b.quiver(x[sel], y[sel], fx[sel], fy[sel], angles="xy", color="0.2", width=0.004)
    b.set(xlim=(-zoom, zoom), ylim=(-zoom, zoom), aspect="equal", xlabel="x", ylabel="y",
          title="(b) F close-up (cyan square in a)")
    return fig


def forced_periodic_energy(runs):
    """Fig. 6.28: kinetic energy of the periodic run(s) beside the walled ones, with the thesis' E ≈ 1300 level
    of the walled box and its E(60)."""
    fig, ax = new_figure(SINGLE)
    a = ax[0, 0]
    st = _styles(runs)
    for name, s in runs:
        per = bool(int(s.attrs.get("periodic", 0)))
        a.plot(_t(s), s["kinetic_energy"].values, color=st[name]["color"], ls="-" if per else "--",
               label=f"{_label(name, s)}, {'periodic' if per else 'walls'}")
    a.plot([60.0], [L["ch6_E_t60"].value], "kx", ms=7, label=f"thesis walls E(60) {L['ch6_E_t60']}")
    a.set(xlabel="t", ylabel="kinetic energy",
          title="kinetic energy, periodic vs walls (cf. Fig. 6.28; thesis: periodic grows faster, kink at t ≈ 100)")
    a.legend(loc="best", fontsize=7)
    return fig
