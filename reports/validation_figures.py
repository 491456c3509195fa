"""Validation figure builders: analysis outputs (DataFrames / xarray Datasets) in, matplotlib Figures out.

The benchmarks of chapter 2's formulation (the four scenes' errors, orders, run times, profiles and centrelines) and
the anti-clumping comparison of Sec. 2.10, as the report's Validation section shows them. Never reruns a simulation
and never reads a run file: the inputs are the tables and datasets that the analysis step wrote (results/analysis/).
Each builder returns the Figure; ``reports.style.save_figure`` writes it.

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
from matplotlib.ticker import NullFormatter, NullLocator, ScalarFormatter

from .style import (PANEL_2x2, SINGLE, WIDE, _log_axes, _marker_size, _plain_log_ticks, new_figure, scene_title,
                    variant_styles)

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
