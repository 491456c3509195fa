"""Assemble results/report/index.html from the analysis files, figures and tables the workflow produced.

Sections: "At a glance" (every target and published number beside ours, reports.glance), then in the thesis'
order "The SPH method" (chapter 2's formulation), "Validation" (benchmarks of that formulation, reversibility and
conservation checks, stiff and extreme cases, the energy ledger), "Parallel scaling" (Sec. 2.12), "Decaying
turbulence" (chapter 5), then provenance. Captions are computed from the data (reports.captions). The report folder is self-contained: figures and CSV tables are
copied next to index.html and referenced by relative paths.
"""
from __future__ import annotations

import datetime as _dt
import html
import json
import os
import shutil
from importlib import resources
from pathlib import Path

import pandas as pd
import xarray as xr
import yaml

from analysis.scaling import scaling_targets

from . import captions, glance, tables
from .html import Figure, Section, Table, Text, write
from .provenance import git_info, package_versions, read_benchmarks, rerun_commands, stale_hashes, stale_runs
from .style import scene_title

SCENE_ORDER = ["taylor_green", "couette", "poiseuille", "lid_driven_cavity"]


def _read_json(path):
    if not path:
        return None
    with open(path) as fh:
        return json.load(fh)


def _read_csv(path):
    return pd.read_csv(path) if path and Path(path).exists() else None


def method_html():
    return resources.files("reports").joinpath("templates/method.html").read_text()


