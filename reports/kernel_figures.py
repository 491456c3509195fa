"""Chapter-7 figure builders (kernels and particle clumping).

The analytic figures (7.5, 7.8, 7.10, 7.11) take kernel names (analysis.kernel_transforms); the run figures take
``runs``, a list of (name, label, clumping summary, forced summary) with the summaries of
analysis.clumping.kernel_clumping_summary and analysis.forced_summary.run_summary. Every panel draws what the thesis
found (analysis.literature) beside ours.
"""
from __future__ import annotations

import numpy as np

from analysis import kernel_transforms as kt
from analysis.forced_spectra import FORCING_K
from analysis.literature import LITERATURE as L

from .forced_spectra_figures import _k_ticks, spectrum_at
from .style import PANEL_2x2, SINGLE, WIDE, new_figure, panel_grid, variant_styles

THESIS_KERNELS = ("cubic_spline", "tuned_cubic", "gaussian", "wendland_c2")  # Figs. 7.5, 7.8, 7.10
BEYOND_KERNELS = ("wendland_c2", "wendland_c4", "wendland_c6", "quintic_spline")
KERNEL_LABELS = {"cubic_spline": "cubic spline (2.4.5)", "tuned_cubic": "tuned cubic, q0 = 0.5 (7.2.2)",
                 "gaussian": "Gaussian (2.4.4)", "wendland_c2": "Wendland C2 (7.3.2)", "wendland_c4": "Wendland C4",
                 "wendland_c6": "Wendland C6", "quintic_spline": "quintic spline (support 3h)",
                 "generalised_cubic": "generalised cubic (7.2.2)"}


def _available(names):
    return [n for n in names if n in kt.KERNELS]


def _support(name):
    return kt.KERNELS[name][2] if name in kt.KERNELS else 2.0


# ------------------------------------------------------------------------------------------------ analytic
def kernel_shapes(derivative=False):
    """Fig. 7.5 (W(q), derivative=False) or Fig. 7.8 (dW/dq): (a) the thesis' four kernels, (b) the Wendland
    family and the quintic spline (beyond the thesis), each 2D-normalised (h^2 W); Fig. 7.8 marks the minima q_m
    of dW/dq with the thesis' values (cubic 2/3, Wendland 1/2)."""
    fig, ax = new_figure(WIDE, 1, 2)
    fun = kt.profile_derivative if derivative else kt.profile
    for j, names in enumerate((THESIS_KERNELS, _available(BEYOND_KERNELS))):
        a = ax[0, j]
        st = variant_styles(names)
        for name in names:
            top = min(_support(name), 3.0)
            q = np.linspace(0.0, top, 601)
            y = fun(name, q)
            a.plot(q, y, color=st[name]["color"], label=KERNEL_LABELS.get(name, name))
            if derivative:
                i = int(np.argmin(y))
                a.plot(q[i], y[i], "o", color=st[name]["color"], ms=4)
        if derivative and j == 0:
            for key, name in (("ch7_qm_cubic", "cubic_spline"), ("ch7_qm_wendland", "wendland_c2")):
                a.axvline(L[key].value, color=st[name]["color"], ls=":", lw=1,
                          label=f"thesis q_m = {L[key]} ({name.split('_')[0]})")
        a.axhline(0.0, color="0.6", lw=0.6)
        a.set(xlabel="q = r/h", ylabel="h³ dW/dq" if derivative else "h² W(q)",
              title=("(a) the thesis' kernels" if j == 0 else "(b) beyond the thesis (Sec. 7.3)"))
        a.legend(fontsize=7)
    return fig


