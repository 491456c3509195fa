"""Parallel-scaling figure builder (Sec. 2.12, Fig. 2.5): analysis.scaling's run and model tables in, a matplotlib
Figure out; ``reports.style.save_figure`` writes it."""
from __future__ import annotations

import numpy as np
import pandas as pd

from .style import WIDE, _plain_log_ticks, new_figure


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
