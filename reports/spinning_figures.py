"""Section 6.6 figures (the oscillating box): summaries of analysis.spinning.spinning_summary in, Figures out.

``runs`` is a list of (name, summary) with the thesis-method run first. Every panel carries the thesis' and
Wells et al.'s numbers (analysis.literature) beside ours.
"""
from __future__ import annotations

import numpy as np

from analysis.literature import LITERATURE as L

from .style import new_figure, variant_styles


def spinning_vorticity(summary, clip=10.0):
    """Fig. 6.30: lab-frame vorticity (clipped at +-clip) at the field times, the box drawn turned by theta."""
    times = np.asarray(summary["field_t_tilde"].values, float)
    k = len(times)
    cols = min(k, 3)
    rows = int(np.ceil(k / cols))
    fig, ax = new_figure((3.6 * cols + 0.8, 3.5 * rows), rows, cols)
    sc = None
    for r_ in range(rows * cols):
        a = ax[r_ // cols, r_ % cols]
        a.set(xticks=[], yticks=[], aspect="equal", xlim=(-1.45, 1.45), ylim=(-1.45, 1.45))
        a.grid(False)
        if r_ >= k:
            a.axis("off")
            continue
        x, y, w = (np.asarray(summary[n].values[r_], float) for n in ("field_x", "field_y", "field_omega"))
        ok = np.isfinite(x)
        sc = a.scatter(x[ok], y[ok], c=np.clip(w[ok], -clip, clip), s=max(0.5, 40000.0 / max(ok.sum(), 1)),
                       cmap="RdBu_r", vmin=-clip, vmax=clip, linewidths=0, rasterized=True)
        a.set_title(f"t̃ = {times[r_]:.2f}", fontsize=9)
    if sc is not None:
        fig.colorbar(sc, ax=ax, shrink=0.8, label=f"lab vorticity ω (clipped ±{clip:g})")
    return fig


def spinning_measures(runs):
    """Section 6.6's numbers: (a) max |omega_lab| away from the walls and the input vortices' peak against t~,
    with the thesis' 18-21, Wells' 25 and (6.6.4); (b) the wall profile of the lab vorticity (RMS over the window)
    with its exp(-s/delta_s) fit and (6.6.2); (c) the strong vortices' radius against t~ with 0.10-0.15 and
    (6.6.3)."""
    fig, ax = new_figure((13.0, 4.0), 1, 3)
    st = variant_styles([n for n, _ in runs])
    s0 = runs[0][1].attrs
    for name, s in runs:
        c = st[name]["color"]
        tt = np.asarray(s["t_tilde"].values, float)
        ax[0, 0].plot(tt, s["omega_max"].values, color=c, label=f"{name}: max |ω| (s > 2h)")
        ax[0, 0].plot(tt, s["vortex_peak"].values, color=c, ls=":", label=f"{name}: vortex peak")
        sm = np.asarray(s["s"].values, float)
        prof = np.asarray(s["wall_profile_rms"].values, float)
        ax[0, 1].semilogy(sm, prof, "o-", ms=3, color=c, label=f"{name}: RMS ⟨ω⟩(s)")
        ds_ = float(s.attrs.get("stokes_delta", np.nan))
        if np.isfinite(ds_) and prof.size and np.isfinite(prof[0]):
            ss = np.linspace(float(s.attrs["stokes_fit_lo"]), float(s.attrs["stokes_fit_hi"]), 20)
            ax[0, 1].semilogy(ss, np.interp(ss[0], sm, prof) * np.exp(-(ss - ss[0]) / ds_), color=c, ls="--",
                              lw=1.2, label=f"fit: δ = π δ_s = {np.pi * ds_:.3g}")
        ax[0, 2].plot(tt, s["vortex_radius"].values, color=c, label=f"{name}: median r")
    lo, hi = L["ch6_spin_wmax"].value
    ax[0, 0].axhspan(lo, hi, color="0.85", label=f"thesis {L['ch6_spin_wmax']}")
    ax[0, 0].axhline(L["wells_wmax"].value, color="k", ls="--", lw=1, label=f"Wells et al. {L['wells_wmax']}")
    pred = float(s0.get("predicted_omega_max", np.nan))
    ax[0, 0].axhline(pred, color="0.4", ls="-.", lw=1, label=f"(6.6.4) with A: {pred:.3g} (thesis quotes 22.9)")
    ax[0, 0].set(xlabel="t̃ = t f / 2π", ylabel="|ω| (lab)", title="(a) vorticity of the input vortices")
    dl = float(s0.get("predicted_boundary_layer", np.nan))
    ax[0, 1].axvline(dl, color="k", ls="--", lw=1, label=f"(6.6.2) δ = {dl:.3g}")
    lo, hi = L["ch6_spin_delta"].value
    ax[0, 1].axvspan(lo, hi, color="0.85", label=f"thesis {L['ch6_spin_delta']}")
    ax[0, 1].set(xlabel="wall distance s", ylabel="RMS of the wall-averaged ω_lab",
                 title="(b) wall layer (window of the table)")
    lo, hi = L["ch6_spin_r"].value
    ax[0, 2].axhspan(lo, hi, color="0.85", label=f"thesis {L['ch6_spin_r']}")
    rp = float(s0.get("predicted_vortex_radius", np.nan))
    ax[0, 2].axhline(rp, color="k", ls="--", lw=1, label=f"(6.6.3) r = {rp:.3g}")
    ax[0, 2].set(xlabel="t̃", ylabel="r", title="(c) radius of the strong vortices")
    for a in ax[0]:
        a.legend(loc="best", fontsize=6.5)
    return fig
