"""Assemble results/report/index.html from the analysis files, figures and tables the workflow produced.

Sections: "At a glance" (every target and published number beside ours, reports.glance), then in the thesis'
order "The SPH method" (chapter 2's formulation), "Validation" (benchmarks of that formulation, reversibility and
conservation checks, stiff and extreme cases, the energy ledger), "Parallel scaling" (Sec. 2.12), "Viscous mixing"
(chapter 3), "Decaying turbulence" (chapter 5), "Forced turbulence" (chapter 6), "Kernels" (chapter 7), then
provenance. Each section is built in reports.sections (one module per study, as reports.captions); this module
reads the inputs and puts the sections in order. Captions are computed from the data (reports.captions). The report
folder is self-contained: figures and CSV tables are copied next to index.html and referenced by relative paths.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

import pandas as pd

from . import tables
from .html import Section, Table, Text, write
from .provenance import stale_runs
from .sections.common import _read_csv, _read_json
from .sections.decaying import _decaying_section
from .sections.forced import _forced_section
from .sections.glance import _glance_section
from .sections.kernels import _kernels_section
from .sections.mixer import _mixer_section
from .sections.provenance import _provenance_section
from .sections.same_field import _same_field_section
from .sections.scaling import _scaling_section
from .sections.validation import _validation_sections, design_table


def method_html():
    return resources.files("reports").joinpath("templates/method.html").read_text()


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
