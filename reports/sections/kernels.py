"""The Kernels and particle clumping section (chapter 7)."""
from __future__ import annotations

import html
from pathlib import Path

from ..html import Section, Text
from .common import _figure, _open_nc, _table


def _kernels_section(p, index):
    """Chapter 7: the clumping runs, the analytic kernel figures and the chapter's table, in thesis order."""
    import json

    from ..captions import kernels as kc

    k = p.get("kernels") or {}
    opened = [(n, _open_nc(c), _open_nc(s)) for n, c, s in
              zip(k.get("names") or [], k.get("clumping") or [], k.get("summaries") or [])]
    runs = {n: (n, kc.run_label(c.attrs), c, s) for n, c, s in opened if c is not None and s is not None}
    if not runs:
        return None
    use = {key: [runs[n] for n in names if n in runs] for key, names in (k.get("use") or {}).items()}
    cost = json.loads(Path(k["cost"]).read_text()) if k.get("cost") and Path(k["cost"]).exists() else {}
    figs, rfigs, tabs, rtabs = p["figures"], p["report_figures"], p["tables"], p["report_tables"]

    def fig(name, caption_fn, alt, *args):
        if name not in figs or any(not a for a in args):
            return None
        return _figure(name, figs, rfigs, index, caption_fn(*args), alt)

    one = {key: v[0] for key, v in use.items() if v}
    subs = [
        Section("Radial particle density of the cubic spline (Section 7.1, Figs. 7.1–7.2)", [b for b in (
            fig("kernels_fig7_1", kc.fig7_1, "Particles, cubic spline", one.get("fig_7_1")),
            fig("kernels_fig7_2", kc.fig7_2, "Radial particle density, cubic spline", one.get("fig_7_1"))) if b],
            id="kernels-radial"),
        Section("Clumping against the spline point (Section 7.2, Figs. 7.3–7.4)", [b for b in (
            fig("kernels_fig7_3", kc.fig7_3, "R_rho against q0", use.get("fig_7_3")),
            fig("kernels_fig7_4", kc.fig7_4, "Particles, tuned cubic", one.get("fig_7_4")),
            fig("kernels_anticlump", kc.anticlump, "R_rho with and without anti-clumping", use.get("anticlump")))
            if b], id="kernels-spline-point"),
        Section("The Wendland kernel (Section 7.3, Figs. 7.5–7.7)", [b for b in (
            fig("kernels_fig7_5", kc.fig7_5, "Kernel shapes"),
            fig("kernels_fig7_6", kc.fig7_6, "Particles and R_rho, Wendland", one.get("fig_7_6")),
            fig("kernels_fig7_7", kc.fig7_7, "Energy and spectra per kernel", use.get("fig_7_7"))) if b],
            id="kernels-wendland"),
        Section("The first derivative and the tensile instability (Section 7.4, Figs. 7.8–7.9)", [b for b in (
            fig("kernels_fig7_8", kc.fig7_8, "Kernel derivatives"),
            fig("kernels_fig7_9", kc.fig7_9, "Cubic at h/dp 1.3, Wendland at h/dp 4", use.get("fig_7_9")),
            fig("kernels_tensile", kc.tensile, "Tensile-instability control", use.get("tensile"))) if b],
            id="kernels-derivative"),
        Section("Fourier transforms of the kernels (Section 7.5, Figs. 7.10–7.11)", [b for b in (
            fig("kernels_fig7_10", kc.fig7_10, "Kernel Fourier transforms"),
            fig("kernels_fig7_11", lambda: kc.fig7_11(use.get("fig_7_3") or ()),
                "Sign maps of the generalised cubic")) if b], id="kernels-fourier"),
        Section("Beyond the thesis: Wendland C4, C6 and the quintic spline", [b for b in (
            fig("kernels_beyond", lambda r: kc.beyond(r, cost), "Higher-order kernels", use.get("beyond")),) if b],
            id="kernels-beyond"),
        Section("Clumping, effective viscosity and cost per kernel", [b for b in (
            _table("kernels_table", tabs, rtabs, index, kc.table_caption(list(runs.values()), cost)),) if b],
            id="kernels-table"),
    ]
    intro = [Text(f"<p>{html.escape(kc.reduction(list(runs.values())))}</p>")] + (
        [Text(f"<p><strong>{html.escape(kc.headline(list(runs.values())))}</strong></p>")]
        if kc.headline(list(runs.values())) else [])
    return Section("Kernels and particle clumping (Chapter 7)", intro, subsections=[s_ for s_ in subs if s_.blocks],
                   id="kernels")