def _copy(src, dest):
    dest = Path(dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(src, dest)
    return dest


def _rel(dest, index):
    return Path(dest).resolve().relative_to(Path(index).resolve().parent).as_posix()


def _figure(name, figures, report_figures, index, caption, alt):
    if name not in figures:
        return None
    dest = _copy(figures[name], report_figures[name])
    return Figure(src=_rel(dest, index), caption=caption, alt=alt, id=name)


def _table(name, table_files, report_tables, index, caption):
    if name not in table_files:
        return None
    files = table_files[name]
    dest = _copy(files["csv"], report_tables[name])
    fragment = Path(files["html"]).read_text()
    return Table(fragment=fragment, caption=caption, csv=_rel(dest, index), id=f"table-{name}")


def targets_summary(errors, targets, reference):
    """One row per scene: the target, our number, and whether it is met (the report's at-a-glance table); a
    guard-stopped run shows "stopped at t = T: cause" instead (reports.tables.targets_table)."""
    return tables.targets_table(errors, targets, reference, note=captions.target_sentence)


def design_table(config):
    """The validation study as configured: one row per scene (resolutions, scene parameters, variants) and one
    per variant (its overrides on top of the baseline)."""
    val = (config or {}).get("validation") or {}
    rows = []
    base = ", ".join(f"{k}={tables.format_value(v)}" for k, v in (val.get("baseline") or {}).items())
    for scene in [s for s in SCENE_ORDER if s in (val.get("scenes") or {})]:
        spec = val["scenes"][scene]
        params = ", ".join(f"{k}={tables.format_value(v)}" for k, v in (spec.get("params") or {}).items())
        rows.append({"what": scene_title(scene),
                     "settings": f"{spec.get('resolution_key', captions.RES_KEY[scene])} in "
                                 f"{', '.join(map(str, spec.get('resolutions', [])))}" + (f"; {params}" if params else ""),
                     "variants": ", ".join(spec.get("variants") or list(val.get("variants") or {}))})
    for name, ov in (val.get("variants") or {}).items():
        over = ", ".join(f"{k}={tables.format_value(v)}" for k, v in ov.items()) or "(the baseline itself)"
        rows.append({"what": f"variant {name}", "settings": over, "variants": ""})
    rows.append({"what": "baseline", "settings": base, "variants": ""})
    return pd.DataFrame(rows, columns=["what", "settings", "variants"])


def _validation_sections(p, index):
    """The per-scene subsections of Validation, plus the all-scene ones."""
    errors, orders = p["errors"], p["orders"]
    targets, reference = p["targets"], p["reference"]
    figs, rfigs, tabs, rtabs = p["figures"], p["report_figures"], p["tables"], p["report_tables"]
    subs = []
    scenes = [s for s in SCENE_ORDER if s in p["scenes"]]
    for scene in scenes:
        blocks = []
        title = scene_title(scene)
        blocks.append(Text(f"<p>{html.escape(captions.target_sentence(errors, scene, targets, reference))}</p>"))
        blocks.append(_figure(f"validation_{scene}_error_vs_resolution", figs, rfigs, index,
                              captions.error_vs_resolution(errors, orders, scene, targets, reference),
                              f"{title}: error against resolution"))
        blocks.append(_figure(f"validation_{scene}_error_vs_runtime", figs, rfigs, index,
                              captions.error_vs_runtime(errors, scene, targets, reference),
                              f"{title}: error against run time"))
        if scene == "taylor_green":
            t = _read_csv(tabs.get("taylor_green_decay", {}).get("csv"))
            if t is not None:
                blocks.append(_table("taylor_green_decay", tabs, rtabs, index, captions.decay_table(t, targets)))
            t = _read_csv(tabs.get("taylor_green_budget", {}).get("csv"))
            if t is not None:
                blocks.append(_table("taylor_green_budget", tabs, rtabs, index, captions.tg_budget(t)))
        if scene in ("couette", "poiseuille") and p["profiles"].get(scene):
            with xr.open_dataset(p["profiles"][scene]) as prof:
                prof.load()
            blocks.append(_figure(f"validation_{scene}_profiles", figs, rfigs, index,
                                  captions.channel_profiles(prof, targets),
                                  f"{title}: SPH against analytic velocity profiles"))
        if scene == "lid_driven_cavity" and p["centreline"] is not None:
            cl, meta = p["centreline"], p["centreline_meta"]
            blocks.append(_figure("validation_cavity_centreline", figs, rfigs, index,
                                  captions.cavity_centreline(cl, targets, meta),
                                  "Lid-driven cavity centrelines against Ghia et al. (1982)"))
            t = _read_csv(tabs.get("cavity_centreline", {}).get("csv"))
            if t is not None:
                blocks.append(_table("cavity_centreline", tabs, rtabs, index, captions.cavity_table(t, targets)))
        subs.append(Section(title, [b for b in blocks if b is not None], id=f"validation-{scene}"))

    t = _read_csv(tabs.get("validation_presets", {}).get("csv"))
    if t is not None:
        subs.append(Section("Thesis preset against sphmix preset", [
            Text("<p>Every scene is run with the thesis' own method (preset <code>thesis</code>) and with ours "
                 "(preset <code>sphmix</code>, the reference variant); the two presets, key by key, are in the "
                 "method section above.</p>"),
            _table("validation_presets", tabs, rtabs, index, captions.validation_presets(t, errors, reference))],
            id="validation-presets"))

    if scenes:
        blocks = [_figure("validation_error_vs_runtime_panel", figs, rfigs, index,
                          captions.runtime_panel(errors, scenes), "Error against run time, all scenes")]
        t = _read_csv(tabs.get("validation_errors", {}).get("csv"))
        if t is not None:
            blocks.append(_table("validation_errors", tabs, rtabs, index, captions.errors_table(t)))
        t = _read_csv(tabs.get("validation_orders", {}).get("csv"))
        if t is not None:
            blocks.append(_table("validation_orders", tabs, rtabs, index, captions.orders_table(t)))
        t = _read_csv(tabs.get("channel_profile_errors", {}).get("csv"))
        if t is not None:
            blocks.append(_table("channel_profile_errors", tabs, rtabs, index,
                                 captions.channel_errors_table(t, targets)))
        subs.append(Section("Accuracy against cost, all scenes", [b for b in blocks if b is not None],
                            id="validation-cost"))

    ac = p.get("anticlump")
    if ac is not None:
        cap = captions.anticlump(ac)
        blocks = [_figure("anticlump_particles", figs, rfigs, index, cap,
                          "Particle maps of the anti-clumping cases and their radial particle density"),
                  _table("anticlump", tabs, rtabs, index, captions.anticlump_table(ac))]
        subs.append(Section("Anti-clumping (Section 2.10)", [b for b in blocks if b is not None],
                            id="validation-anticlump"))

    t = _read_csv(tabs.get("energy_ledger", {}).get("csv"))
    if t is not None:
        subs.append(Section("Energy ledger (Section 2.9)", [
            _table("energy_ledger", tabs, rtabs, index, captions.energy_ledger(t, p["ledger_tolerance"],
                                                                               _non_physical_bound(p)))],
            id="validation-ledger"))

    rev, cons = p["reversibility"], p["conservation"]
    if rev or cons:
        blocks = [Text(f"<p>{html.escape(captions.reversibility_sentence(rev))}</p>") if rev else None,
                  Text(f"<p>{html.escape(captions.conservation_sentence(cons))}</p>") if cons else None]
        t = _read_csv(tabs.get("method_checks", {}).get("csv"))
        if t is not None:
            blocks.append(_table("method_checks", tabs, rtabs, index,
                                 "Reversibility and conservation numbers (distances in particle spacings dp)."))
        subs.append(Section("Reversibility and conservation", [b for b in blocks if b is not None],
                            id="validation-checks"))

    t = _read_csv(tabs.get("stability", {}).get("csv"))
    if t is not None:
        blocks = [_table("stability", tabs, rtabs, index, captions.stability_table(t))]
        subs.append(Section("Stiff and extreme cases", blocks, id="validation-stability"))
    return subs


def scaling_reductions(config, runs):
    """What this profile ran against what the thesis ran (Sec. 2.12), computed from the config (or the runs)."""
    sc = (config or {}).get("scaling") or {}
    strong = runs[runs["study"] == "strong"] if runs is not None else None
    if sc:
        layouts = ", ".join(f"({r['ranks']}, {r.get('threads', 1)})" for r in sc["strong"]["runs"])
        nx, steps = sc["strong"]["nx"], sc["n_steps"]
        weak = (f"weak scaling at nx = round({tables.format_value(sc['weak']['nx_per_rank'])} √P) for P in "
                f"{', '.join(map(str, sc['weak']['ranks']))}")
    elif strong is not None and len(strong):
        layouts = ", ".join(f"({int(r.ranks)}, {int(r.threads)})" for r in strong.itertuples())
        nx, steps, weak = int(strong["nx"].iloc[0]), int(strong["n_steps"].iloc[0]), "weak scaling as tabled"
    else:
        return ""
    max_ranks = int(runs["ranks"].max()) if runs is not None and len(runs) else 1
    text = (f"This profile: strong scaling of the {nx}² periodic Taylor–Green lattice with (ranks, threads per rank) "
            f"in {layouts}, {weak}, {steps} fixed steps per run, each job alone on the machine. ")
    if max_ranks < 36:
        text += (f"Reduced against the thesis, which ran up to 36 CPUs: at most {max_ranks} rank"
                 f"{'s' if max_ranks > 1 else ''} here (the machine has {os.cpu_count()} cores); larger rank counts "
                 f"are the cost model's extrapolation, not measurements.")
    return text


def _scaling_section(p, index):
    runs, model, params = p["scaling_runs"], p["scaling_model"], p["scaling_params"]
    if runs is None:
        return None
    check = scaling_targets(runs, p["targets"])
    met = [c["met"] for c in (check["speedup"], check["ghost_fraction"]) if c["met"] is not None]
    cls = "" if not met else (' class="verdict-pass"' if all(met) else ' class="verdict-fail"')
    reductions = scaling_reductions(p["config"], runs)
    blocks = [Text(f"<p{cls}>{html.escape(captions.scaling_targets_sentence(check))}</p>"),
              Text(f"<p>{html.escape(reductions)}</p>") if reductions else None,
              _figure("scaling_speedup", p["figures"], p["report_figures"], index,
                      captions.scaling_figure(runs, model, params),
                      "Strong-scaling speed-up against the ideal line, and weak-scaling efficiency"),
              _table("scaling_runs", p["tables"], p["report_tables"], index, captions.scaling_runs_table(runs)),
              _table("scaling_model", p["tables"], p["report_tables"], index,
                     captions.scaling_model_table(model, params))]
    return Section("Parallel scaling (Section 2.12, Fig. 2.5)", [b for b in blocks if b is not None], id="scaling")


def _open_nc(path):
    if not path or not Path(path).exists():
        return None
    with xr.open_dataset(path) as ds:
        return ds.load()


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


SWEEP_SECTIONS = {"sound_speed": "sound speed, compressibility (Section 6.3.1, Figs. 6.13–6.15)",
                  "resolution": "resolution (Section 6.3.2, Fig. 6.16)",
                  "h_over_dp": "h/Δp (Section 6.3.2, Figs. 6.17–6.19)",
                  "viscosity": "viscosity form (Section 6.3.3, Fig. 6.20)",
                  "smoothing": "density smoothing (Section 6.3.4, Figs. 6.21–6.25)",
                  "smoothing_length": "constant vs variable smoothing length (Section 6.3.5, Fig. 6.26)",
                  "kernel": "kernel: cubic spline, modified cubic, Wendland (Section 6.4, Table 6.1)"}


def _forced_section(p, index):
    """Chapter 6: the main run's figures, the other runs beside it where a figure overlays them, Table 6.1."""
    from .captions import forced as fc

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


def _kernels_section(p, index):
    """Chapter 7: the clumping runs, the analytic kernel figures and the chapter's table, in thesis order."""
    import json

    from .captions import kernels as kc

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


def stale_warning_html(stale):
    """The one-line warning at the top of the report when some of its run files were made by another solver."""
    n = len(stale)
    return (f'<p class="verdict-fail" id="stale-warning"><strong>Warning:</strong> {n} run file'
            f'{"s" if n != 1 else ""} behind this report {"were" if n != 1 else "was"} made by another solver '
            f'version than the current one (solver_hash {html.escape(", ".join(stale_hashes(stale)))}, now '
            f'{html.escape(str(stale[0]["current"]))}); their numbers may be out of date. The files and how to '
            f'rerun them: <a href="#stale-runs">Provenance, stale runs</a>.</p>')


def stale_runs_html(stale, n_runs, current):
    """The provenance block on stale runs: how many of the report's run files came from another solver, which
    (path, their hash against the current one), and the commands that rerun them."""
    cur = html.escape(str(current))
    if not stale:
        return (f'<p id="stale-runs">Stale runs: 0 of {n_runs} run files; every run file was made by the current '
                f'solver (solver_hash <code>{cur}</code>).</p>')
    n = len(stale)
    rows = "".join(f"<tr><td><code>{html.escape(r['path'])}</code></td>"
                   f"<td><code>{html.escape(r['solver_hash'] or 'none (made before the hash existed)')}</code></td>"
                   f"<td><code>{html.escape(str(r['current']))}</code></td></tr>" for r in stale)
    every, exact = rerun_commands(stale)
    return (f'<p id="stale-runs" class="verdict-fail">Stale runs: {n} of {n_runs} run files were made by another '
            f'solver version than the current one (solver_hash <code>{cur}</code>); every number computed from '
            f'them may be out of date.</p>'
            f'<table class="stale-runs"><thead><tr><th>run file</th><th>its solver_hash</th>'
            f'<th>current solver_hash</th></tr></thead><tbody>{rows}</tbody></table>'
            f'<p>Rerun every simulation with <code>{html.escape(every)}</code>, or exactly these files with '
            f'<code>{html.escape(exact)}</code>.</p>')


def _provenance_section(p):
    git = git_info(p["repo"])
    versions = package_versions()
    bench = read_benchmarks(p["benchmarks"])
    kv = {
        "profile": p["profile"],
        "config files": ", ".join(p["configfiles"]) or "(none)",
        "git commit": git["describe"],
        "generated": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "packages": ", ".join(f"{k} {v}" for k, v in versions.items()),
    }
    dl = "<dl class=\"kv\">" + "".join(f"<dt>{html.escape(k)}</dt><dd>{html.escape(str(v))}</dd>"
                                     for k, v in kv.items()) + "</dl>"
    blocks = [Text(dl)]
    if p["run_files"]:
        blocks.append(Text(stale_runs_html(p["stale"], len(p["run_files"]), p["solver_hash"])))
    if not bench.empty:
        shown = bench.sort_values(["rule", "job"]).rename(columns={"s": "wall_time_s"})
        blocks.append(Table(fragment=tables.html_table(shown), caption=captions.runtime_total(bench),
                            id="table-benchmarks"))
    cfg_yaml = yaml.safe_dump(p["config"], sort_keys=False, default_flow_style=None)
    blocks.append(Text("<details><summary>Resolved configuration (after defaults)</summary><pre>"
                       + html.escape(cfg_yaml) + "</pre></details>"))
    return Section("Provenance", blocks, id="provenance")


def _table_csv(p, name):
    files = p["tables"].get(name)
    return _read_csv(files["csv"]) if files else None


def _non_physical_bound(p):
    """The ledger's bound on non-physical work (targets.non_physical_rel, schema default 0.01)."""
    return float((p.get("targets") or {}).get("non_physical_rel", 0.01))


def _glance_section(p):
    """The first section: every target and published number beside ours (reports.glance)."""
    rows = []
    if not p["errors"].empty:
        rows += glance.validation_rows(p["errors"], p["targets"], p["reference"])
    rows += glance.ledger_row(_table_csv(p, "energy_ledger"), p["ledger_tolerance"], p["run_files"])
    rows += glance.non_physical_row(_table_csv(p, "energy_ledger"), _non_physical_bound(p), p["run_files"])
    if p["scaling_runs"] is not None:
        rows += glance.scaling_rows(scaling_targets(p["scaling_runs"], p["targets"]), p["run_files"])
    rows += glance.decaying_rows(_table_csv(p, "decaying_comparison"), p["run_files"])
    rows += glance.mixer_rows(_table_csv(p, "mixer_table"), _table_csv(p, "mixer_mixing"), p["run_files"])
    rows += glance.forced_rows(_table_csv(p, "forced_table"), p["run_files"])
    rows += glance.kernel_rows(_table_csv(p, "kernels_table"), p["run_files"])
    rows += glance.same_field_rows(_read_csv((p.get("same_field") or {}).get("table")), p["run_files"],
                                   (p.get("same_field") or {}).get("highlight", "sphmix"))
    blocks = [Text(stale_warning_html(p["stale"]))] if p["stale"] else []
    if rows:
        table = glance.glance_table(rows, p["stale"])
        blocks.append(Table(fragment=glance.glance_html(table), caption=glance.caption(table), id="table-glance"))
    if not blocks:
        return None
    return Section("At a glance", blocks, id="at-a-glance")


def _same_field_section(p, index):
    """Chapter 5 beyond the thesis: SPH and the spectral solver from the same initial field."""
    from .captions import same_field as sc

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
                 f"sphmix preset in the keys the table lists; the preset is what the best of them became.</p>")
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