def kernel_transforms(n_k=241):
    """Fig. 7.10: |W^(k-bar)| of the normalised transforms (k-bar = 1 at lambda = h), clipped below 1e-3 as the
    thesis; negative values dashed. (a) 1D (the thesis' reading), (b) 2D (Hankel) of the same four, (c) 2D of the
    Wendland family and the quintic spline."""
    fig, ax = new_figure((13.5, 4.0), 1, 3)
    kbar = np.linspace(0.02, 4.0, n_k)
    k = 2 * np.pi * kbar
    panels = ((THESIS_KERNELS, kt.transform_1d, "(a) 1D, the thesis' kernels"),
              (THESIS_KERNELS, kt.transform_2d, "(b) 2D (Hankel), the thesis' kernels"),
              (_available(BEYOND_KERNELS), kt.transform_2d, "(c) 2D, beyond the thesis"))
    for a, (names, fun, title) in zip(ax[0], panels):
        st = variant_styles(names)
        for name in names:
            w = fun(name, k)
            c = st[name]["color"]
            pos = np.where(w > 0, w, np.nan)
            neg = np.where(w < 0, -w, np.nan)
            a.semilogy(kbar, pos, color=c, label=KERNEL_LABELS.get(name, name))
            if np.any(np.isfinite(neg) & (neg > 1e-3)):
                a.semilogy(kbar, neg, color=c, ls="--", lw=1, label=f"−Ŵ where < 0 ({name.split('_')[0]})")
        a.set(ylim=(1e-3, 1.5), xlabel="k̄ (= 1 at λ = h)", ylabel="|Ŵ|", title=title)
        a.legend(fontsize=6.5, loc="upper right")
    fig.text(0.01, -0.03, f"thesis (Fig. 7.10): cubic zeros at {L['ch7_ft_zeros_cubic']}, tuned cubic at "
             f"{L['ch7_ft_zeros_tuned']}; Gaussian and Wendland > 0", fontsize=8)
    return fig


def sign_maps(n_q0=81, n_k=161):
    """Fig. 7.11: where the generalised cubic's transform is negative (black) over (k-bar, q0) (top row) and over
    (lambda-bar = 1/k-bar, q0) (bottom row, dashed lambda-bar = q0): (7.5.2) as printed, the exact 1D transform,
    the 2D (Hankel) transform."""
    q0s = np.linspace(0.05, 1.95, n_q0)
    kbar = np.linspace(0.02, 4.0, n_k)
    lam = np.linspace(0.25, 4.0, n_k)
    mk = kt.sign_maps(kbar, q0s)
    ml = kt.sign_maps(1.0 / lam, q0s)
    cols = (("printed", "(7.5.2) as printed: Ŵ < 0 where it fails"), ("transform_1d", "exact 1D transform"),
            ("transform_2d", "2D (Hankel) transform"))
    fig, ax = new_figure((13.5, 8.0), 2, 3)
    for j, (key, title) in enumerate(cols):
        for i, (m, x, xl) in enumerate(((mk, kbar, "k̄"), (ml, lam, "λ̄ = λ/h"))):
            a = ax[i, j]
            a.pcolormesh(x, q0s, (~m[key]).astype(float), cmap="Greys", vmin=0, vmax=1, shading="auto",
                         rasterized=True)
            a.axhline(1.0, color="tab:red", ls="--", lw=0.8)
            a.axhline(0.5, color="tab:blue", ls="--", lw=0.8)
            if i == 1:
                a.plot(lam, lam, color="tab:orange", ls="--", lw=1.2, label="λ̄ = q0 (thesis: the clumping scale)")
                a.set_ylim(q0s[0], q0s[-1])
                a.legend(fontsize=6.5, loc="lower right")
            a.grid(False)
            a.set(xlabel=xl, ylabel="q0", title=title if i == 0 else "")
    return fig


# ------------------------------------------------------------------------------------------------ run figures
def _particles(a, c, half=0.25, title=""):
    """The last snapshot's fluid particles in the central square of half-width ``half`` (a zoom as Fig. 7.1)."""
    x, y = np.asarray(c["x"].values, float), np.asarray(c["y"].values, float)
    inside = (np.abs(x) <= half) & (np.abs(y) <= half)
    dp = float(c.attrs["dp"])
    pts_per_unit = 250.0 / (2.0 * half)  # an axes about 250 pt wide
    a.scatter(x[inside], y[inside], s=(0.35 * dp * pts_per_unit) ** 2, color="k", linewidths=0)
    a.set(xlim=(-half, half), ylim=(-half, half), aspect="equal", xticks=[], yticks=[])
    a.grid(False)
    a.set_title(title or f"t = {float(c.attrs['last_time']):g}, Δp = {dp:.3g}", fontsize=9)
    # a bar of length h for scale
    h = float(c.attrs["h"])
    a.plot([-half + 0.02, -half + 0.02 + h], [-half + 0.02] * 2, color="tab:red", lw=2)
    a.text(-half + 0.02, -half + 0.035, "h", color="tab:red", fontsize=8)


def _R(a, c, label=None, color=None, marks=True, **kw):
    q, R = np.asarray(c["q"].values, float), np.asarray(c["R_rho"].values, float)
    line, = a.plot(q, R, color=color, label=label, **kw)
    if marks and np.isfinite(float(c.attrs["q_peak"])):
        a.plot(float(c.attrs["q_peak"]), float(c.attrs["R_peak"]), "v", color=line.get_color(), ms=6)
    a.axhline(1.0, color="0.7", lw=0.7)
    a.set(xlabel="q = r/h", ylabel="R_ρ (7.1.1)", xlim=(0, 2))
    return line


