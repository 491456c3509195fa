"""Sec. 2.12 captions: strong and weak scaling against the thesis' statement, the issue targets, the cost model."""
from __future__ import annotations

import math

from analysis.literature import LITERATURE as L

from ..format import format_value as fv
from .common import isfinite, pct

THESIS_SCALING = (f"The thesis (Sec. 2.12, Fig. 2.5) decomposes the periodic {L['scaling_n']} lattice into square "
                  "blocks, one per CPU, exchanges particles within 2h_max of a neighbour's block and migrates "
                  f"leavers; it reports a speed-up T(1)/T(n) close to linear up to {L['scaling_cpus']} CPUs (about "
                  f"{L['scaling_per_cpu']} particles per CPU). It gives no table of times, so the comparison is with "
                  "that statement and the ideal line.")


def _x(v, digits=3):
    return f"{float(v):.{digits}g}×" if isfinite(v) else "n/a"


def _us(seconds):
    return f"{1e6 * float(seconds):.3g} µs" if isfinite(seconds) else "n/a"


def _gbs(bps):
    return f"{float(bps) / 1e9:.3g} GB/s" if isfinite(bps) else "n/a"


def scaling_targets_sentence(check):
    """Both issue targets, said plainly with both numbers (check = analysis.scaling.scaling_targets)."""
    sp, gf, nx = check["speedup"], check["ghost_fraction"], check["nx"]
    if sp["met"] is None:
        return (f"Targets (2 ranks at least {sp['target']:g}× faster than 1 rank, ghost exchange below "
                f"{pct(gf['target'])} of the step, both at {nx}²): not checked, {sp['why']}.")
    parts = [f"Target: 2 ranks at least {sp['target']:g}× faster than 1 rank at {nx}². Measured: "
             f"{fv(sp.get('t1'))} s per step on 1 rank, {fv(sp.get('t2'))} s on 2 ranks, a speed-up of "
             f"{_x(sp['value'])}: the target is {'MET' if sp['met'] else 'MISSED'}."]
    if gf["met"] is None:
        parts.append(f"Ghost-fraction target ({pct(gf['target'])}) not checked: {gf['why']}.")
    else:
        parts.append(f"Target: ghost exchange and migration below {pct(gf['target'])} of the loop time on 2 ranks. "
                     f"Measured: {pct(gf['value'])}: the target is {'MET' if gf['met'] else 'MISSED'}.")
    return " ".join(parts)


def scaling_figure(runs, model, params, reductions=""):
    strong = runs[runs["study"] == "strong"]
    weak = runs[runs["study"] == "weak"]
    parts = [THESIS_SCALING]
    if len(strong):
        nx = int(strong["nx"].iloc[0])
        found = "; ".join(f"{int(r.ranks)} rank{'s' if r.ranks > 1 else ''} × {int(r.threads)} thread"
                          f"{'s' if r.threads > 1 else ''}: {_x(r.speedup)} (efficiency {pct(r.efficiency)})"
                          for r in strong.sort_values(["cores", "ranks"]).itertuples() if r.cores > 1)
        base = strong[(strong["ranks"] == 1) & (strong["threads"] == 1)]
        t1 = float(base["step_time_s"].iloc[0]) if len(base) else math.nan
        parts.append(f"(a) Strong scaling of the {nx}² lattice, time per step T (median over the steps after the "
                     f"first two) normalised by 1 rank × 1 thread ({fv(t1)} s)."
                     + (f" We find {found}." if found else " Only the 1-core run was made."))
    if len(weak):
        w = "; ".join(f"P = {int(r.ranks)} (nx = {int(r.nx)}): {pct(r.efficiency)}" for r in weak.itertuples()
                      if r.ranks > 1)
        parts.append(f"(b) Weak scaling at about {int(weak.particles_per_rank.iloc[0]):,} particles per rank, "
                     f"efficiency T(1)/T(P): " + (w if w else "only the 1-rank run was made") + ".")
    starved = starved_runs(runs)
    if starved:
        parts.append(starved)
    ms = model[model["study"] == "strong"] if model is not None and len(model) else None
    if ms is not None and len(ms):
        top = ms.sort_values("ranks").iloc[-1]
        parts.append(f"Dashed: the cost model ({scaling_model_text(params)}); it predicts a speed-up of "
                     f"{_x(top.speedup_model)} at {int(top.ranks)} ranks"
                     + (f" ({_x(top.speedup_calibrated)} calibrated, dotted)"
                        if isfinite(top.speedup_calibrated) and abs(top.speedup_calibrated - top.speedup_model) > 1e-9
                        else "") + ", an extrapolation this 2-core machine cannot check.")
    if reductions:
        parts.append(reductions)
    return " ".join(parts)


