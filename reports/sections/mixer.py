"""The twin-cam mixer section (chapter 3): its figures in thesis order and its tables."""
from __future__ import annotations

import html

from ..html import Section, Text
from .common import _figure, _open_nc, _table, _table_csv


def _mixer_section(p, index):
    """Chapter 3: the twin-cam mixer's figures in thesis order and its two tables."""
    from ..captions import mixer as mc, mixer_transport as mt, mixer_verdicts as mv
    from ..mixer_tables import verdict_table

    m = p.get("mixer") or {}
    runs = [(r, _open_nc(s)) for r, s in zip(m.get("runs") or [], m.get("summaries") or [])]
    runs = [(r, s) for r, s in runs if s is not None]
    if not any(r["role"] == "main" for r, _ in runs):
        return None
    roles = {r["role"] for r, _ in runs}
    reference = _open_nc(m["reference"]) if m.get("reference") else None
    figs, rfigs, tabs, rtabs = p["figures"], p["report_figures"], p["tables"], p["report_tables"]
    verdicts = verdict_table(runs)   # read by two captions

    def fig(name, caption_fn, alt):
        if name not in figs:
            return None
        return _figure(name, figs, rfigs, index, caption_fn(runs), alt)

    subs = [
        Section("Geometry and validation against the experiment (Sections 3.5.1-3.5.3, Figs. 3.3-3.6)", [b for b in (
            fig("mixer_geometry", mc.geometry_caption, "Twin-cam geometry"),
            fig("mixer_blob", lambda r: mc.blob_caption(r, "blob", reference), "Dyed blob at 0, 120, 160 s"),
            fig("mixer_rectangle", lambda r: mc.blob_caption(r, "rectangle", reference), "Dyed rectangle"),
            _table("mixer_transport", tabs, rtabs, index, mt.transport_caption(_table_csv(p, "mixer_transport")))
            if "mixer_transport" in tabs else None,
            fig("mixer_resolution", mc.resolution_caption, "Blob at three resolutions") if "resolution" in roles
            else None,
            fig("mixer_viscosity", mc.viscosity_caption, "Blob at two viscosities") if "viscosity" in roles
            else None,
            fig("mixer_compare", mc.compare_caption, "Thesis and sphmix methods") if "compare" in roles else None)
            if b], id="mixer-validation"),
        Section("Finite-time Lyapunov exponents and manifolds (Section 3.6.1, Figs. 3.7-3.8)", [b for b in (
            fig("mixer_ftle", mc.ftle_caption, "Forward and backward FTLE"),
            fig("mixer_manifolds", lambda r: mc.manifold_caption(r, reference),
                "Stable and unstable manifolds over the blob"),
            fig("mixer_poincare", lambda r: mc.poincare_caption(reference),
                "Poincaré section of the Stokes reference")) if b],
            id="mixer-ftle"),
        Section("Counter-rotating cams (Section 3.6.2, Fig. 3.9)", [b for b in (
            fig("mixer_counter", mc.counter_caption, "Counter-rotating cams") if "counter" in roles else None,)
            if b], id="mixer-counter"),
        Section("Mixing measure and time scales (Section 3.6.3, Figs. 3.10-3.12)", [b for b in (
            fig("mixer_mixing_maps", mc.mixing_map_caption, "Chamber and inner colourings and M maps"),
            fig("mixer_mixing_curves", lambda r: mc.curves_caption(r, verdicts), "Mean M against time"),
            _table("mixer_mixing", tabs, rtabs, index, mc.mixing_table_caption(runs)),
            _table("mixer_verdicts", tabs, rtabs, index, mv.verdict_caption(runs, verdicts)),
            _table("mixer_settings", tabs, rtabs, index, mv.settings_caption(runs)) if "mixer_settings" in tabs
            else None) if b], id="mixer-mixing"),
        Section("Runs and cost per revolution", [b for b in (
            _table("mixer_table", tabs, rtabs, index, mc.table_caption(runs)),) if b], id="mixer-runs"),
    ]
    intro = [Text(f"<p>{html.escape(mc.reduction(runs))}</p>")]
    return Section("Viscous mixing in the twin-cam mixer (Chapter 3)", intro,
                   subsections=[s_ for s_ in subs if s_.blocks], id="mixer")
