"""Chapter-6 figure builders in wavenumber, and the pressure: the kinetic-energy spectra (Sec. 6.2.4, Fig. 6.7), the
viscous-power co-spectrum (Fig. 6.8) and the pressure field and spectrum (Sec. 6.2.5, Figs. 6.9-6.10), from run
summaries of analysis.forced_summary.run_summary; also the k~ axis and spectrum look-up the sweep and kernel figures
share. Every figure draws the thesis' numbers (analysis.literature) beside ours.
"""
from __future__ import annotations

import numpy as np
from matplotlib.patches import Rectangle

from analysis.forced_spectra import FORCING_K
from analysis.literature import LITERATURE as L

from .style import PANEL_2x2, WIDE, new_figure, variant_styles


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


def spectrum_at(summary, t):
    """(k~, E(k)) of the summary's spectrum nearest time t."""
    times = np.asarray(summary["spectrum_time"].values, float)
    i = int(np.argmin(np.abs(times - t)))
    return (np.asarray(summary["k"].values, float) / FORCING_K,
            np.asarray(summary["spectrum_E"].values[i], float), float(times[i]))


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
