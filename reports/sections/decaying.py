"""The Decaying turbulence section (chapter 5, with the Sec. 4.5 transform test it relies on)."""
from __future__ import annotations

import html

import pandas as pd

from .. import captions
from ..html import Section, Text
from .common import _figure, _open_nc, _read_csv, _table


def _decaying_section(p, index):
    """Chapter 5 (with the Sec. 4.5 transform test it relies on), subsections in thesis order."""
    d = p["decaying"] or {}
    ens, runs = _open_nc(d.get("ensemble")), _read_csv(d.get("runs"))
    if ens is None or runs is None:
        return None
    fields, acc = _open_nc(d.get("fields")), _open_nc(d.get("accuracy"))
    first = [s for s in (_open_nc(x) for x in (d.get("summaries") or [])[:1]) if s is not None]
    figs, rfigs, tabs, rtabs = p["figures"], p["report_figures"], p["tables"], p["report_tables"]

    def fig(name, caption, alt):
        return _figure(name, figs, rfigs, index, caption, alt)

    others = [e for e in (_open_nc(x) for x in (d.get("ensembles") or [])[1:]) if e is not None]
    intro = [Text(f"<p>{html.escape(captions.decaying_reduction(ens))} The figures below are the "
                  f"{html.escape(str(ens.attrs.get('cfg_method', '')))} preset's ensemble"
                  + (f"; the comparison table also shows the "
                     f"{html.escape(', '.join(str(o.attrs.get('cfg_method', '?')) for o in others))} preset."
                     if others else ".") + "</p>"),
             _table("decaying_comparison", tabs, rtabs, index, captions.decaying_comparison(ens, others)),
             _table("decaying_runs", tabs, rtabs, index,
                    "Every ensemble run of every preset (column method): spin-up class in both normalisations, max "
                    "and final L̃, crossing times (or 'not reached'), <k²> exponents of the run, steps and solver "
                    "wall time. The thesis' 12 runs: 10 strong spin-up, 2 little or none (Clercx et al.: 8 / 2 / 2).")]
    subs = []
    if acc is not None:
        subs.append(Section("SPH Fourier transform (Section 4.5, Figs. 4.4–4.5)",
                            [fig("decaying_spectrum_accuracy", captions.decaying_spectrum_accuracy(acc),
                                 "Spectrum accuracy test on turbulence-run particle positions")],
                            id="decaying-fourier"))
    if fields is not None:
        subs.append(Section("Initial turbulent velocity field (Section 5.2, Fig. 5.1)",
                            [fig("decaying_initial_field", captions.decaying_initial_field(fields),
                                 "Initial velocity field coloured by vorticity")], id="decaying-initial"))
        subs.append(Section("Vorticity evolution (Section 5.3, Fig. 5.2)",
                            [fig("decaying_vorticity_strong", captions.decaying_vorticity(fields, "strong"),
                                 "Vorticity snapshots of a strong spin-up run")], id="decaying-vorticity"))
    blocks = [fig("decaying_angular_momentum", captions.decaying_angular_momentum(ens, runs),
                  "Normalised angular momentum of every run")]
    if fields is not None:
        blocks.append(fig("decaying_vorticity_weak", captions.decaying_vorticity(fields, "other"),
                          "Vorticity snapshots of a run without strong spin-up"))
    subs.append(Section("Angular momentum and spontaneous spin-up (Section 5.4, Figs. 5.3–5.4)",
                        [b for b in blocks if b is not None], id="decaying-spin-up"))
    subs.append(Section("Kinetic energy decay (Section 5.5, Fig. 5.5)",
                        [fig("decaying_energy", captions.decaying_energy(ens), "Ensemble mean E/E(0)")],
                        id="decaying-energy"))
    subs.append(Section("Average wavenumber decay (Section 5.6, Fig. 5.6)",
                        [b for b in (fig("decaying_k2", captions.decaying_k2(ens), "Ensemble mean <k^2>"),
                                     fig("decaying_spectra", captions.decaying_spectra(ens, first, acc),
                                         "Kinetic energy spectra")) if b is not None], id="decaying-k2"))
    conv = _read_csv(tabs.get("decaying_convergence", {}).get("csv"))
    if conv is not None:
        fig_col = (conv["figure"].astype(object).where(conv["figure"].notna(), "").astype(str) if "figure" in conv
                   else pd.Series("", index=conv.index))
        res = conv[fig_col.str.contains("5.7")] if fig_col.str.contains("5.7").any() else conv
        hset = conv[fig_col.str.contains("5.8")] if fig_col.str.contains("5.8").any() else conv
        subs.append(Section("Convergence study (Section 5.7, Figs. 5.7–5.8)", [b for b in (
            fig("decaying_convergence_resolution", captions.decaying_convergence(res, "n"),
                "E/E(0) at several resolutions"),
            fig("decaying_convergence_h_over_dp", captions.decaying_convergence(hset, "h_over_dp"),
                "E/E(0) for several h/dp at fixed h"),
            _table("decaying_convergence", tabs, rtabs, index,
                   "The convergence runs: one seed, each (n, h/Δp); E/E(0) at the end and the spin-up class."))
            if b is not None], id="decaying-convergence"))
    return Section("Decaying turbulence (Chapter 5)", [b for b in intro if b is not None], subsections=subs,
                   id="decaying")
