"""Captions of chapter 3's transport table (beyond the thesis): SPH particle by particle against our Stokes
reference (analysis.mixer_reference), against mu, c0 and the wall type; the c0 criterion; the cams' power."""
from __future__ import annotations

import numpy as np

from analysis.literature import LITERATURE as L
from solver.scenes import twin_cam as geometry

MEDIAN = "median particle (% of displacement)"


WALLS = {"force": "boundary-force", "layers": "fixed-layer"}   # the scene's `boundary` values, in words


def _default(key):
    """The twin-cam scene's default of one key (what the thesis method runs)."""
    return next(p.default for p in geometry.PARAMS if p.name == key)


def transport_caption(table):
    """The Stokes comparison table (reports.mixer_tables.transport_table): what it measures, and whether SPH
    approaches the Stokes transport as mu and as c0 rise, from its own rows."""
    if table is None or not len(table):
        return ""
    from reports.mixer_tables import TRANSPORT_CRITERION

    col = "SPH − Stokes (% of displacement)"
    trends = []
    for (c0, walls), g in table.groupby(["c0 (tip speeds)", "walls"]):
        if len(g) > 1:
            g = g.sort_values("μ (Pa s)")
            d = g[col].to_numpy()
            word = "falls" if np.all(np.diff(d) < 0) else ("rises" if np.all(np.diff(d) > 0) else "is not monotonic")
            trends.append(f"at c0 = {c0:g} ({walls} walls) it {word} with μ: " + ", ".join(
                f"{v:.1f} % at {m:g} Pa s" for m, v in zip(g["μ (Pa s)"], d)))
    for walls, mu, c0s, d in _c0_ladders(table, col):
        trends.append(f"at μ = {mu:g} Pa s ({walls} walls) with c0: " + ", ".join(
            f"{v:.1f} % at {c:g}" for c, v in zip(c0s, d))
            + (" — SPH moves away from Stokes as c0 rises (the boundary-force walls' repulsion, β = "
               "boundary_beta c0²/y in (2.6.4), grows as c0²)" if walls == "force" and len(d) > 2
               and np.all(np.diff(d) > 0) else ""))
    return ("Transport particle by particle against our Stokes reference (the experiment's creeping flow: "
            "Re = ρωr²/μ ≈ 1e-3 at 50 Pa s). Every run starts from the same lattice as the reference's tracers; "
            "after one flow period (a third of a turn) the RMS distance between each particle's SPH and Stokes "
            "positions over the Stokes RMS displacement is given (0: the same transport; two unrelated ones of "
            "the same displacement give about 1.4), the median particle's distance over the same displacement "
            "(the RMS is dominated by the few particles a small error carries across a separatrix, as in any "
            "chaotic flow), and beside them the pairs of SPH runs that differ in one "
            f"setting (the issue's criterion: doubling c0 moves particles by less than {100 * TRANSPORT_CRITERION:g} "
            "% of their displacement per period). The thesis ran μ = 0.005 Pa s (Re ≈ 12, not creeping) and "
            f"states that higher viscosities up to {L['ch3_mu_check']} show no distinguishable effect (Sec. 3.5.1). Ours: "
            + ("; ".join(trends) + "." if trends else "") + walls_sentence(table) + criterion_sentence(table)
            + power_sentence(table))


def power_sentence(table):
    """The cams' power against mu: each run's SPH power over the Stokes power at its mu and angles, and between the
    lowest and highest mu with the same walls the SPH power ratio beside the Stokes one (P proportional to mu)."""
    if "SPH / Stokes power" not in table:
        return ""
    each = ", ".join(f"{r['run']} {r['SPH / Stokes power']:.3g}" for _, r in table.iterrows())
    scaling, power = [], "cams' power, SPH (W/m)"
    for walls, g in table.groupby("walls"):
        lo, hi = g.loc[g["μ (Pa s)"].idxmin()], g.loc[g["μ (Pa s)"].idxmax()]
        if hi["μ (Pa s)"] > lo["μ (Pa s)"]:
            scaling.append(f"{hi['run']} over {lo['run']} ({walls} walls): SPH {hi[power] / lo[power]:.3g}, Stokes "
                           f"{hi['μ (Pa s)'] / lo['μ (Pa s)']:.3g}")
    return (" The cams' power (the work the moving walls book on the fluid, over each run's last period after the "
            "spin-up; the thesis gives none) over the Stokes power at the same angles and μ (P = μ∫|∇u|² dA ∝ μω²): "
            + each + (". Power against μ, " + "; ".join(scaling) if scaling else "") + ".")


def _c0_ladders(table, col):
    """Per wall type at each mu with at least two c0: (walls, mu, c0s, values of col) in c0 order."""
    out = []
    for (mu, walls), g in table.groupby(["μ (Pa s)", "walls"]):
        if len(g) > 1:
            g = g.sort_values("c0 (tip speeds)")
            out.append((walls, mu, g["c0 (tip speeds)"].to_numpy(), g[col].to_numpy()))
    return out


def walls_sentence(table):
    """Which wall type drifts from Stokes as c0 rises: the spread of each wall type's median-particle distance over
    its c0 ladder (the repulsion of boundary-force walls grows as c0^2, fixed layers have none)."""
    ladders = [(w, mu, c, v) for w, mu, c, v in _c0_ladders(table, MEDIAN) if len(c) > 2]
    if len({w for w, *_ in ladders}) < 2:
        return ""
    parts = [f"{WALLS.get(w, w)} walls {v.min():.1f}-{v.max():.1f} % over c0 = {c[0]:g}-{c[-1]:g} (μ = {mu:g})"
             for w, mu, c, v in ladders]
    steady = min(ladders, key=lambda x: x[3].max() - x[3].min())
    return (" The median particle's distance from Stokes, " + "; ".join(parts) + f": the {WALLS.get(steady[0])} walls' "
            "transport is the one that does not move with c0. The thesis method keeps the thesis' "
            f"{WALLS[_default('boundary')]} walls (Sec. 3.3); the sphmix method uses "
            f"{WALLS[geometry.PRESETS['sphmix']['boundary']]} walls.")


def criterion_sentence(table):
    """Whether any c0 step meets the criterion: each step's SPH - SPH distance (the pairs differing in c0 alone)."""
    from reports.mixer_tables import C0_STEP, TRANSPORT_CRITERION
    steps = table[np.isfinite(table[C0_STEP].astype(float))] if C0_STEP in table else table.iloc[:0]
    if not len(steps):
        return ""
    each = ", ".join(f"{r['run']} {r[C0_STEP]:.1f} %" for _, r in steps.iterrows())
    met = steps[C0_STEP] < 100 * TRANSPORT_CRITERION
    return (f" Each doubling of c0 moves the particles, as a part of their displacement per period: {each}"
            + (f". No step meets the {100 * TRANSPORT_CRITERION:g} % criterion, with either wall type, up to "
               f"c0 = {steps['c0 (tip speeds)'].max():g} tip speeds, and each doubling doubles a run's steps. So "
               "the default keeps the thesis' c0 = 30. This residual applies to every chapter-3 verdict: a "
               "larger c0 does not remove it, so it is not a compressibility error that shrinks with c0."
               if not met.any() else f"; within the criterion: {', '.join(steps['run'][met])}."))
