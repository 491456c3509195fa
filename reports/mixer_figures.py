"""Chapter 3 figures (the twin-cam mixer): summaries of analysis.twin_cam.mixer_summary in, Figures out.

``runs`` is a list of (run dict, summary) in config order (run dicts of common.smk:mixer_runs: name, role, label,
n, ...). The experiment's photographs and the FEM results the thesis shows beside its SPH panels are not
available: the panels are ours, and each figure's title or caption quotes what the thesis says they show.
"""
from __future__ import annotations

import math

import numpy as np
import yaml

from analysis import twin_cam as tw
from analysis.literature import LITERATURE as L
from analysis.twin_cam import MIXING_COLOURINGS, cam_vertices
from solver.scenes import twin_cam as geometry

from .style import new_figure

COLOURS = ("#c8c8c8", "#1f5fa8")  # colour 0 (the rest), colour 1 (the dyed fluid)
MANIFOLD_DYE = "#e8a33d"  # the blob under the manifolds (not blue: the stable manifolds are)
STABLE = "#1f77b4"  # forward-FTLE ridges
UNSTABLE = "#d62728"  # backward-FTLE ridges


def params_of(summary):
    return yaml.safe_load(summary.attrs["scene_config"])


def casing_outline(params, n=400):
    """The casing wall as two polylines: each circle's arc outside the other disc."""
    c = geometry.barrel_centres(params["width"], params["barrel_radius"])
    R = params["barrel_radius"]
    out = []
    for i, j in ((0, 1), (1, 0)):
        th = np.linspace(0.0, 2.0 * math.pi, n)
        x = c[i, 0] + R * np.cos(th)
        y = c[i, 1] + R * np.sin(th)
        keep = np.hypot(x - c[j, 0], y - c[j, 1]) >= R - 1e-9
        # roll so the kept arc is contiguous
        k = int(np.argmin(keep)) if not keep.all() else 0
        x, y, keep = np.roll(x, -k), np.roll(y, -k), np.roll(keep, -k)
        out.append(np.column_stack([x[keep], y[keep]]))
    return out


def draw_walls(ax, params, t, lw=1.0):
    """The casing and the two cams at time t."""
    for arc in casing_outline(params):
        ax.plot(arc[:, 0], arc[:, 1], color="k", lw=lw)
    for tri in cam_vertices(params, t):
        ax.fill(tri[:, 0], tri[:, 1], facecolor="#555555", edgecolor="k", lw=lw)
    ax.set(aspect="equal", xticks=[], yticks=[], xlim=(-2, params["width"] + 2),
           ylim=(-2, 2 * params["barrel_radius"] + 2))
    ax.grid(False)
    for spine in ax.spines.values():
        spine.set_visible(False)


def marker_size(n):
    """Scatter marker area for n particles filling a panel."""
    return max(0.3, 30000.0 / max(n, 1))


def colour_panel(ax, summary, colour, t, title=None, dye=None):
    """Particles at panel time t coloured by a t = 0 colouring (1 drawn on top)."""
    params = params_of(summary)
    k = int(np.argmin(np.abs(summary["panel_time"].values - t)))
    x, y = summary["panel_x"].values[k], summary["panel_y"].values[k]
    col = summary[f"colour_{colour}"].values
    s = marker_size(int(summary.attrs.get("panel_marker_n", x.size)))  # a thinned set keeps the full set's size
    for c in (0, 1):
        sel = col == c
        ax.scatter(x[sel], y[sel], s=s, color=dye if (c == 1 and dye) else COLOURS[c], linewidths=0,
                   rasterized=True)
    draw_walls(ax, params, float(summary["panel_time"].values[k]))
    ax.set_title(title or f"t = {summary['panel_time'].values[k]:g} s", fontsize=9)


def panel_times(summary, times):
    have = summary["panel_time"].values
    return [t for t in times if np.min(np.abs(have - t)) < 1e-3 * max(1.0, t)]


