"""The Forced turbulence section (chapter 6): the main run's figures, the sweeps, the periodic and spinning boxes and
Table 6.1."""
from __future__ import annotations

import html

from ..html import Section, Text
from .common import _figure, _open_nc, _table


SWEEP_SECTIONS = {"sound_speed": "sound speed, compressibility (Section 6.3.1, Figs. 6.13–6.15)",
                  "resolution": "resolution (Section 6.3.2, Fig. 6.16)",
                  "h_over_dp": "h/Δp (Section 6.3.2, Figs. 6.17–6.19)",
                  "viscosity": "viscosity form (Section 6.3.3, Fig. 6.20)",
                  "smoothing": "density smoothing (Section 6.3.4, Figs. 6.21–6.25)",
                  "smoothing_length": "constant vs variable smoothing length (Section 6.3.5, Fig. 6.26)",
                  "kernel": "kernel: cubic spline, modified cubic, Wendland (Section 6.4, Table 6.1)"}


def _forced_section(p, index):
    """Chapter 6: the main run's figures, the other runs beside it where a figure overlays them, Table 6.1."""
    from ..captions import forced as fc

    f = p.get("forced") or {}
    runs = [(n, s) for n, s in zip(f.get("names") or [], (_open_nc(x) for x in f.get("summaries") or []))
            if s is not None]
    if not runs:
        return None
    main = runs[0][1]
    figs, rfigs, tabs, rtabs = p["figures"], p["report_figures"], p["tables"], p["report_tables"]
    by_name = dict(runs)
    core_names = f.get("core") or [n for n, _ in runs]
    core = [(n, by_name[n]) for n in core_names if n in by_name]  # what the Sec. 6.1-6.2 figures overlay
    sweeps = {sw: [(label, by_name[n]) for n, label in members if n in by_name]
              for sw, members in (f.get("sweeps") or {}).items()}
    spinning = [(n, s) for n, s in zip(f.get("spinning_names") or [],
                                       (_open_nc(x) for x in f.get("spinning_summaries") or [])) if s is not None]

    def fig(name, caption, alt):
        return _figure(name, figs, rfigs, index, caption, alt)

    intro = [Text(f"<p>{html.escape(fc.forced_reduction(main))} Runs: "
                  + html.escape(", ".join(f"{n} ({s.attrs.get('method', '?')}, {s.attrs.get('n_side', '?')}², "
                                          f"{'periodic' if int(s.attrs.get('periodic', 0)) else 'walls'})"
                                          for n, s in runs)) + ".</p>"),
             Text(f"<p>{html.escape(fc.forcing_power_bound_text(main))}</p>")]
    subs = [
        Section("Forcing (Section 6.1.1, Figs. 6.2–6.3)",
                [b for b in (fig("forced_forcing_field", fc.forced_forcing_field(main), "The forcing field"),
                             fig("forced_power", fc.forced_power(core), "Forcing power and energy")) if b],
                id="forced-forcing"),
        Section("Vorticity (Section 6.2.1, Fig. 6.4)",
                [b for b in (fig("forced_vorticity", fc.forced_vorticity(main), "Vorticity of the main run"),) if b],
                id="forced-vorticity"),
        Section("Energy budget (Section 6.2.2, Fig. 6.5)",
                [b for b in (fig("forced_energy", fc.forced_energy(core), "Energy budget"),) if b],
                id="forced-energy"),
        Section("Angular momentum (Section 6.2.3, Fig. 6.6)",
                [b for b in (fig("forced_angular_momentum", fc.forced_angular_momentum(core),
                                 "Normalised angular momentum"),) if b], id="forced-angular-momentum"),
        Section("Kinetic-energy spectra (Section 6.2.4, Fig. 6.7)",
                [b for b in (fig("forced_spectra", fc.forced_spectra(main), "Kinetic energy spectra"),) if b],
                id="forced-spectra"),
        Section("Viscous power and pressure (Sections 6.2.4–6.2.5, Figs. 6.8–6.10)",
                [b for b in (fig("forced_viscous_power", fc.forced_viscous_power(main), "Viscous power spectrum"),
                             fig("forced_pressure", fc.forced_pressure(main), "Pressure field and spectrum")) if b],
                id="forced-pressure"),
        Section("Structure function (Section 6.2.6, Fig. 6.11)",
                [b for b in (fig("forced_structure", fc.forced_structure(main), "Structure function"),) if b],
                id="forced-structure"),
        Section("Pair dispersion (Section 6.2.7, Fig. 6.12)",
                [b for b in (fig("forced_exit_time", fc.forced_exit_time(main), "Pair exit times"),) if b],
                id="forced-dispersion"),
        *[Section(f"Sweep: {SWEEP_SECTIONS[sw]}",
                  [b for b in (fig(f"forced_sweep_{sw}", fc.forced_sweep(sw, sweep_runs),
                                   f"Sweep over {sw.replace('_', ' ')}"),) if b], id=f"forced-sweep-{sw}")
          for sw, sweep_runs in sweeps.items()],
        Section("Periodic box (Section 6.5, Figs. 6.27–6.29)",
                [b for b in (fig("forced_periodic_vorticity", fc.forced_periodic(core, "vorticity"),
                                 "Vorticity of the periodic run"),
                             fig("forced_periodic_energy", fc.forced_periodic_energy(core),
                                 "Kinetic energy of the periodic run"),
                             fig("forced_periodic_spectra", fc.forced_periodic(core, "spectra"),
                                 "Spectra of the periodic run")) if b], id="forced-periodic"),
        Section("Spinning box (Section 6.6, Fig. 6.30)",
                [b for b in (fig("spinning_vorticity", fc.spinning(spinning, "vorticity"), "Oscillating box vorticity"),
                             fig("spinning_measures", fc.spinning(spinning, "measures"),
                                 "Wall layers and input vortices")) if b], id="forced-spinning"),
        Section("Effective viscosity (Section 6.4, Table 6.1)",
                [b for b in (_table("forced_table", tabs, rtabs, index, fc.forced_table(runs)),) if b],
                id="forced-table"),
    ]
    return Section("Forced turbulence (Chapter 6)", intro, subsections=[s_ for s_ in subs if s_.blocks],
                   id="forced")