def starved_runs(runs, below=0.8):
    """A sentence naming the runs that got less than `below` of their cores (cpu time / wall time), if any."""
    if runs is None or "cpu_cores_used" not in runs.columns:
        return ""
    seen, bad = set(), []
    for r in runs.itertuples():
        key = (r.ranks, r.threads, r.nx)
        if key in seen or not isfinite(r.cpu_cores_used):
            continue
        seen.add(key)
        if r.cpu_cores_used < below * r.cores:
            bad.append(f"{int(r.ranks)} × {int(r.threads)} at {int(r.nx)}² got {r.cpu_cores_used:.2g} of its "
                       f"{int(r.cores)} core{'s' if r.cores > 1 else ''}")
    if not bad:
        return ""
    return ("The machine is shared and was busy: " + "; ".join(bad) + " on average (cpu time / wall time of the "
            "whole job, start-up and output included), so those step times may be slowed by other load (not "
            "measured): a slowed 1-core baseline would inflate every speed-up, a slowed multi-core run deflate its "
            "own.")


def scaling_model_text(params):
    p = params or {}
    cal = (f"; the calibrated variant divides the compute term of every multi-rank run by e = "
           f"{fv(p.get('compute_efficiency'))}, the compute efficiency that makes it reproduce the measured "
           f"{p.get('calibrated_at_ranks')}-rank run (imbalance, shared memory bandwidth, a busy machine)"
           if p.get("calibrated_at_ranks") else "")
    return (f"T(P) = C/(e·P) + s·G(P) + α·m·k(P) + b·R(P)/β with C = {fv(p.get('compute_s'))} s the 1-core compute time, "
            f"s = {fv(p.get('ghost_cost_s_per_particle'))} s per ghost particle from the 1-rank run, G and R the ghost "
            f"and remote-ghost particles per rank (a {p.get('layers')}-layer band along the block perimeter), k the "
            f"neighbour ranks, α = {_us(p.get('latency_s'))} and β = {_gbs(p.get('bandwidth_bytes_per_s'))} from the "
            f"{p.get('network_source', 'ping-pong')}, m = {fv(p.get('messages_per_neighbour'))} messages per neighbour "
            f"and b = {fv(p.get('bytes_per_remote_ghost'))} bytes per remote ghost per step, {p.get('comm_source')}"
            + cal)


def scaling_runs_table(runs):
    if runs is None or runs.empty:
        return "No scaling runs in this profile."
    return ("Every scaling run: time per step (median after the first two steps; 'loop mean' = loop time / steps "
            "where the run has no median), core-ns per particle-step = T × cores / particles (the step's cost "
            "against the yardstick is measured in benchmarks/, not here), speed-up and efficiency (strong: "
            "T(1)/T and speed-up / cores; weak: efficiency T(1)/T(P) and scaled speed-up P × efficiency), ghost "
            "fraction (ghost exchange + migration over the loop time, slowest rank) and the bytes and messages each "
            "rank sends per step; cpu_cores_used = cpu time / wall time of the job (Snakemake's benchmark), the "
            "cores it really got on this shared machine.")


def scaling_model_table(model, params):
    if model is None or model.empty:
        return ""
    meas = model[model["measured"].astype(bool) & (model["ranks"] > 1)]
    err = "; ".join(f"{r.study} P = {int(r.ranks)}: model {fv(r.model_step_time_s)} s vs measured "
                    f"{fv(r.measured_step_time_s)} s ({pct(r.model_error)})" for r in meas.itertuples())
    return ("Cost model against measurement and its extrapolation to more ranks (1 thread each; blocks chosen as "
            "square as P allows). " + (f"Where both exist: {err}. " if err else "")
            + "Calibrated = the model with the compute efficiency that makes it reproduce the largest measured "
              "multi-rank run. "
              "Rows without a measured time are predictions only.")
