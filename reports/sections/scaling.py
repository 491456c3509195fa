"""The Parallel scaling section (Sec. 2.12, Fig. 2.5): the targets' verdict, what this profile ran against what the
thesis ran, the speed-up figure and the run and cost-model tables."""
from __future__ import annotations

import html
import os

from analysis.scaling import scaling_targets

from .. import captions, tables
from ..html import Section, Text
from .common import _figure, _table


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
