"""Chapter 5 beyond the thesis: SPH against the spectral reference from the same initial field.

Inputs: the comparison table (analysis.same_field.comparison_table rows of every field, columns name, field, option,
n, err_*), the series file (variables <run>__<name>, the spectral reference's under spectral_<field>__...), the
spectral reference files (vorticity snapshots) and, for the vorticity panels, the SPH run files of the largest n.
"""
from __future__ import annotations

import math

import numpy as np

from .style import new_figure

SPECTRAL = "k"


def series_of(series, prefix):
    """{name: values} of one run's (or spectral reference's) variables in the merged series file."""
    out = {}
    for var in series.variables:
        if var.startswith(prefix + "__"):
            out[var[len(prefix) + 2:]] = np.asarray(series[var].values)
    return out


def runs_of(table, field, option=None):
    """Rows of one field (and option), SPH runs only, by n."""
    sel = (table["field"] == field) & (table["option"] != "spectral")
    if option is not None:
        sel &= table["option"] == option
    return table[sel].sort_values("n")


def _shades(count, cmap):
    import matplotlib

    cm = matplotlib.colormaps[cmap]
    return [cm(0.45 + 0.5 * i / max(1, count - 1)) for i in range(count)]


def _curves(ax, series, rows, key, cmap, ls="-", label_fmt="{option}, n = {n}", time_key="time"):
    for (_, r), c in zip(rows.iterrows(), _shades(len(rows), cmap)):
        s = series_of(series, r["name"])
        ax.plot(s[time_key], s[key], color=c, ls=ls, lw=1.4, label=label_fmt.format(option=r["option"], n=int(r["n"])))


def energy_figure(table, series, fields, highlight):
    """E/E(0) against t (top) and its relative error against the spectral curve (bottom), one column per field."""
    fig, axes = new_figure(size=(5.2 * len(fields), 7.0), nrows=2, ncols=len(fields))
    for j, f in enumerate(fields):
        ref = series_of(series, f"spectral_{f['field']}")
        top, bot = axes[0, j], axes[1, j]
        top.plot(ref["time"], ref["energy_norm"], color=SPECTRAL, lw=2.4, label="spectral reference")
        for option, cmap, ls in ((highlight, "Blues", "-"), ("thesis", "Reds", "--")):
            rows = runs_of(table, f["field"], option)
            _curves(top, series, rows, "energy_norm", cmap, ls)
            for (_, r), c in zip(rows.iterrows(), _shades(len(rows), cmap)):
                s = series_of(series, r["name"])
                spec = np.interp(s["time"], ref["time"], ref["energy_norm"])
                bot.plot(s["time"], 100 * (s["energy_norm"] / spec - 1), color=c, ls=ls, lw=1.4)
        for lim in (-10, 10):
            bot.axhline(lim, color="0.6", lw=0.8, ls=":")
        bot.axhline(0, color=SPECTRAL, lw=1.0)
        top.set_title(f"field: {f['field']}")
        top.set_ylabel("E / E(0)")
        top.set_ylim(bottom=0)
        bot.set_ylabel("SPH / spectral − 1 (%)")
        bot.set_xlabel("t")
        top.legend(fontsize=7, ncol=2)
    return fig


def k2_figure(table, series, fields, highlight):
    """<k^2>: the spectral Z/E (line), the SPH thesis measure Z/E (filled) and the resolved Z/E_filtered (open) at the
    snapshots of the largest-n run of the highlighted option and of the thesis' method; the noise fraction below."""
    fig, axes = new_figure(size=(5.2 * len(fields), 7.0), nrows=2, ncols=len(fields))
    for j, f in enumerate(fields):
        ref = series_of(series, f"spectral_{f['field']}")
        top, bot = axes[0, j], axes[1, j]
        top.plot(ref["time"], ref["k2"], color=SPECTRAL, lw=2.4, label="spectral Z/E")
        for option, colour in ((highlight, "#1f5fa8"), ("thesis", "#c0392b")):
            rows = runs_of(table, f["field"], option)
            if rows.empty:
                continue
            r = rows.iloc[-1]
            s = series_of(series, r["name"])
            st = s["snapshot_time"]
            top.plot(st, s["k2"], "o", color=colour, label=f"{option}, n = {int(r['n'])}: Z/E (thesis measure)")
            top.plot(st, s["k2_resolved"], "o", mfc="none", color=colour, label="… Z/E_filtered (resolved)")
            bot.plot(st, s["noise_fraction"], "o-", color=colour, label=f"{option}, n = {int(r['n'])}")
        top.set_yscale("log")
        top.set_ylabel("⟨k²⟩ (integer wavenumbers)")
        top.set_title(f"field: {f['field']}")
        top.legend(fontsize=7)
        bot.set_ylabel("1 − E_filtered / E")
        bot.set_xlabel("t")
        bot.legend(fontsize=7)
    return fig


