"""Chapter-5 figure builders (decaying turbulence, with the Sec. 4.5 transform test it relies on): the
analysis.decaying summaries, ensemble, fields and accuracy datasets in, matplotlib Figures out;
``reports.style.save_figure`` writes them."""
from __future__ import annotations

import numpy as np

from analysis.literature import LITERATURE

from .style import SINGLE, WIDE, _log_axes, _marker_size, _plain_log_ticks, new_figure, variant_styles

CLASS_STYLE = {"strong": {"color": "#0072B2", "linewidth": 1.0, "alpha": 0.8},
               "weak": {"color": "#E69F00", "linewidth": 2.2, "alpha": 0.95},
               "none": {"color": "#7B3294", "linewidth": 2.6, "alpha": 0.95}}
VORTICITY_CLIP = 5.0  # Figs. 5.2, 5.4: vorticity clipped to +-5


def decaying_initial_field(fields):
    """Fig. 5.1: velocity arrows coloured by vorticity (fluid, at most ~40 x 40 arrows), wall particles as dots."""
    fig, axes = new_figure((5.8, 5.0))
    ax = axes[0, 0]
    kind = np.asarray(fields["initial_kind"].values)
    x, y, u, v, w = (np.asarray(fields[f"initial_{k}"].isel(initial_panel=0).values, float)
                     for k in ("x", "y", "u", "v", "omega"))
    f = kind == 0
    n = int(round(np.sqrt(f.sum())))
    stride = max(1, int(np.ceil(n / 40)))
    # lattice at t = 0: keep every stride-th particle in each direction
    ix = np.round((x - x[f].min()) / (2.0 / n)).astype(int)
    iy = np.round((y - y[f].min()) / (2.0 / n)).astype(int)
    sel = f & (ix % stride == 0) & (iy % stride == 0)
    lim = np.nanpercentile(np.abs(w[f]), 99)
    # an arrow of the 95th-percentile speed is one arrow spacing long
    speed95 = max(float(np.percentile(np.hypot(u, v)[f], 95)), 1e-12)
    q = ax.quiver(x[sel], y[sel], u[sel], v[sel], np.clip(w[sel], -lim, lim), cmap="RdBu_r", clim=(-lim, lim),
                  angles="xy", scale_units="xy", scale=speed95 / (stride * 2.0 / n), width=0.0035)
    ax.scatter(x[~f], y[~f], s=2.0, color="#D55E00", label="wall particles (4 layers)", linewidths=0)
    fig.colorbar(q, ax=ax, label=r"vorticity $\omega$", shrink=0.85)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.grid(False)
    ax.set_title(f"Initial field, seed {fields.attrs.get('initial_seed', '?')}, {n}² fluid particles "
                 "(dots: wall particles)", fontsize=9.5)
    return fig


