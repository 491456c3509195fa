"""The Validation section: per-scene subsections (targets, error against resolution and run time, profiles, the
cavity centrelines), the preset comparison, accuracy against cost, anti-clumping (Sec. 2.10), the energy ledger
(Sec. 2.9), reversibility and conservation, and the stiff and extreme cases; and the study-design table."""
from __future__ import annotations

import html

import pandas as pd
import xarray as xr

from .. import captions, tables
from ..html import Section, Text
from ..style import scene_title
from .common import _figure, _read_csv, _table

SCENE_ORDER = ["taylor_green", "couette", "poiseuille", "lid_driven_cavity"]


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


def _non_physical_bound(p):
    """The ledger's bound on non-physical work (targets.non_physical_rel, schema default 0.01)."""
    return float((p.get("targets") or {}).get("non_physical_rel", 0.01))