def _mixer_section(p, index):
    """Chapter 3: the twin-cam mixer's figures in thesis order and its two tables."""
    from .captions import mixer as mc

    m = p.get("mixer") or {}
    runs = [(r, _open_nc(s)) for r, s in zip(m.get("runs") or [], m.get("summaries") or [])]
    runs = [(r, s) for r, s in runs if s is not None]
    if not any(r["role"] == "main" for r, _ in runs):
        return None
    roles = {r["role"] for r, _ in runs}
    reference = _open_nc(m["reference"]) if m.get("reference") else None
    figs, rfigs, tabs, rtabs = p["figures"], p["report_figures"], p["tables"], p["report_tables"]

    def fig(name, caption_fn, alt):
        if name not in figs:
            return None
        return _figure(name, figs, rfigs, index, caption_fn(runs), alt)

    subs = [
        Section("Geometry and validation against the experiment (Sections 3.5.1-3.5.3, Figs. 3.3-3.6)", [b for b in (
            fig("mixer_geometry", mc.geometry_caption, "Twin-cam geometry"),
            fig("mixer_blob", lambda r: mc.blob_caption(r, "blob", reference), "Dyed blob at 0, 120, 160 s"),
            fig("mixer_rectangle", lambda r: mc.blob_caption(r, "rectangle", reference), "Dyed rectangle"),
            _table("mixer_transport", tabs, rtabs, index, mc.transport_caption(_table_csv(p, "mixer_transport")))
            if "mixer_transport" in tabs else None,
            fig("mixer_resolution", mc.resolution_caption, "Blob at three resolutions") if "resolution" in roles
            else None,
            fig("mixer_viscosity", mc.viscosity_caption, "Blob at two viscosities") if "viscosity" in roles
            else None,
            fig("mixer_compare", mc.compare_caption, "Thesis and sphmix methods") if "compare" in roles else None)
            if b], id="mixer-validation"),
        Section("Finite-time Lyapunov exponents and manifolds (Section 3.6.1, Figs. 3.7-3.8)", [b for b in (
            fig("mixer_ftle", mc.ftle_caption, "Forward and backward FTLE"),
            fig("mixer_manifolds", mc.manifold_caption, "Stable and unstable manifolds over the blob")) if b],
            id="mixer-ftle"),
        Section("Counter-rotating cams (Section 3.6.2, Fig. 3.9)", [b for b in (
            fig("mixer_counter", mc.counter_caption, "Counter-rotating cams") if "counter" in roles else None,)
            if b], id="mixer-counter"),
        Section("Mixing measure and time scales (Section 3.6.3, Figs. 3.10-3.12)", [b for b in (
            fig("mixer_mixing_maps", mc.mixing_map_caption, "Chamber and inner colourings and M maps"),
            fig("mixer_mixing_curves", mc.curves_caption, "Mean M against time"),
            _table("mixer_mixing", tabs, rtabs, index, mc.mixing_table_caption(runs))) if b], id="mixer-mixing"),
        Section("Runs and cost per revolution", [b for b in (
            _table("mixer_table", tabs, rtabs, index, mc.table_caption(runs)),) if b], id="mixer-runs"),
    ]
    intro = [Text(f"<p>{html.escape(mc.reduction(runs))}</p>")]
    return Section("Viscous mixing in the twin-cam mixer (Chapter 3)", intro,
                   subsections=[s_ for s_ in subs if s_.blocks], id="mixer")