def decaying_vorticity(fields, group="strong"):
    """Figs. 5.2 / 5.4: particles coloured by vorticity (clipped to +-5) at the panel times of one run."""
    if f"{group}_omega" not in fields:
        fig, axes = new_figure(SINGLE)
        ax = axes[0, 0]
        what = "strong spin-up" if group == "strong" else "no or weak spin-up"
        ax.text(0.5, 0.5, f"No run of the ensemble shows {what}\n({fields.attrs.get('classes', '')})",
                ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
        return fig
    times = np.asarray(fields[f"{group}_time"].values, float)
    ncols = min(3, len(times))
    nrows = int(np.ceil(len(times) / ncols))
    fig, axes = new_figure((3.1 * ncols + 0.8, 3.0 * nrows), nrows=nrows, ncols=ncols)
    kind = np.asarray(fields[f"{group}_kind"].values)
    f = kind == 0
    sc = None
    for i, t in enumerate(times):
        ax = axes[i // ncols, i % ncols]
        x, y, w = (np.asarray(fields[f"{group}_{k}"].isel({f"{group}_panel": i}).values, float)
                   for k in ("x", "y", "omega"))
        sc = ax.scatter(x[f], y[f], c=np.clip(w[f], -VORTICITY_CLIP, VORTICITY_CLIP), cmap="RdBu_r",
                        vmin=-VORTICITY_CLIP, vmax=VORTICITY_CLIP, s=_marker_size(f.sum()), linewidths=0,
                        marker="s")
        ax.set_xlim(-1, 1)
        ax.set_ylim(-1, 1)
        ax.set_aspect("equal")
        ax.grid(False)
        ax.set_xticks([-1, 0, 1])
        ax.set_yticks([-1, 0, 1])
        ax.set_title(f"t = {t:.3g}   (max |ω| = {np.nanmax(np.abs(w[f])):.2g})", fontsize=8.5)
    for j in range(len(times), nrows * ncols):
        axes[j // ncols, j % ncols].set_visible(False)
    cls = "strong" if group == "strong" else {"none": "no"}.get(fields.attrs.get("other_class", ""), "weak")
    fig.suptitle(f"Vorticity (clipped to ±{VORTICITY_CLIP:g}), seed {fields.attrs.get(f'{group}_seed')} "
                 f"({cls} spin-up)", fontsize=10.5)
    fig.tight_layout()
    fig.colorbar(sc, ax=axes.ravel().tolist(), label=r"$\omega$", shrink=0.8)
    return fig


def decaying_angular_momentum(runs):
    """Fig. 5.3: L~(t) of every run (rigid-rotation normalisation), no/weak spin-up runs thick."""
    fig, axes = new_figure(WIDE, nrows=1, ncols=2)
    for ax, var, title in ((axes[0, 0], "L_tilde", r"$\tilde L = L/\sqrt{2EI}$ (rigid rotation, $I = 8\rho/3$)"),
                           (axes[0, 1], "L_tilde_thesis", r"$\tilde L = L/\sqrt{4\rho E}$ (thesis, as printed)")):
        seen = set()
        for r in sorted(runs, key=lambda s: s.attrs.get("spin_up") == "strong", reverse=True):
            cls = r.attrs.get("spin_up", "none")
            label = ({"none": "no"}.get(cls, cls) + " spin-up") if cls not in seen else None
            seen.add(cls)
            ax.plot(r["time"].values, r[var].values, label=label, **CLASS_STYLE.get(cls, CLASS_STYLE["none"]))
        level = float(runs[0].attrs.get("strong_level", 0.6)) if runs else 0.6
        for s in (level, -level):
            ax.axhline(s, color="0.4", linestyle=":", linewidth=0.9)
        ax.set_xlabel("t")
        ax.set_title(title, fontsize=9)
        ax.set_ylim(-1.05, 1.05)
    axes[0, 0].set_ylabel(r"$\tilde L(t)$")
    axes[0, 0].legend(loc="lower left", fontsize=7)
    fig.tight_layout()
    return fig


def decaying_energy(ens):
    """Fig. 5.5: ensemble mean E/E(0) (log axis), the runs faint, the energy level of the table dotted."""
    fig, axes = new_figure(SINGLE)
    ax = axes[0, 0]
    t = ens["t"].values
    for row in ens["energy_norm_runs"].values:
        ax.plot(t, row, color="0.7", linewidth=0.6)
    ax.plot(t, ens["energy_norm_mean"].values, color="#D55E00", linewidth=2.0,
            label=f"ensemble mean ({ens.attrs.get('n_runs')} runs)")
    level = float(ens.attrs.get("energy_level", 1e-3))
    ax.axhline(level, color="0.35", linestyle=":", label=f"E/E(0) = {level:g}")
    ax.set_yscale("log")
    ax.set_xlabel("t")
    ax.set_ylabel(r"$E(t)/E(0)$")
    ax.set_title(f"Kinetic energy decay, n = {ens.attrs.get('n')}, Re = {ens.attrs.get('re'):g}", fontsize=9.5)
    ax.legend(loc="upper right")
    return fig


def _reference_line(ax, t0, t1, y0, p, **kw):
    tt = np.geomspace(t0, t1, 20)
    ax.plot(tt, y0 * (tt / t0) ** p, **kw)


def decaying_k2(ens):
    """Fig. 5.6: ensemble mean <k^2>(t) with Clercx's t^-0.63 (0.7 < t < 10) and the thesis' t^-0.5 (t > 20),
    and our fitted exponents over the same windows (lines anchored on our curve at the window start)."""
    fig, axes = new_figure(SINGLE)
    ax = axes[0, 0]
    t = ens["k2_time"].values
    k2 = ens["k2_mean"].values
    ok = t > 0
    for row in ens["k2_runs"].values:
        ax.plot(t[ok], row[ok], color="0.75", linewidth=0.6)
    ax.plot(t[ok], k2[ok], color="#D55E00", linewidth=2.0, marker=".", label=r"ensemble mean $\langle k^2\rangle$")
    a = ens.attrs
    for name, p_ref, colour, who in (("clercx", LITERATURE["clercx_p"].value, "#7B3294", "Clercx et al."),
                                     ("late", LITERATURE["ch5_p_late"].value, "#009E73", "thesis SPH")):
        lo, hi = float(a.get(f"p_{name}_lo")), float(a.get(f"p_{name}_hi"))
        t_last = float(t[ok].max()) if ok.any() else hi
        hi_drawn = min(hi, t_last) if name == "clercx" else max(min(hi, t_last), lo * 1.5)
        if t_last < lo:
            continue
        y0 = float(np.interp(lo, t, k2))
        _reference_line(ax, lo, hi_drawn, y0 * 1.25, p_ref, color=colour, linestyle="--", linewidth=1.2,
                        label=f"{who}: $t^{{{p_ref:g}}}$")
        p = float(a.get(f"p_{name}", np.nan))
        if np.isfinite(p):
            t0, t1 = float(a[f"p_{name}_from"]), float(a[f"p_{name}_to"])
            _reference_line(ax, t0, t1, float(np.interp(t0, t, k2)) / 1.25, p, color=colour, linestyle=":",
                            linewidth=1.6, label=f"ours {t0:g}–{t1:g}: $t^{{{p:.2f}}}$")
    _log_axes(ax)
    _plain_log_ticks(ax.xaxis)
    _plain_log_ticks(ax.yaxis)
    ax.set_xlabel("t")
    ax.set_ylabel(r"$\langle k^2\rangle = \Omega/E$ (integer wavenumbers)")
    ax.set_title("Mean squared wavenumber", fontsize=9.5)
    ax.legend(loc="best", fontsize=7)
    return fig


def decaying_spectra(runs, k_accurate=None):
    """Ensemble-mean kinetic energy spectra E(k)/E(0) (Hann-windowed, 4.5.5) at the analysed times; a dotted
    line at ``k_accurate``, the 10% limit of the transform accuracy test."""
    fig, axes = new_figure(SINGLE)
    ax = axes[0, 0]
    if runs and runs[0].sizes.get("spectrum", 0):
        times = runs[0]["spectrum_time"].values
        k = runs[0]["k"].values
        styles = variant_styles([f"t{i}" for i in range(len(times))])
        for i, t in enumerate(times):
            mean = np.mean([r["energy_spectrum"].isel(spectrum=i).values for r in runs], axis=0)
            ok = (k > 0) & (mean > 0)
            ax.plot(k[ok], mean[ok], color=styles[f"t{i}"]["color"], label=f"t = {t:.3g}")
        kk = k[k > 0].astype(float)
        if kk.size > 2:
            y0 = np.mean([r["energy_spectrum"].isel(spectrum=0).values[1:] for r in runs], axis=0).max()
            ax.plot(kk, y0 * (kk / kk[0]) ** -3.0, color="0.4", linestyle="--", linewidth=0.9, label=r"$k^{-3}$")
    if k_accurate:
        ax.axvline(k_accurate, color="0.3", linestyle=":", linewidth=1.0,
                   label=f"transform accurate to k = {int(k_accurate)}")
    _log_axes(ax)
    _plain_log_ticks(ax.xaxis)
    ax.set_xlabel("k (wavelength 2L/k)")
    ax.set_ylabel(r"$E(k)/E(0)$")
    ax.set_title(f"Kinetic energy spectra, mean of {len(runs)} runs", fontsize=9.5)
    ax.legend(loc="lower left", fontsize=7)
    return fig


def decaying_spectrum_accuracy(acc):
    """Figs. 4.4-4.5 on turbulence-run positions: F(k) against the exact shell average, and the % error."""
    fig, axes = new_figure(WIDE, nrows=1, ncols=2)
    k = acc["k"].values
    ok = k > 0
    n = int(acc.attrs.get("n_per_side", 1))
    ka = int(acc.attrs.get("k_accurate", 0))
    ax = axes[0, 0]
    ax.plot(k[ok], acc["F_sph"].values[ok], color="#0072B2", label="SPH Fourier transform (4.5.2)")
    ax.plot(k[ok], acc["F_exact"].values[ok], color="0.3", linestyle="--", label="exact (4.5.3)")
    _log_axes(ax)
    ax.set_xlabel("k")
    ax.set_ylabel("F(k) (shell mean of |F|)")
    ax.legend(loc="lower left", fontsize=7)
    ax = axes[0, 1]
    err = 100 * acc["rel_error"].values
    ax.plot(k[ok], err[ok], color="#0072B2")
    tol = 100 * float(acc.attrs.get("tol", 0.1))
    for s in (tol, -tol):
        ax.axhline(s, color="0.4", linestyle=":")
    ax.axvline(ka, color="#D55E00", linestyle="--", linewidth=1.0, label=f"ours: k = {ka} = {ka / n:.2f} N")
    ax.axvline(0.26 * n, color="#009E73", linestyle="-.", linewidth=1.0, label=f"thesis: 0.26 N = {0.26 * n:.3g}")
    ax.set_ylim(-100, 100)
    ax.set_xlabel("k")
    ax.set_ylabel("error [%]")
    ax.legend(loc="lower left", fontsize=7)
    fig.suptitle(f"Spectrum accuracy test on particle positions of a decaying run (N = {n}, "
                 f"t = {float(acc.attrs.get('snapshot_time', np.nan)):.3g})", fontsize=10)
    fig.tight_layout()
    return fig


def decaying_convergence(runs, by="n"):
    """Figs. 5.7 (by n, h/dp fixed) and 5.8 (by h/dp, h fixed): E/E(0) of one initial field, log axis."""
    fig, axes = new_figure(SINGLE)
    ax = axes[0, 0]
    runs = sorted(runs, key=lambda r: float(r.attrs.get(by, 0)))
    styles = variant_styles([str(i) for i in range(len(runs))])
    for i, r in enumerate(runs):
        a = r.attrs
        label = (f"n = {a['n']}" if by == "n" else f"h/Δp = {a['h_over_dp']:g} (n = {a['n']})")
        ax.plot(r["time"].values, r["energy_norm"].values, color=styles[str(i)]["color"], label=label)
    ax.set_yscale("log")
    ax.set_xlabel("t")
    ax.set_ylabel(r"$E(t)/E(0)$")
    if runs:
        a = runs[0].attrs
        what = (f"h/Δp = {a['h_over_dp']:g}" if by == "n" else f"h ≈ {np.mean([r.attrs['h'] for r in runs]):.3g}")
        ax.set_title(f"E/E(0), seed {a['seed']}, {what}", fontsize=9.5)
    ax.legend(loc="best")
    return fig
