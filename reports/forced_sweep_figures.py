"""Chapter-6 figure builders of the Section 6.3 sweeps (sound speed, resolution, h/dp, viscosity form, density
smoothing, smoothing length) and the Sec. 6.4 kernel sweep: one figure per sweep from the run summaries of its
members (analysis.forced_summary.run_summary), with the thesis' numbers beside ours; also the with / without
density-smoothing pairs that Fig. 6.25 and its caption compare.

``runs`` is a list of (label, summary Dataset) of the sweep's members.
"""
from __future__ import annotations

import numpy as np

from analysis.forced_spectra import FORCING_K
from analysis.literature import LITERATURE as L

from .forced_figures import _t
from .forced_spectra_figures import _k_ticks, spectrum_at
from .style import panel_grid, variant_styles


SWEEP_TITLES = {"sound_speed": "sound speed (cf. Figs. 6.13, 6.15)", "smoothing": "density smoothing (cf. 6.21-6.25)",
                "resolution": "resolution (cf. Fig. 6.16)", "h_over_dp": "h/Δp (cf. Figs. 6.17, 6.19)",
                "viscosity": "viscosity form (cf. Fig. 6.20)", "kernel": "kernel (cf. Table 6.1)",
                "smoothing_length": "constant vs variable h (cf. Fig. 6.26a)"}


def common_time(runs):
    """The latest time every run of a sweep reached."""
    return min(float(s.attrs["t_end"]) for _, s in runs)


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
