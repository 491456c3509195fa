"""Captions of chapter 3's verdict tables (beyond the thesis): every run's slope orders over common windows, and the
main run's under the analysis settings it does not study."""
from __future__ import annotations

from analysis import twin_cam as tw
from analysis.literature import LITERATURE as L

from .mixer import by_role


def verdict_caption(runs, table=None):
    """The verdict table (reports.mixer_tables.verdict_table of runs, built here unless given): the windows and
    scales each group of runs shares, and which settings change an order."""
    from reports.mixer_tables import verdict_table

    table = verdict_table(runs) if table is None else table
    if not len(table):
        return ""
    parts = []
    for t_c, lengths in table.attrs["windows"]:
        g = table[table["window (s)"] == f"0-{t_c:g}"]
        flips = {c: [r for r, v in zip(g["run"], g[f"{c}: as the main run"]) if v == "differs"]
                 for c in tw.MIXING_COLOURINGS}
        main = g[g["role"] == "main"]
        orders = (" (main run: " + ", ".join(f"{c} {main.iloc[0][f'{c}: slope order']}" for c in flips) + ")"
                  if len(main) else "")
        parts.append(f"over 0-{t_c:g} s ({len(g)} runs, L = {', '.join(f'{v:g}' for v in lengths)} mm){orders}: "
                     + agreement_sentence(g) + "; ".join(f"{c} " + (f"differs from the main run's in {', '.join(f)}" if f else
                                            "as the main run's in every run") for c, f in flips.items()))
    longest = table[table["window (s)"] == f"0-{table.attrs['windows'][-1][0]:g}"]
    return (f"Chapter 3's mixing verdicts against the settings they do not study (beyond the thesis): every run "
            f"but the counter-rotating one (resolution, μ, sound speed, wall type, method), the order in L of the "
            f"slope of the headroom used (M − M0)/(M_ceil − M0) over the window every run of the group reaches (all "
            f"runs; then the runs beyond one flow period), at the scales all of them resolve. Thesis: "
            f"{L['ch3_slope_chambers']}; {L['ch3_slope_inner']}. Ours, " + "; ".join(parts)
            + f". Each run's inner region is its own ({inner_radii_text(table)}), so the inner order compares flows "
            "and regions together." + order_by_walls(longest) + " These windows test the early slopes only; the "
            "plateau times need the main and long runs (the mixing table).")


def order_by_walls(g):
    """Per colouring whose order is not the same in every run of the longest window: each wall type's orders
    against c0 (thesis-method runs), and whether the order moves with c0 under one wall type only."""
    from reports.captions.mixer_transport import WALLS
    out = []
    thesis = g[g["method"] == "thesis"]
    for c in tw.MIXING_COLOURINGS:
        col = f"{c}: slope order"
        if g[col].nunique() < 2:
            continue
        per, moving = [], []
        for walls, w in thesis.groupby("walls"):
            by_c0 = w.groupby("c0 (tip speeds)")[col]
            per.append(f"{WALLS.get(walls, walls)} walls " + ", ".join(
                f"{' / '.join(sorted(set(o)))} at c0 = {c0:g}" + (f" ({len(o)} runs)" if len(o) > 1 else "")
                for c0, o in by_c0))
            if w[col].nunique() > 1:
                moving.append(WALLS.get(walls, walls))
        sph = g[g["method"] != "thesis"][col]
        out.append(f" The {c} order over this window, by wall type (thesis method): " + "; ".join(per)
                   + (f"; the sphmix method: {', '.join(sph)}" if len(sph) else "")
                   + (f". It moves with c0 only with {' and '.join(moving)} walls." if len(moving) == 1 else
                      ". It moves with c0 under every wall type." if moving else
                      ". Under each wall type it is the same at every c0; the wall type sets it."))
    return "".join(out)


def settings_caption(runs):
    """The settings table: which analysis setting, moved on its own, changes a verdict of the main run."""
    from reports.mixer_tables import settings_table

    main = by_role(runs)["main"][0][1]
    table = settings_table(main)
    if not len(table):
        return ""
    flips = {c: [s for s, v in zip(table["setting"], table[f"{c}: as nominal"]) if v == "differs"]
             for c in tw.MIXING_COLOURINGS}
    nominal = table.iloc[0]
    verdict = agreement_sentence(table, "cases") + "; ".join(
        f"{c} ({nominal[f'{c}: slope order']} at the nominal settings): "
        + (f"changed by {', '.join(f)}" if f else "no setting changes it") for c, f in flips.items())
    return (f"The main run's mixing verdicts under the analysis settings they do not study (beyond the thesis): "
            f"the order in L of the slope of the headroom used, (M − M0)/(M_ceil − M0), with one setting moved at a "
            f"time: the seed of the permutation that gives M_ceil, the smallest scale judged (min_length_dp "
            f"spacings; nominal {main.attrs['min_length_dp']:g}), the inner region's radius (the quartiles of the "
            f"ridge distances it is the median of, the key, 16 mm) and the slope window (nominal 0-"
            f"{main.attrs['slope_window']:g} s). Thesis: {L['ch3_slope_chambers']}; {L['ch3_slope_inner']}. Ours: "
            f"{verdict}.")




def agreement_sentence(table, rows="runs"):
    """The verdict against the thesis over every row (case or run) of a verdict table: in how many rows each
    colouring's order is the thesis' order. A verdict that holds in all rows or in none does not depend on
    the settings, whatever the finer order does."""
    from reports.mixer_tables import ORDER_TEXT, THESIS_ORDER
    parts = []
    for c, order in THESIS_ORDER.items():
        got = table[f"{c}: slope order"]
        k = int((got == ORDER_TEXT[order]).sum())
        word = ("reproduced in every one" if k == len(got) else "not reproduced in any" if k == 0 else
                f"reproduced in {k} of {len(got)} {rows}, so the verdict depends on them")
        parts.append(f"{c}, the thesis' order ({ORDER_TEXT[order]}) {word}"
                     + (f" of the {len(got)} {rows}" if k in (0, len(got)) else ""))
    return "against the thesis, " + "; ".join(parts) + "; the orders themselves: "


def inner_radii_text(table):
    """The spread of the verdict runs' inner radii and where they come from."""
    r = table["inner radius (mm)"]
    return (f"radius {r.min():.3g}-{r.max():.3g} mm, from the "
            + " and the ".join(sorted(set(table["inner region from"]))))
