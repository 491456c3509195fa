"""Figure builders: analysis outputs (DataFrames / xarray Datasets) in, matplotlib Figures out.

Never reruns a simulation and never reads a run file: the inputs are the tables and datasets that the analysis
step wrote (results/analysis/). Each builder returns the Figure; ``reports.style.save_figure`` writes it.

Input layouts
-------------
errors : one row per run (analysis.validation.validation_table plus our ``variant`` name): scene, variant,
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
