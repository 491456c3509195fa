"""House figure style: one matplotlib look for every figure of the report, colours fixed per variant.

Figures are written with the Agg backend (no display needed), at a fixed size and dpi, without timestamps in
the PNG metadata, so a rerun on the same data gives the same bytes.
"""
from __future__ import annotations

import matplotlib
import numpy as np

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import cycler  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

DPI = 130
SINGLE = (5.6, 4.0)   # one panel
WIDE = (9.6, 4.0)     # two panels side by side
PANEL_2x2 = (9.6, 7.6)

# Okabe-Ito colour-blind-safe palette, then tab20 for large factorial designs
PALETTE = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]

SCENE_TITLES = {
    "taylor_green": "Taylor–Green vortex",
    "couette": "Couette flow (start-up)",
    "poiseuille": "Poiseuille flow (start-up)",
    "lid_driven_cavity": "Lid-driven cavity",
}

RC = {
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "font.size": 9.5,
    "axes.titlesize": 10.5,
    "axes.labelsize": 9.5,
    "legend.fontsize": 8,
    "legend.frameon": False,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "lines.linewidth": 1.5,
    "lines.markersize": 5,
    "axes.prop_cycle": cycler(color=PALETTE),
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.05,
}


def apply_style():
    """Set the house rcParams (idempotent)."""
    plt.rcParams.update(RC)


def scene_title(scene):
    return SCENE_TITLES.get(scene, str(scene).replace("_", " "))


def variant_styles(names):
    """Stable colour and marker for each variant name, in the order given (first = reference)."""
    names = list(dict.fromkeys(names))
    if len(names) <= len(PALETTE):
        colours = PALETTE
    else:
        cmap = plt.get_cmap("tab20")
        colours = [matplotlib.colors.to_hex(cmap(i % 20)) for i in range(len(names))]
    return {n: {"color": colours[i % len(colours)], "marker": MARKERS[i % len(MARKERS)]}
            for i, n in enumerate(names)}


def new_figure(size=SINGLE, nrows=1, ncols=1, **kw):
    apply_style()
    fig, axes = plt.subplots(nrows, ncols, figsize=size, squeeze=False, **kw)
    return fig, axes


def panel_grid(n, panel=(4.8, 3.6), max_cols=2):
    """A figure of n panels, at most max_cols per row: (fig, [axes of the n panels]); the spare ones are off."""
    cols = max(1, min(n, max_cols))
    rows = int(np.ceil(n / cols)) if n else 1
    fig, ax = new_figure((panel[0] * cols, panel[1] * rows), rows, cols, layout="constrained")
    flat = list(ax.ravel())
    for a in flat[n:]:
        a.axis("off")
    return fig, flat[:n]


def save_figure(fig, path):
    """Write a PNG without a timestamp; close the figure."""
    fig.savefig(path, format="png", metadata={"Software": None})
    plt.close(fig)
    return path


# ------------------------------------------------------------------------- axis helpers the figure modules share
def _log_axes(ax):
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.25)


def _plain_log_ticks(axis):
    """Major ticks at 1, 2, 5 x 10^k labelled as plain numbers, unlabelled minor ticks: readable at any range."""
    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def _marker_size(n_fluid, ax_inches=2.4, dpi=130):
    """Scatter marker area (points^2) that tiles a panel with ~sqrt(n) particles per side."""
    per_side = max(np.sqrt(max(n_fluid, 1)), 1.0)
    return max((72.0 * ax_inches / per_side) ** 2 * 0.9, 0.3)