def _setting(c):
    a = c.attrs
    kern = KERNEL_LABELS.get(a["kernel"], a["kernel"]).split(" (")[0]
    q0 = f", q0 = {float(a['q0']):g}" if a["kernel"] == "generalised_cubic" else ""
    ac = f", anti-clumping ε = {float(a['anticlump']):g}" if float(a.get("anticlump", 0)) > 0 else ""
    return (f"{kern}{q0}, h/Δp = {float(a['h_over_dp']):g}{ac}, {int(a['n_side'])}², "
            f"{int(a['frames'])} snapshots t = {float(a['from_time']):g}–{float(a['last_time']):g}")


def particle_map(c, title=""):
    """Figs. 7.1, 7.4: a particle map of one run (its last snapshot, central zoom)."""
    fig, ax = new_figure((4.6, 4.6))
    _particles(ax[0, 0], c, title=title)
    return fig


def radial_density_with_histogram(c):
    """Fig. 7.2: (a) the histogram of the sampled pair separations, (b) R_rho, with the thesis' peak at q ~ 1 and
    minimum at q ~ 0.5 and our mean spacing dp/h."""
    fig, ax = new_figure(WIDE, 1, 2)
    q, H = np.asarray(c["q"].values, float), np.asarray(c["H"].values, float)
    w = float(c["q_hi"].values[0] - c["q_lo"].values[0])
    ax[0, 0].bar(q, H, width=0.9 * w, color="0.4")
    ax[0, 0].set(xlabel="q = r/h", ylabel="pairs per bin",
                 title=f"(a) histogram of {int(c.attrs['pairs_used']):,} pairs (thesis 90,000)")
    _R(ax[0, 1], c, label="ours")
    ax[0, 1].axvline(L["ch7_cubic_peak"].value, color="tab:red", ls="--", lw=1, label=f"thesis peak q {L['ch7_cubic_peak']}")
    ax[0, 1].axvline(L["ch7_cubic_min"].value, color="tab:blue", ls=":", lw=1,
                     label=f"thesis minimum q {L['ch7_cubic_min']}")
    ax[0, 1].axvline(float(c.attrs["dp_over_h"]), color="0.5", ls="-.", lw=1, label="Δp/h")
    ax[0, 1].set_title("(b) radial particle density")
    ax[0, 1].legend(fontsize=7)
    return fig


def q0_sweep(runs):
    """Fig. 7.3: R_rho for each spline point q0 (dashed at q0; the thesis: the peak sits at q = q0)."""
    fig, axes = panel_grid(len(runs))
    for i, (a, (name, label, c, _)) in enumerate(zip(axes, runs)):
        q0 = float(c.attrs["q0"]) if c.attrs["kernel"] == "generalised_cubic" else 1.0
        _R(a, c, label=f"ours: peak at q = {float(c.attrs['q_peak']):.2f}")
        a.axvline(q0, color="k", ls="--", lw=1, label=f"q0 = {q0:g} (thesis: the peak)")
        a.set_title(f"({chr(97 + i)}) {label}", fontsize=9)
        a.legend(fontsize=7)
    return fig


def particles_and_density(c, title, thesis_lines=()):
    """Fig. 7.6: (a) particle map, (b) R_rho with the thesis' peaks (e.g. at dp and 2 dp)."""
    fig, ax = new_figure(WIDE, 1, 2)
    _particles(ax[0, 0], c, title=f"(a) {title}")
    _R(ax[0, 1], c, label="ours")
    for q, lab in thesis_lines:
        ax[0, 1].axvline(q, color="tab:red", ls="--", lw=1, label=lab)
    ax[0, 1].set_title("(b) radial particle density")
    ax[0, 1].legend(fontsize=7)
    return fig


