"""Chapter-6 figure builders, the main runs' time series and fields: run summaries of
analysis.forced_summary.run_summary in, matplotlib Figures out.

Forcing (Sec. 6.1.1), vorticity, energy budget and angular momentum (Secs. 6.2.1-6.2.3), the structure function and
pair exit times (Secs. 6.2.6-6.2.7) and the periodic box's energy (Sec. 6.5). The spectra, viscous power and pressure
(Secs. 6.2.4-6.2.5) are in reports.forced_spectra_figures, the Section 6.3 sweeps in reports.forced_sweep_figures.

``runs`` is a list of (name, summary Dataset) with the main run first. Every figure draws the thesis' numbers
(analysis.literature) beside ours: reference lines or markers labelled "thesis".
"""
from __future__ import annotations

import numpy as np
from matplotlib.patches import Rectangle

from analysis.forced_spectra import FORCING_K
from analysis.literature import LITERATURE as L

from .style import SINGLE, WIDE, new_figure, variant_styles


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