def angular_momentum_figure(table, series, fields, highlight):
    fig, axes = new_figure(size=(5.2 * len(fields), 3.8), ncols=len(fields))
    for j, f in enumerate(fields):
        ax = axes[0, j]
        ref = series_of(series, f"spectral_{f['field']}")
        ax.plot(ref["time"], ref["L_tilde"], color=SPECTRAL, lw=2.4, label="spectral reference")
        for option, cmap, ls in ((highlight, "Blues", "-"), ("thesis", "Reds", "--")):
            _curves(ax, series, runs_of(table, f["field"], option), "L_tilde", cmap, ls)
        ax.set_title(f"field: {f['field']}")
        ax.set_xlabel("t")
        ax.set_ylabel("L̃ = L / √(2EI)")
        ax.legend(fontsize=7, ncol=2)
    return fig


def errors_figure(table, orders, field, times, highlight):
    """|E/E(0) error| against n at each time (with the fitted order), and every option's error up to t = 2
    against its cost per step (the variants at one n)."""
    fig, axes = new_figure(size=(10.4, 4.2), ncols=2)
    a, b = axes[0]
    markers = "osD^v<>"
    for option, ls in ((highlight, "-"), ("thesis", "--")):
        rows = runs_of(table, field, option)
        for t, mk in zip(times, markers):
            col = f"err_E_t{t:g}"
            ok = rows[col].notna()
            if ok.sum() < 1:
                continue
            a.loglog(rows["n"][ok], 100 * rows[col][ok].abs(), ls=ls, marker=mk, label=f"{option}, t = {t:g}")
    a.set_xlabel("n (particles per side)")
    a.set_ylabel("|E/E(0) SPH / spectral − 1| (%)")
    a.axhline(10, color="0.6", lw=0.8, ls=":")
    a.legend(fontsize=7, ncol=2)
    sub = table[(table["field"] == field) & (table["option"] != "spectral")]
    n_var = sub.groupby("n")["option"].nunique().idxmax()
    var = sub[sub["n"] == n_var]
    for t, mk in zip([t for t in times if t <= 2], markers):
        col = f"err_E_t{t:g}"
        b.scatter(var["step_time_ms"], 100 * var[col], marker=mk, label=f"t = {t:g}")
    from .captions.same_field import ref_time

    ref_col = f"err_E_t{ref_time(times):g}"
    for _, r in var.iterrows():
        y = r.get(ref_col, math.nan)
        if np.isfinite(y):
            b.annotate(r["option"], (r["step_time_ms"], 100 * y), fontsize=7, xytext=(3, 3), textcoords="offset points")
    b.axhline(0, color=SPECTRAL, lw=1.0)
    b.set_xlabel(f"step time (ms, one thread, n = {int(n_var)})")
    b.set_ylabel("E/E(0) SPH / spectral − 1 (%)")
    b.set_title(f"the options at n = {int(n_var)}")
    b.legend(fontsize=7)
    return fig


def vorticity_figure(spectral_ds, sph_panels, times):
    """Vorticity at the given times: the spectral reference on its grid, then each SPH run (particles coloured by
    the least-squares vorticity of Sec. 5.3.1); one colour range per column, +-the 98th percentile of the spectral
    |omega| at that time. ``sph_panels``: list of (label, run dataset); a run without that time leaves its panel
    empty."""
    from analysis.turbulence import vorticity

    rows = 1 + len(sph_panels)
    fig, axes = new_figure(size=(2.6 * len(times), 2.6 * rows + 0.4), nrows=rows, ncols=len(times))
    st = np.asarray(spectral_ds["snapshot_time"].values, float)
    x = spectral_ds["x"].values
    for j, t in enumerate(times):
        k = int(np.argmin(np.abs(st - t)))
        w_spec = spectral_ds["omega"].values[k]
        lim = float(np.percentile(np.abs(w_spec), 98)) or 1.0
        ax = axes[0, j]
        ax.pcolormesh(x, x, w_spec, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
        ax.set_title(f"spectral, t = {st[k]:g} (±{lim:.3g})", fontsize=8)
        for i, (label, ds) in enumerate(sph_panels, start=1):
            ax = axes[i, j]
            sts = np.asarray(ds["snapshot_time"].values, float)
            k = int(np.argmin(np.abs(sts - t)))
            if abs(sts[k] - t) > 1e-6:
                ax.set_title(f"{label}: ends at t = {sts[-1]:g}", fontsize=8)
                continue
            snap = ds.isel(snapshot=k)
            kind = np.asarray(ds["kind"].values)
            f = kind == 0
            xs, ys, us, vs = (np.asarray(snap[c].values, float) for c in ("x", "y", "u", "v"))
            w = vorticity(xs, ys, us, vs, float(ds.attrs["h"]))
            size = (90.0 * float(ds.attrs["dp"])) ** 2  # markers that tile the 2.6-inch panel (points^2)
            ax.scatter(xs[f], ys[f], c=w[f], s=size, marker="s", cmap="RdBu_r", vmin=-lim, vmax=lim, linewidths=0)
            ax.set_title(f"{label}, t = {sts[k]:g}", fontsize=8)
    for ax in axes.ravel():
        ax.set_aspect("equal")
        ax.set_xlim(-1, 1)
        ax.set_ylim(-1, 1)
        ax.set_xticks([])
        ax.set_yticks([])
    return fig