def energy_and_spectra(runs):
    """Fig. 7.7: (a) kinetic energy against time, (b) E(k~) at the common end time with k^-3, and the thesis'
    k~ where the spectra leave k^-3 (Wendland 4.5, cubic 3)."""
    fig, ax = new_figure(WIDE, 1, 2)
    st = variant_styles([n for n, *_ in runs])
    t_end = min(float(s.attrs["t_end"]) for *_, s in runs)
    y1 = None
    for name, label, c, s in runs:
        col = st[name]["color"]
        ax[0, 0].plot(np.asarray(s["time"].values, float), s["kinetic_energy"].values, color=col, label=label)
        k, e, ts = spectrum_at(s, t_end)
        ok = (k > 0) & (e > 0)
        ax[0, 1].loglog(k[ok], e[ok], color=col, label=f"{label} (t = {ts:g})")
        if y1 is None and np.any(ok):
            y1 = float(e[FORCING_K]) if e[FORCING_K] > 0 else float(np.nanmax(e))
    ax[0, 0].set(xlabel="t", ylabel="kinetic energy E", title="(a) E(t) (thesis: Wendland grows fastest)")
    if y1:
        kk = np.array([1.0, 4.5])
        ax[0, 1].loglog(kk, y1 * kk ** -3.0, "k--", lw=1, label="k⁻³")
    ax[0, 1].axvline(L["ch7_dev_wendland"].value, color="0.5", ls=":", lw=1,
                     label=f"thesis: Wendland leaves k⁻³ at k̃ {L['ch7_dev_wendland']}")
    ax[0, 1].axvline(L["ch7_dev_cubic"].value, color="0.5", ls="-.", lw=1,
                     label=f"thesis: cubics at k̃ {L['ch7_dev_cubic']}")
    ax[0, 1].set(xlabel="k̃ = k/8", ylabel="E(k)", title="(b) kinetic-energy spectra")
    _k_ticks(ax[0, 1], float(k.max()) if len(runs) else 8.0)
    for a in ax[0]:
        a.legend(fontsize=6.5)
    return fig


def two_runs(runs, thesis=("", "")):
    """Fig. 7.9 (and the tensile-instability control): particle maps (top) and R_rho (bottom) of two runs,
    with what the thesis says of each in the panel titles."""
    fig, ax = new_figure(PANEL_2x2, 2, 2)
    for j, (name, label, c, _) in enumerate(runs[:2]):
        _particles(ax[0, j], c, title=f"({'ab'[j]}) {label}")
        _R(ax[1, j], c, label=f"ours: peak q = {float(c.attrs['q_peak']):.2f}, R = {float(c.attrs['R_peak']):.2f}")
        ax[1, j].axvline(float(c.attrs["dp_over_h"]), color="0.5", ls="-.", lw=1, label="Δp/h")
        ax[1, j].set_title(f"({'cd'[j]}) {thesis[j]}", fontsize=8.5)
        ax[1, j].legend(fontsize=7)
    return fig


def overlay_densities(runs, title):
    """R_rho of several runs on one axis (anti-clumping on/off), with R_rho averaged over q < 0.25 in the legend."""
    fig, ax = new_figure(SINGLE)
    st = variant_styles([n for n, *_ in runs])
    for name, label, c, _ in runs:
        _R(ax[0, 0], c, color=st[name]["color"],
           label=f"{label}: peak q = {float(c.attrs['q_peak']):.2f} (R = {float(c.attrs['R_peak']):.2f}), "
                 f"mean R at q < 0.25 = {float(c.attrs['R_inner']):.3f}")
    ax[0, 0].set_title(title, fontsize=9)
    ax[0, 0].legend(fontsize=6.5)
    return fig


def beyond(runs):
    """Beyond the thesis: (a) R_rho, (b) E(t), (c) E(k~) at each run's end (a statistically steady state) of the
    Wendland C2 run and the higher-order kernels."""
    fig, ax = new_figure((13.5, 4.0), 1, 3)
    st = variant_styles([n for n, *_ in runs])
    for name, label, c, s in runs:
        t_end = float(s.attrs["t_end"])
        col = st[name]["color"]
        _R(ax[0, 0], c, color=col, label=f"{label}: peak q = {float(c.attrs['q_peak']):.2f}")
        ax[0, 1].plot(np.asarray(s["time"].values, float), s["kinetic_energy"].values, color=col,
                      label=f"{label}: ν_eff/ν = {float(s.attrs.get('nu_eff_over_nu', np.nan)):.3g}")
        k, e, ts = spectrum_at(s, t_end)
        ok = (k > 0) & (e > 0)
        ax[0, 2].loglog(k[ok], e[ok], color=col, label=f"{label} (t = {ts:g})")
    ax[0, 0].set_title("(a) radial particle density")
    ax[0, 1].set(xlabel="t", ylabel="E", title="(b) kinetic energy")
    ax[0, 2].set(xlabel="k̃ = k/8", ylabel="E(k)", title="(c) spectra")
    _k_ticks(ax[0, 2], float(k.max()) if len(runs) else 8.0)
    for a in ax[0]:
        a.legend(fontsize=6.5)
    return fig
