"""The same-field section (chapter 5 beyond the thesis): SPH and the spectral solver from one initial field."""
from __future__ import annotations

from ..html import Section, Text
from .common import _figure, _read_csv, _table


def _same_field_section(p, index):
    """Chapter 5 beyond the thesis: SPH and the spectral solver from the same initial field."""
    from ..captions import same_field as sc

    sf = p.get("same_field") or {}
    table = _read_csv(sf.get("table"))
    if table is None or table.empty:
        return None
    times, highlight = [float(t) for t in sf.get("times", [])], sf.get("highlight", "sphmix")
    orders = _read_csv(p["tables"].get("same_field_orders", {}).get("csv"))
    figs, rfigs, tabs, rtabs = p["figures"], p["report_figures"], p["tables"], p["report_tables"]

    def fig(name, caption, alt):
        return _figure(name, figs, rfigs, index, caption, alt) if name in figs else None

    intro = Text("<p>Beyond the thesis: Chapter 5 compares SPH with Clercx et al.'s pseudo-spectral ensemble only "
                 "statistically. Here one velocity field (a file: the thesis' random field of Section 5.2 for seed 0, "
                 "and a smooth field with quiet walls) starts both SPH and a spectral solver of the no-slip square "
                 "(Legendre–Galerkin stream function, validated against the box's Stokes spectrum, its energy budget "
                 "and its convergence in N and dt: tests/solver/test_spectral.py), so the error of each SPH option "
                 "is measured run against run. The named options (config same_field.options) differ from the "
                 "sphmix preset in the keys the table lists; the preset is what the best of them became.</p>")
    blocks = [intro] + [b for b in (
        fig("same_field_energy", sc.energy_caption(table, times, highlight, sf.get("re", 1500.0)),
            "E/E(0) of SPH and the spectral solver from the same field"),
        fig("same_field_errors", sc.errors_caption(table, orders, times, highlight), "Error against n and cost"),
        _table("same_field", tabs, rtabs, index, sc.table_caption(times, highlight)),
        _table("same_field_orders", tabs, rtabs, index, sc.orders_caption()),
        fig("same_field_k2", sc.k2_caption(table, times, highlight), "<k^2> in both measures"),
        fig("same_field_angular_momentum", sc.angular_momentum_caption(table, highlight), "Angular momentum"),
        fig("same_field_vorticity", sc.vorticity_caption(table, highlight), "Vorticity snapshots"))
        if b is not None]
    return Section("The same initial field in SPH and a spectral solver (beyond the thesis)", blocks,
                   id="same-field")