def geometry_figure(params):
    """Fig. 3.3: the casing and cams at t = 0 with the inferred dimensions."""
    fig, ax = new_figure((8.0, 5.0))
    a = ax[0, 0]
    draw_walls(a, params, 0.0, lw=1.4)
    c = geometry.barrel_centres(params["width"], params["barrel_radius"])
    cu = geometry.cusps(params["width"], params["barrel_radius"])
    R, rc = params["barrel_radius"], params["cam_radius"]
    a.plot(c[:, 0], c[:, 1], "k+", ms=8)
    a.plot(cu[:, 0], cu[:, 1], "o", color="#d62728", ms=4)
    a.annotate(f"cusp ({cu[0, 0]:g}, {cu[0, 1]:.1f}) mm", cu[0], xytext=(cu[0, 0] - 6, cu[0, 1] + 9), fontsize=8,
               arrowprops={"arrowstyle": "->", "lw": 0.6})
    a.annotate("", (c[0, 0] - R, c[0, 1] - R - 1.5), (c[1, 0] + R, c[1, 1] - R - 1.5),
               arrowprops={"arrowstyle": "<->", "lw": 0.6})
    a.text(params["width"] / 2, -4.5, f"W = {params['width']:g} mm", ha="center", fontsize=8)
    a.plot([c[0, 0], c[0, 0] - R * math.cos(math.radians(135))], [c[0, 1], c[0, 1] + R * math.sin(math.radians(135))],
           "k--", lw=0.6)
    a.text(c[0, 0] - 16, c[0, 1] + 14, f"R = {R:g}", fontsize=8)
    a.text(c[1, 0] - 8, c[1, 1] - 6, f"cam circumradius {rc:g}\ntip gap {R - rc:.2f}", fontsize=7, color="w")
    a.text(params["width"] / 2, c[0, 1] - 3, f"centres {c[1, 0] - c[0, 0]:.2f} apart", ha="center", fontsize=7)
    a.set_ylim(-7, 2 * R + 4)
    a.set_title("Fig. 3.3 (inferred; the thesis' drawing has no dimensions), mm", fontsize=9)
    return fig


def blob_figure(summary, times, colour="blob", label=None, reference=None):
    """Figs. 3.4 / 3.5: the dyed blob (or rectangle) at the figure times, SPH (top) and, given the reference
    panels (analysis.mixer_reference.reference_panels), the same colouring carried by the Stokes flow below."""
    rows = [(f"SPH{', ' + label if label else ''}", summary)] + (
        [("Stokes reference", reference)] if reference is not None else [])
    return rows_figure(rows, times, colour)


def rows_figure(rows, times, colour="blob"):
    """Figs. 3.6 and the viscosity / method comparisons: one row per run, the figure times across."""
    times = panel_times(rows[0][1], times)
    fig, ax = new_figure((4.0 * len(times), 3.0 * len(rows)), len(rows), len(times))
    for i, (label, s) in enumerate(rows):
        for j, t in enumerate(times):
            if np.min(np.abs(s["panel_time"].values - t)) < 1e-3 * max(1.0, t):
                colour_panel(ax[i, j], s, colour, t, f"{label}, t = {t:g} s")
            else:
                ax[i, j].axis("off")
    return fig


def ftle_case(summary, t0, direction):
    """Index of the FTLE field of (t0, direction), or None."""
    if "ftle" not in summary:
        return None
    t = summary["ftle_t0"].values
    d = summary["ftle_direction"].values
    k = np.flatnonzero((np.abs(t - t0) < 1e-3 * max(1.0, t0)) & (d == direction))
    return int(k[0]) if k.size else None


def ftle_panel(ax, summary, k, vmax=None):
    params = params_of(summary)
    x, y, f = (summary[n].values[k] for n in ("ftle_x", "ftle_y", "ftle"))
    ok = np.isfinite(f)
    vmax = vmax or float(np.nanquantile(f, 0.995))
    sc = ax.scatter(x[ok], y[ok], c=f[ok], s=marker_size(ok.sum()), cmap="magma", vmin=0.0, vmax=vmax,
                    linewidths=0, rasterized=True)
    t0 = float(summary["ftle_t0"].values[k])
    draw_walls(ax, params, t0)
    T = summary.attrs["ftle_horizon"] * int(summary["ftle_direction"].values[k])
    ax.set_title(f"FTLE, t0 = {t0:g} s, T = {T:+g} s", fontsize=9)
    return sc