def build_report(index, *, title, profile, targets, reference, scenes, figures, report_figures, tables_,
                 report_tables, errors_csv=None, orders_csv=None, details_json=None, profiles=None,
                 centreline_csv=None, centreline_meta=None, reversibility_json=None, conservation_json=None,
                 benchmarks=(), repo=".", config=None, configfiles=(), scaling_runs_csv=None,
                 scaling_model_csv=None, scaling_params_json=None, decaying=None, anticlump_csv=None,
                 ledger_tolerance=1e-3, run_files=(), solver_hash=None, forced=None, kernels=None, mixer=None,
                 same_field=None):
    """Write index.html (and copy its figures and CSVs beside it). Returns the index path.

    figures / report_figures: name -> source PNG / destination inside the report folder;
    tables_ / report_tables: name -> {csv, html} / destination of the CSV copy.
    decaying: chapter 5 analysis files, keys ensemble, runs, fields, accuracy, summaries (list), ensembles (list:
    every preset's ensemble, the main one first). anticlump_csv: analysis/anticlump.csv (the anti-clumping
    caption); ledger_tolerance: the energy-residual tolerance the ledger caption checks against.
    run_files: the run netCDFs behind the report; those whose solver_hash attribute is not ``solver_hash``
    (default: the current solver's) are counted and listed in the provenance section, and a one-line warning
    heads the validation section.
    """
    index = Path(index)
    errors = _read_csv(errors_csv)
    if errors is None:
        errors = pd.DataFrame(columns=["scene", "variant", "resolution", "error", "wall_time_s"])
    orders = _read_csv(orders_csv)
    if orders is None:
        orders = pd.DataFrame(columns=["scene", "variant", "order", "C", "resolution_max", "error_at_finest"])
    p = {
        "errors": errors, "orders": orders, "targets": targets, "reference": reference, "scenes": list(scenes),
        "figures": figures, "report_figures": report_figures, "tables": tables_, "report_tables": report_tables,
        "profiles": profiles or {}, "centreline": _read_csv(centreline_csv),
        "centreline_meta": centreline_meta,
        "reversibility": _read_json(reversibility_json), "conservation": _read_json(conservation_json),
        "benchmarks": list(benchmarks), "repo": repo, "config": config or {}, "configfiles": list(configfiles),
        "profile": profile,
        "scaling_runs": _read_csv(scaling_runs_csv), "scaling_model": _read_csv(scaling_model_csv),
        "scaling_params": (_read_json(scaling_params_json) or {}).get("model"),
        "decaying": decaying or {},
        "forced": forced or {},
        "kernels": kernels or {},
        "mixer": mixer or {},
        "same_field": same_field or {},
        "anticlump": _read_csv(anticlump_csv), "ledger_tolerance": float(ledger_tolerance),
        "run_files": [str(f) for f in run_files],
    }
    if p["run_files"] and solver_hash is None:
        from solver.output import solver_hash as current_solver_hash
        solver_hash = current_solver_hash()
    p["solver_hash"] = solver_hash
    p["stale"] = stale_runs(p["run_files"], solver_hash) if p["run_files"] else []
    if p["centreline"] is not None and p["centreline_meta"] is None:
        first = p["centreline"].iloc[0]
        p["centreline_meta"] = {k: first[k] for k in ("re", "time", "variant", "resolution") if k in first}
    glance_section = _glance_section(p)
    method = Section("The SPH method", [Text(method_html())], id="method")
    intro = ("<p>The thesis (chapter 2) states the formulation but does not benchmark it on these flows; the four "
             "scenes below check it against exact or published solutions, with a ladder of resolutions per "
             "numerical variant, so that accuracy, order of convergence and cost can be compared. Targets and "
             "whether we meet them are in each subsection.</p>")
    blocks = [Text(intro)]
    blocks.append(Text('<p>The verdict on each target is in the <a href="#at-a-glance">at-a-glance table</a> '
                       "at the top; each scene's subsection below says how it was measured.</p>"))
    if p["config"].get("validation"):
        blocks.append(Table(fragment=tables.html_table(design_table(p["config"])),
                            caption="The study as configured in this profile: resolution ladders and scene "
                                    "parameters, and each variant's overrides of the baseline numerical settings.",
                            id="table-design"))
    validation = Section("Validation", blocks, subsections=_validation_sections(p, index), id="validation")
    scaling = _scaling_section(p, index)
    decaying_ = _decaying_section(p, index)
    forced_ = _forced_section(p, index)
    kernels_ = _kernels_section(p, index)
    mixer_ = _mixer_section(p, index)
    same_ = _same_field_section(p, index)
    if decaying_ is not None and same_ is not None:  # a subsection of chapter 5
        decaying_.subsections.append(same_)
        same_ = None
    provenance = _provenance_section(p)
    subtitle = f"Profile {profile}. Thesis: M. Robinson, Turbulence and Viscous Mixing using SPH (Monash 2009)."
    write(index, title, [s for s in (glance_section, method, validation, scaling, mixer_, decaying_, same_, forced_,
                                            kernels_, provenance)
                         if s is not None], subtitle)
    if p["stale"]:  # every table row that came from a stale run file says so (rows carry data-run)
        index.write_text(tables.mark_stale_rows(index.read_text(), p["stale"]))
    return index
