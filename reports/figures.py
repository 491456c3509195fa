"""Figure builders: analysis outputs (DataFrames / xarray Datasets) in, matplotlib Figures out.

Never reruns a simulation and never reads a run file: the inputs are the tables and datasets that the analysis
step wrote (results/analysis/). Each builder returns the Figure; ``reports.style.save_figure`` writes it.

Input layouts
-------------
errors : one row per run (analysis.validation_tables.validation_table plus our ``variant`` name): scene, variant,
         resolution, error, wall_time_s.
orders : one row per (scene, variant): scene, variant, order, C (error ~ C resolution^-order).
channel profiles (Dataset): y_sph, u_sph on (snapshot, particle) and u_exact on (snapshot, y_line), both
         normalised (y / width, u / peak speed); coordinate snapshot_time; attrs scene, variant, resolution,
         resolution_key, peak_label.
cavity centreline (DataFrame): rows with line in {u_vertical, v_horizontal}, kind in {dense, ghia}, s (the
         coordinate along the line), sph, ghia.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter, NullLocator, ScalarFormatter

from analysis.literature import LITERATURE

from .style import PANEL_2x2, SINGLE, WIDE, new_figure, scene_title, variant_styles

RESOLUTION_LABEL = {"taylor_green": "$n_x$", "couette": "$n_y$", "poiseuille": "$n_y$",
                    "lid_driven_cavity": "$n_x$"}
ERROR_LABEL = {
    "taylor_green": r"decay-rate error $|k/k_{\rm exact}-1|$",
    "couette": "max profile L2 error / wall speed",
    "poiseuille": "max profile L2 error / peak speed",
    "lid_driven_cavity": "RMS deviation from Ghia / lid speed",
}


def _variant_order(df, reference=None):
    names = list(dict.fromkeys(df["variant"].astype(str)))
    if reference in names:
        names.remove(reference)
        names.insert(0, reference)
    return names


def _present(styles, df):
    """The styles of the variants that appear in ``df`` (colours stay those of the full variant list)."""
    present = set(df["variant"].astype(str))
    return {k: v for k, v in styles.items() if k in present}


def _positive(series):
    values = pd.to_numeric(series, errors="coerce")
    return values.where(values > 0)


def _order_of(orders, scene, variant):
    if orders is None or len(orders) == 0:
        return math.nan, math.nan
    row = orders[(orders["scene"] == scene) & (orders["variant"].astype(str) == str(variant))]
    if row.empty:
        return math.nan, math.nan
    return float(row["order"].iloc[0]), float(row["C"].iloc[0])


def _target_line(ax, target, label="target"):
    if target is not None and np.isfinite(target) and target > 0:
        ax.axhline(target, color="0.35", linestyle=":", linewidth=1.0, label=label)


def _log_axes(ax):
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.25)


def _plain_log_ticks(axis):
    """Major ticks at 1, 2, 5 x 10^k labelled as plain numbers, unlabelled minor ticks: readable at any range."""
    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def _resolution_ticks(ax, resolutions):
    """Label the log x axis at the resolutions that were run (plain integers, no minor labels)."""
    ticks = sorted(int(n) for n in resolutions if np.isfinite(n) and n > 0)
    if not ticks:
        return
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks(ticks)
    fmt = ScalarFormatter()
    fmt.set_scientific(False)
    ax.xaxis.set_major_formatter(fmt)
    if len(ticks) == 1:
        ax.set_xlim(ticks[0] / 1.3, ticks[0] * 1.3)


def _legend(ax, n_entries):
    if n_entries > 8:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=6, ncol=1 if n_entries <= 24 else 2)
    else:
        ax.legend(loc="best")


def error_vs_resolution(errors, orders, scene, reference=None, target=None):
    """Log-log error against resolution for one scene: one line per variant, fitted order in the legend."""
    df = errors[errors["scene"] == scene].copy()
    fig, axes = new_figure(SINGLE)
    ax = axes[0, 0]
    styles = _present(variant_styles(_variant_order(errors, reference)), df)
    for name, style in styles.items():
        sub = df[df["variant"].astype(str) == name].sort_values("resolution")
        n = pd.to_numeric(sub["resolution"], errors="coerce").to_numpy(float)
        e = _positive(sub["error"]).to_numpy(float)
        ok = np.isfinite(n) & np.isfinite(e)
        p, c = _order_of(orders, scene, name)
        label = f"{name} (p = {p:.2f})" if np.isfinite(p) else f"{name} (p: n/a)"
        ax.plot(n[ok], e[ok], linestyle="-", label=label, **style)
        if np.isfinite(p) and np.isfinite(c) and ok.sum() >= 2:
            grid = np.geomspace(n[ok].min(), n[ok].max(), 20)
            ax.plot(grid, c * grid ** (-p), linestyle="--", linewidth=0.8, color=style["color"], alpha=0.7)
    _target_line(ax, target)
    _log_axes(ax)
    _resolution_ticks(ax, pd.to_numeric(df["resolution"], errors="coerce").dropna().unique())
    ax.set_xlabel(f"resolution {RESOLUTION_LABEL.get(scene, 'n')}")
    ax.set_ylabel(ERROR_LABEL.get(scene, "error"))
    ax.set_title(f"{scene_title(scene)}: error vs resolution")
    _legend(ax, len(styles) + 1)
    return fig


def _runtime_axes(ax, df, scene, reference=None, target=None, legend=True, annotate=True, names=None):
    styles = _present(variant_styles(names or _variant_order(df, reference)), df)
    for name, style in styles.items():
        sub = df[df["variant"].astype(str) == name].sort_values("resolution")
        t = _positive(sub["wall_time_s"]).to_numpy(float)
        e = _positive(sub["error"]).to_numpy(float)
        ok = np.isfinite(t) & np.isfinite(e)
        ax.plot(t[ok], e[ok], linestyle="-", label=name, **style)
        if annotate:
            for ti, ei, ni in zip(t[ok], e[ok], sub["resolution"].to_numpy()[ok]):
                ax.annotate(f"{int(ni)}", (ti, ei), textcoords="offset points", xytext=(3, 3), fontsize=6.5,
                            color=style["color"])
    _target_line(ax, target)
    _log_axes(ax)
    _plain_log_ticks(ax.xaxis)
    ax.set_xlabel("wall time per run [s]")
    ax.set_ylabel(ERROR_LABEL.get(scene, "error"))
    ax.set_title(scene_title(scene))
    if legend:
        _legend(ax, len(styles) + 1)


def error_vs_runtime(errors, scene, reference=None, target=None):
    """Log-log error against wall time of the run for one scene: one line per variant, points labelled by
    resolution. Shows what accuracy each variant buys per second of computing."""
    df = errors[errors["scene"] == scene]
    fig, axes = new_figure(SINGLE)
    _runtime_axes(axes[0, 0], df, scene, reference, target, names=_variant_order(errors, reference))
    axes[0, 0].set_title(f"{scene_title(scene)}: error vs run time")
    return fig


def runtime_panel(errors, scenes, reference=None, targets=None):
    """Error against run time for every scene, one panel each (2 x 2 for the four validation scenes)."""
    scenes = list(scenes)
    ncols = 2 if len(scenes) > 1 else 1
    nrows = max(1, math.ceil(len(scenes) / ncols))
    size = PANEL_2x2 if nrows > 1 else (WIDE if ncols == 2 else SINGLE)
    fig, axes = new_figure(size, nrows=nrows, ncols=ncols)
    targets = targets or {}
    for i, scene in enumerate(scenes):
        ax = axes[i // ncols, i % ncols]
        _runtime_axes(ax, errors[errors["scene"] == scene], scene, reference, targets.get(scene),
                      legend=True, annotate=False, names=_variant_order(errors, reference))
    for j in range(len(scenes), nrows * ncols):
        axes[j // ncols, j % ncols].set_visible(False)
    fig.suptitle("Validation error against run time, all scenes", fontsize=11)
    fig.tight_layout()
    return fig


def channel_profiles(profiles, target=None):
    """SPH particles (dots) against the analytic start-up profile (lines) at each snapshot time."""
    scene = str(profiles.attrs.get("scene", ""))
    fig, axes = new_figure(SINGLE)
    ax = axes[0, 0]
    times = np.asarray(profiles["snapshot_time"].values, float)
    colours = variant_styles([f"t{i}" for i in range(len(times))])
    y_line = np.asarray(profiles["y_line"].values, float)
    for i, t in enumerate(times):
        colour = colours[f"t{i}"]["color"]
        ys = np.asarray(profiles["y_sph"].isel(snapshot=i).values, float)
        us = np.asarray(profiles["u_sph"].isel(snapshot=i).values, float)
        ok = np.isfinite(ys) & np.isfinite(us)
        ax.plot(us[ok], ys[ok], linestyle="none", marker=".", markersize=2.0, alpha=0.35, color=colour)
        ue = np.asarray(profiles["u_exact"].isel(snapshot=i).values, float)
        ax.plot(ue, y_line, color=colour, linewidth=1.3, label=f"t = {t:.4g} s")
    ax.set_xlabel(f"u / {profiles.attrs.get('peak_label', 'peak speed')}")
    ax.set_ylabel("y / width")
    ax.set_ylim(0, 1)
    res = f"{profiles.attrs.get('resolution_key', 'n')} = {profiles.attrs.get('resolution', '?')}"
    ax.set_title(f"{scene_title(scene)}: SPH (dots) vs analytic (lines), "
                 f"{profiles.attrs.get('variant', '')} {res}", fontsize=9)
    ax.legend(loc="best")
    return fig


def cavity_centreline(centreline, re=100, title_extra=""):
    """u along the vertical centreline and v along the horizontal one, SPH line against Ghia et al. points."""
    fig, axes = new_figure(WIDE, nrows=1, ncols=2)
    panels = (("u_vertical", "y", "u / lid speed on x = 0.5"), ("v_horizontal", "x", "v / lid speed on y = 0.5"))
    for ax, (line, coord, label) in zip(axes[0], panels):
        sub = centreline[centreline["line"] == line]
        dense = sub[sub["kind"] == "dense"].sort_values("s")
        ghia = sub[sub["kind"] == "ghia"].sort_values("s")
        if line == "u_vertical":
            ax.plot(dense["sph"], dense["s"], color="#0072B2", label="SPH")
            ax.plot(ghia["ghia"], ghia["s"], linestyle="none", marker="o", mfc="none", color="#D55E00",
                    label=f"Ghia et al. (1982), Re = {re:g}")
            ax.set_xlabel(label)
            ax.set_ylabel(coord)
        else:
            ax.plot(dense["s"], dense["sph"], color="#0072B2", label="SPH")
            ax.plot(ghia["s"], ghia["ghia"], linestyle="none", marker="o", mfc="none", color="#D55E00",
                    label=f"Ghia et al. (1982), Re = {re:g}")
            ax.set_xlabel(coord)
            ax.set_ylabel(label)
        ax.legend(loc="best")
    fig.suptitle(f"Lid-driven cavity centrelines {title_extra}".strip(), fontsize=10.5)
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------------------------- scaling
def _scaling_axes(ax, xmax):
    if xmax > 8:
        ax.set_xscale("log")
        ax.set_yscale("log")
        _plain_log_ticks(ax.xaxis)
        _plain_log_ticks(ax.yaxis)
    ax.grid(True, which="both", alpha=0.25)


def scaling_speedup(runs, model, targets=None):
    """(a) strong scaling: speed-up T(1)/T(n) against cores n = ranks x threads, the ideal line n, the cost
    model (dashed) and its calibrated variant (dotted); (b) weak scaling: efficiency T(1)/T(P) at fixed
    particles per rank, ideal 1. ``runs``: analysis.scaling.scaling_table; ``model``: model_table."""
    fig, axes = new_figure(WIDE, nrows=1, ncols=2)
    ax, bx = axes[0]
    strong = runs[runs["study"] == "strong"]
    ms = model[model["study"] == "strong"] if model is not None and len(model) else model
    xmax = max([1.0] + list(pd.to_numeric(strong["cores"], errors="coerce").dropna())
               + (list(ms["ranks"]) if ms is not None and len(ms) else []))
    grid = np.array([1.0, xmax])
    ax.plot(grid, grid, color="0.35", linestyle="-", linewidth=1.0, label="ideal (linear)")
    kinds = [("MPI ranks, 1 thread", strong["threads"] == 1, "o", "#0072B2"),
             ("numba threads, 1 rank", (strong["ranks"] == 1) & (strong["threads"] > 1), "s", "#D55E00"),
             ("ranks x threads", (strong["ranks"] > 1) & (strong["threads"] > 1), "^", "#009E73")]
    for label, mask, marker, colour in kinds:
        sub = strong[mask].sort_values("cores")
        if len(sub):
            ax.plot(sub["cores"], sub["speedup"], marker=marker, color=colour, linestyle="-" if len(sub) > 1 else "none",
                    label=label)
    if ms is not None and len(ms):
        ms = ms.sort_values("ranks")
        ax.plot(ms["ranks"], ms["speedup_model"], color="#CC79A7", linestyle="--", linewidth=1.1,
                label="cost model (MPI ranks)")
        if not np.allclose(ms["speedup_model"], ms["speedup_calibrated"], rtol=1e-6, equal_nan=True):
            ax.plot(ms["ranks"], ms["speedup_calibrated"], color="#CC79A7", linestyle=":", linewidth=1.3,
                    label="model calibrated at the largest run")
    t = (targets or {}).get("scaling_speedup_2ranks")
    if t:
        ax.plot([2], [t], marker="_", markersize=14, color="0.2", linestyle="none", label=f"target at 2 ranks ({t:g})")
    nx = int(strong["nx"].iloc[0]) if len(strong) else None
    _scaling_axes(ax, xmax)
    ax.set_xlabel("cores n (ranks x threads)")
    ax.set_ylabel("speed-up T(1) / T(n)")
    ax.set_title(f"Strong scaling, {nx}$^2$ particles" if nx else "Strong scaling")
    ax.legend(loc="upper left", fontsize=7)

    weak = runs[runs["study"] == "weak"].sort_values("ranks")
    mw = model[model["study"] == "weak"].sort_values("ranks") if model is not None and len(model) else None
    wmax = max([1.0] + list(weak["ranks"]) + (list(mw["ranks"]) if mw is not None and len(mw) else []))
    bx.plot([1, wmax], [1, 1], color="0.35", linewidth=1.0, label="ideal")
    if len(weak):
        bx.plot(weak["ranks"], weak["efficiency"], marker="o", color="#0072B2", label="measured")
    if mw is not None and len(mw):
        bx.plot(mw["ranks"], mw["efficiency_model"], color="#CC79A7", linestyle="--", linewidth=1.1, label="cost model")
        if not np.allclose(mw["efficiency_model"], mw["efficiency_calibrated"], rtol=1e-6, equal_nan=True):
            bx.plot(mw["ranks"], mw["efficiency_calibrated"], color="#CC79A7", linestyle=":", linewidth=1.3,
                    label="model, calibrated")
    if wmax > 8:
        bx.set_xscale("log")
        _plain_log_ticks(bx.xaxis)
    lo = np.nanmin(np.r_[weak["efficiency"].to_numpy(float) if len(weak) else [1.0],
                         mw["efficiency_calibrated"].to_numpy(float) if mw is not None and len(mw) else [1.0], 1.0])
    bx.set_ylim(max(0.0, min(0.5, lo - 0.1)), 1.15)
    per_rank = int(weak["particles_per_rank"].iloc[0]) if len(weak) else None
    bx.set_xlabel("MPI ranks P")
    bx.set_ylabel("weak efficiency T(1) / T(P)")
    bx.set_title(f"Weak scaling, ~{per_rank:,} particles per rank" if per_rank else "Weak scaling")
    bx.legend(loc="lower left", fontsize=7)
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------------------------------------
# Chapter 5: decaying turbulence (inputs: analysis.decaying summaries, ensemble, fields, accuracy datasets)
# ----------------------------------------------------------------------------------------------------------
CLASS_STYLE = {"strong": {"color": "#0072B2", "linewidth": 1.0, "alpha": 0.8},
               "weak": {"color": "#E69F00", "linewidth": 2.2, "alpha": 0.95},
               "none": {"color": "#7B3294", "linewidth": 2.6, "alpha": 0.95}}
VORTICITY_CLIP = 5.0  # Figs. 5.2, 5.4: vorticity clipped to +-5


def _marker_size(n_fluid, ax_inches=2.4, dpi=130):
    """Scatter marker area (points^2) that tiles a panel with ~sqrt(n) particles per side."""
    per_side = max(np.sqrt(max(n_fluid, 1)), 1.0)
    return max((72.0 * ax_inches / per_side) ** 2 * 0.9, 0.3)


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


# ----------------------------------------------------------------------------------------------- anti-clumping
def anticlump_particles(maps, summary):
    """Anti-clumping comparison (Sec. 2.10): one particle map per case (final snapshot; particles whose nearest
    neighbour is closer than the close distance in red), and R_rho(q) of (7.1.1) of every case.

    maps: Dataset with x, y, nn_dp on (case, particle) and R_rho on (case, q) (analysis.clumping.run_clumping);
    summary: the per-case table (case, anticlump_form, close_fraction, ...)."""
    cases = [str(c) for c in maps["case"].values]
    close = float(maps.attrs.get("close_distance_dp", 0.5))
    n = len(cases)
    fig, axes = new_figure((3.0 * n + 3.6, 3.4), nrows=1, ncols=n + 1)
    info = summary.set_index(summary["case"].astype(str))
    styles = variant_styles(cases)
    for i, case in enumerate(cases):
        ax = axes[0, i]
        m = maps.sel(case=case)
        x, y, nn = (np.asarray(m[k].values, float) for k in ("x", "y", "nn_dp"))
        ok = np.isfinite(x)
        near = ok & (nn < close)
        size = _marker_size(ok.sum(), ax_inches=2.6) * 0.35
        ax.scatter(x[ok & ~near], y[ok & ~near], s=size, color="0.35", linewidths=0)
        ax.scatter(x[near], y[near], s=size * 1.6, color="#D55E00", linewidths=0,
                   label=f"nearest neighbour < {close:g} Δp")
        ax.set_aspect("equal")
        ax.grid(False)
        ax.set_xticks([])
        ax.set_yticks([])
        frac = float(info.loc[case, "close_fraction"]) if case in info.index else math.nan
        form = str(info.loc[case, "anticlump_form"]) if case in info.index else ""
        ax.set_title(f"{case} ({form}): {100 * frac:.3g}% clumped", fontsize=8.5)
        if i == 0:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.02), fontsize=7)
    ax = axes[0, n]
    for case in cases:
        r = maps.sel(case=case)
        ax.plot(r["q"].values, r["R_rho"].values, label=case, color=styles[case]["color"])
    h = float(summary["h"].iloc[0]) if "h" in summary else math.nan
    dp = float(summary["dp"].iloc[0]) if "dp" in summary else math.nan
    if np.isfinite(h) and np.isfinite(dp):
        ax.axvline(close * dp / h, color="0.4", linestyle=":", linewidth=0.9)
        ax.axvline(dp / h, color="0.7", linestyle="--", linewidth=0.8)
    ax.axhline(1.0, color="0.7", linewidth=0.8)
    ax.set_xlabel(r"$q = r/h$")
    ax.set_ylabel(r"$R_\rho(q)$ (7.1.1)")
    ax.set_xlim(0, 2)
    ax.legend(loc="lower right", fontsize=7)
    ax.set_title(r"radial particle density (dotted: $r = %g\,\Delta p$, dashed: $\Delta p$)" % close, fontsize=8)
    fig.tight_layout()
    return fig