def ftle_figure(summary):
    """Fig. 3.7: forward FTLE (t0 = 0, T = +1 revolution) and backward (t0 = T, T = -1 revolution); below, beyond
    the thesis, the forward FTLE's histograms and its log-stretch against the horizon."""
    T = summary.attrs["ftle_horizon"]
    cases = [k for k in (ftle_case(summary, 0.0, 1), ftle_case(summary, T, -1)) if k is not None]
    growth = "ftle_hist" in summary
    rows = max(len(cases), 1) + (2 if growth else 0)
    fig, ax = new_figure((6.0, 3.4 * rows), rows, 1, layout="constrained")
    for i, k in enumerate(cases):
        sc = ftle_panel(ax[i, 0], summary, k)
        fig.colorbar(sc, ax=ax[i, 0], shrink=0.8, label="σ (1/s)")
    if growth:
        ftle_growth_panels(ax[len(cases), 0], ax[len(cases) + 1, 0], summary)
    return fig


def ftle_growth_panels(a_hist, a_growth, summary):
    """(a) histograms of the forward FTLE from t0 = 0 at each horizon; (b) the median and 90th percentile of the
    log-stretch sigma T against T, with the line through the origin and the last median (steady stretching)."""
    hs = summary["growth_horizon"].values
    cmap = __import__("matplotlib").colormaps["viridis"]
    for j, T in enumerate(hs):
        a_hist.plot(summary["ftle_bin"].values, summary["ftle_hist"].values[j], color=cmap(j / max(len(hs) - 1, 1)),
                    label=f"T = {T:g} s")
    a_hist.set(xlabel="σ (1/s)", ylabel="density", title="forward FTLE from t0 = 0: histograms (beyond the thesis)")
    a_hist.legend(fontsize=7)
    med, q90 = summary["ftle_stretch_median"].values, summary["ftle_stretch_q90"].values
    a_growth.plot(hs, med, "o-", label="median σT")
    a_growth.plot(hs, q90, "s-", label="90th percentile σT")
    a_growth.plot([0.0, hs[-1]], [0.0, med[-1]], "k:", lw=0.8, label="steady stretching (through the last median)")
    a_growth.set(xlabel="horizon T (s)", ylabel="σT = ln s_max", title="log-stretch against the horizon")
    a_growth.legend(fontsize=7)
    for a in (a_hist, a_growth):
        a.title.set_fontsize(9)


def ridges(summary, t0, direction):
    """The ridge polylines of one FTLE field."""
    sel = (np.abs(summary["ridge_t0"].values - t0) < 1e-3 * max(1.0, t0)) & \
          (summary["ridge_direction"].values == direction)
    ids = summary["ridge_line"].values[sel]
    x, y = summary["ridge_x"].values[sel], summary["ridge_y"].values[sel]
    return [np.column_stack([x[ids == i], y[ids == i]]) for i in np.unique(ids)]


def crossings(summary, t0, persistent=False):
    sel = np.abs(summary["crossing_t0"].values - t0) < 1e-3 * max(1.0, t0)
    if persistent:
        sel &= tw.crossing_persistent(summary)
    return summary["crossing_x"].values[sel], summary["crossing_y"].values[sel]


def periodic_points_at(reference, t, kind="hyperbolic"):
    """(x, y) arrays of the Stokes reference's periodic points of `kind` for the period map from t (none without
    a reference or before the reference found any)."""
    if reference is None or "periodic_t0" not in reference:
        return np.zeros(0), np.zeros(0)
    sel = (np.abs(reference["periodic_t0"].values - t) < 1e-3 * max(1.0, t)) & (
        reference["periodic_kind"].values == kind)
    return reference["periodic_x"].values[sel], reference["periodic_y"].values[sel]


def manifold_figure(summary, times, colour="blob", reference=None):
    """Fig. 3.8: stable (forward-FTLE ridges) and unstable (backward-FTLE ridges) manifolds over the blob at each
    manifold time, with their crossings (homoclinic points) and the Stokes reference's hyperbolic point."""
    times = [t for t in times if ftle_case(summary, t, 1) is not None and ftle_case(summary, t, -1) is not None
             and np.min(np.abs(summary["panel_time"].values - t)) < 1e-3 * max(1.0, t)]
    n = max(len(times), 1)
    fig, ax = new_figure((6.0, 3.9 * n), n, 1, layout="constrained")
    for i, t in enumerate(times):
        a = ax[i, 0]
        colour_panel(a, summary, colour, t, dye=MANIFOLD_DYE)
        for direction, c, lab in ((1, STABLE, "stable (forward-FTLE ridge)"), (-1, UNSTABLE, "unstable (backward)")):
            for j, ln in enumerate(ridges(summary, t, direction)):
                a.plot(ln[:, 0], ln[:, 1], color=c, lw=1.0, label=lab if j == 0 else None)
        cx, cy = crossings(summary, t)
        a.plot(cx, cy, "k.", ms=3, label=f"{cx.size} crossings")
        if summary.attrs.get("persistence_variants"):
            px, py = crossings(summary, t, persistent=True)
            a.plot(px, py, "o", mfc="none", mec="k", ms=6, ls="none",
                   label=f"{px.size} persistent over the ridge settings")
        hx, hy = periodic_points_at(reference, t)
        if hx.size:
            a.plot(hx, hy, marker="*", color="gold", mec="k", ms=10, ls="none",
                   label="Stokes period map's hyperbolic point")
        a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.01), ncol=3, frameon=False)
        a.set_title(f"manifolds at t = {t:g} s (FTLE over ±{summary.attrs['ftle_horizon']:g} s)", fontsize=9)
    return fig


def poincare_figure(summary, reference):
    """Beyond the thesis: the Poincare section of the Stokes reference (its period map iterated from a seed lattice)
    at the first manifold time, chaotic orbits grey, regular ones (the islands) coloured, with the periodic points."""
    t0 = float(reference.attrs["poincare_t0"])
    px, py = reference["poincare_x"].values, reference["poincare_y"].values
    chaotic = reference["poincare_chaotic"].values.astype(bool)
    fig, ax = new_figure((7.0, 3.6), 1, 1, layout="constrained")
    a = ax[0, 0]
    a.plot(px[:, chaotic].ravel(), py[:, chaotic].ravel(), ",", color="0.55", ls="none")
    cmap = __import__("matplotlib").colormaps["tab20"]
    for j, k in enumerate(np.flatnonzero(~chaotic)):
        a.plot(px[:, k], py[:, k], ".", ms=1.5, color=cmap(j % 20), ls="none")
    draw_walls(a, params_of(summary), t0)
    for kind, style in (("hyperbolic", dict(marker="x", color="k", ms=8, mew=2)),
                        ("elliptic", dict(marker="o", mfc="none", mec="k", ms=8, mew=1.5))):
        hx, hy = periodic_points_at(reference, t0, kind)
        a.plot(hx, hy, ls="none", label=f"{kind} periodic point ({hx.size})", **style)
    a.plot([], [], ".", color="0.55", label=f"chaotic seeds ({chaotic.sum()})")
    a.plot([], [], ".", color=cmap(0), label=f"regular seeds ({(~chaotic).sum()})")
    a.set_aspect("equal")
    a.set_title(f"Stokes reference, Poincaré section from t = {t0:g} s ({px.shape[0] - 1} periods of "
                f"{reference.attrs['period']:g} s)", fontsize=9)
    a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.02), ncol=2, frameon=False)
    return fig


def counter_figure(summary):
    """Fig. 3.9: counter-rotating cams, left/right colouring at 0 and counter_time, FTLE over +-T."""
    tc = summary.attrs["counter_time"]
    T = summary.attrs["ftle_horizon"]
    times = panel_times(summary, [0.0, tc])
    cases = [k for k in (ftle_case(summary, 0.0, 1), ftle_case(summary, T, -1)) if k is not None]
    n = len(times) + len(cases)
    fig, ax = new_figure((6.0, 3.2 * n), n, 1)
    for i, t in enumerate(times):
        colour_panel(ax[i, 0], summary, "chambers", t, f"left/right colouring, t = {t:g} s")
        ax[i, 0].axvline(summary.attrs.get("width", params_of(summary)["width"]) / 2, color="k", lw=0.5, ls=":")
    for j, k in enumerate(cases):
        sc = ftle_panel(ax[len(times) + j, 0], summary, k)
        fig.colorbar(sc, ax=ax[len(times) + j, 0], shrink=0.8, label="σ (1/s)")
    return fig


def mixing_map_figure(summary):
    """Figs. 3.10-3.11: the chamber and inner colourings at 0 and map_time, and M at map_time (L = map_length)."""
    tm = summary.attrs["map_time"]
    has_map = "mixing_map" in summary
    times = panel_times(summary, [0.0, tm])
    cols = len(times) + (1 if has_map else 0)
    fig, ax = new_figure((4.0 * cols, 3.0 * len(MIXING_COLOURINGS)), len(MIXING_COLOURINGS), cols)
    for i, name in enumerate(MIXING_COLOURINGS):
        for j, t in enumerate(times):
            colour_panel(ax[i, j], summary, name, t, f"{name}, t = {t:g} s")
        if has_map:
            a = ax[i, cols - 1]
            k = int(np.argmin(np.abs(summary["panel_time"].values - tm)))
            x, y = summary["panel_x"].values[k], summary["panel_y"].values[k]
            m = summary["mixing_map"].values[i]
            sc = a.scatter(x, y, c=m, s=marker_size(x.size), cmap="viridis", vmin=0, vmax=1, linewidths=0,
                           rasterized=True)
            draw_walls(a, params_of(summary), float(summary["panel_time"].values[k]))
            a.set_title(f"M, t = {tm:g} s, L = {summary.attrs['map_length']:g} mm\n(mean {np.mean(m):.2f})",
                        fontsize=8)
            fig.colorbar(sc, ax=a, shrink=0.8)
    return fig


def mixing_curves_figure(main, long=None):
    """Fig. 3.12: mean M against time for each L, both colourings; the long run (coarser) dashed. Below, beyond the
    thesis, Danckwerts' intensity of segregation from the same discs, with its floor (the permuted colouring)."""
    seg = "segregation" in main
    fig, ax = new_figure((12.0, 8.0 if seg else 4.2), 2 if seg else 1, 2)
    lengths = main["length"].values
    cmap = __import__("matplotlib").colormaps["viridis"]
    for i, name in enumerate(MIXING_COLOURINGS):
        a = ax[0, i]
        for j, Lm in enumerate(lengths):
            c = cmap(j / max(len(lengths) - 1, 1))
            judged = "resolved" not in main or bool(main["resolved"].values[j])
            a.plot(main["time"].values, main["mean_mixing"].values[i, :, j], color=c, ls="-" if judged else ":",
                   label=f"L = {Lm:g} mm, plateau {_fmt_time(main['plateau_time'].values[i, j])}" if judged
                   else f"L = {Lm:g} mm, below {main.attrs['min_length_dp']:g} Δp: not judged")
            if "mixing_ceiling" in main:  # what a perfectly mixed colouring reads at this L
                a.axhline(float(main["mixing_ceiling"].values[i, j]), color=c, lw=0.6, ls=(0, (1, 3)))
            if long is not None and Lm in long["length"].values:
                jl = int(np.flatnonzero(long["length"].values == Lm)[0])
                a.plot(long["time"].values, long["mean_mixing"].values[i, :, jl], color=c, ls="--", lw=1.0)
        thesis = L["ch3_plateau"].text if name == "chambers" else L["ch3_inner_slow"].text
        a.set(xlabel="t (s)", ylabel="mean M", ylim=(0, 1.02),
              title=f"{name} colouring — thesis: {'plateau ' if name == 'chambers' else ''}{thesis}")
        a.title.set_fontsize(9)
        a.legend(fontsize=7, loc="lower right")
        if seg:
            segregation_panel(ax[1, i], main, i, name, long, cmap)
    if long is not None:
        fig.text(0.5, 0.005, f"dashed: the long run at {long.attrs['n_fluid']} particles (coarser); dotted "
                 "horizontal lines: M_ceil (and I's floor), a random permutation of the colouring", ha="center",
                 fontsize=8)
    return fig


def segregation_panel(a, main, i, name, long, cmap):
    """Danckwerts' I(t) per L for colouring i (log scale), its floor dotted, the long run dashed."""
    lengths = main["length"].values
    for j, Lm in enumerate(lengths):
        c = cmap(j / max(len(lengths) - 1, 1))
        judged = "resolved" not in main or bool(main["resolved"].values[j])
        done = float(main["segregation_removed"].values[i, -1, j])
        a.semilogy(main["time"].values, main["segregation"].values[i, :, j], color=c, ls="-" if judged else ":",
                   label=f"L = {Lm:g} mm: {100 * done:.0f} % of the fall to the floor" if judged and np.isfinite(done)
                   else f"L = {Lm:g} mm: not judged")
        a.axhline(float(main["segregation_floor"].values[i, j]), color=c, lw=0.6, ls=(0, (1, 3)))
        if long is not None and "segregation" in long and Lm in long["length"].values:
            jl = int(np.flatnonzero(long["length"].values == Lm)[0])
            a.semilogy(long["time"].values, long["segregation"].values[i, :, jl], color=c, ls="--", lw=1.0)
    a.set(xlabel="t (s)", ylabel="Danckwerts' I",
          title=f"{name} colouring: intensity of segregation (beyond the thesis)")
    a.title.set_fontsize(9)
    a.legend(fontsize=7, loc="lower left")


def _fmt_time(t):
    return "not reached" if not np.isfinite(t) else f"{t:.0f} s"


def all_figures(runs, reference=None):
    """Every chapter-3 figure the runs allow, keyed as the plot rule's outputs (common.smk MIXER_FIGURE_NAMES
    without the mixer_ prefix)."""
    by_role = {}
    for r, s in runs:
        by_role.setdefault(r["role"], []).append((r, s))
    main_r, main = by_role["main"][0]
    ftimes = sorted({float(t) for t in main["ftle_t0"].values}) if "ftle_t0" in main else []
    blob_times = _figure_times(main)
    out = {
        "geometry": geometry_figure(params_of(main)),
        "blob": blob_figure(main, blob_times, "blob", main_r["label"], reference),
        "rectangle": blob_figure(main, blob_times, "rectangle", main_r["label"], reference),
        "ftle": ftle_figure(main),
        "manifolds": manifold_figure(main, [t for t in ftimes if t > 0], reference=reference),
        "mixing_maps": mixing_map_figure(main),
        "mixing_curves": mixing_curves_figure(main, by_role.get("long", [(None, None)])[0][1]),
    }
    if "resolution" in by_role:
        rows = sorted([(main_r, main)] + by_role["resolution"], key=lambda rs: rs[0]["n"])
        out["resolution"] = rows_figure([(r["label"], s) for r, s in rows], blob_times)
    if "viscosity" in by_role:
        rows = list(by_role["viscosity"])
        if len(rows) == 1 and rows[0][0]["n"] == main_r["n"]:  # a single check run beside the main run
            rows = [(main_r, main)] + rows
        out["viscosity"] = rows_figure([(r["label"], s) for r, s in rows], blob_times)
    if "counter" in by_role:
        out["counter"] = counter_figure(by_role["counter"][0][1])
    if reference is not None and "poincare_x" in reference:
        out["poincare"] = poincare_figure(main, reference)
    if "compare" in by_role:
        out["compare"] = rows_figure([(main_r["label"] + " (thesis method)", main)]
                                     + [(r["label"], s) for r, s in by_role["compare"]], blob_times)
    return out


def _figure_times(summary):
    """The blob panel times (config mixer.figure_times the run reached)."""
    return [float(v) for v in np.atleast_1d(summary.attrs["figure_times"])]
