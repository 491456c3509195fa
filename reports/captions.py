"""Captions computed from the data: what the reference (thesis, analytic solution, published data) says, what
our runs found, and, where a target applies, whether we meet it, said plainly.

Every number in a caption comes from the tables passed in; the only fixed numbers here are the published ones
(exact solutions, the thesis' statements) and the targets handed in by the workflow config.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from analysis.literature import LITERATURE as L
from analysis.targets import RESOLUTION_KEY, check_target, meets, scene_tolerance

from .style import scene_title
from .tables import format_value as fv
from .tables import decaying_h, is_met, run_status, stopped_mask

REFERENCE = {
    "taylor_green": "the exact Navier–Stokes solution, whose kinetic energy decays as exp(−16π²νt) "
                    "(Taylor & Green 1937)",
    "couette": "the analytic start-up series solution (Morris, Fox & Zhu 1997)",
    "poiseuille": "the analytic start-up series solution (Morris, Fox & Zhu 1997)",
    "lid_driven_cavity": "the centreline velocities of Ghia, Ghia & Shin (1982)",
}
RES_KEY = RESOLUTION_KEY
METRIC = {
    "taylor_green": "the relative error of the fitted kinetic-energy decay rate",
    "couette": "the largest (over snapshot times) RMS deviation of the particle velocities from the analytic "
               "profile, relative to the wall speed",
    "poiseuille": "the largest (over snapshot times) RMS deviation of the particle velocities from the analytic "
                  "profile, relative to the steady peak speed",
    "lid_driven_cavity": "the RMS deviation of the SPH centreline velocities from Ghia et al. at their "
                         "tabulated points, relative to the lid speed",
}


def pct(x):
    """0.0123 -> '1.23%' (3 significant digits)."""
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{100 * float(x):.3g}%"


def _finest(df):
    return df.sort_values("resolution").iloc[-1]


def _verdict(value, target):
    if value is None or not np.isfinite(value):
        return "could not be evaluated (no finite error)"
    return (f"meets the {pct(target)} target" if meets(value, target)
            else f"FAILS the {pct(target)} target")


def target_sentence(errors, scene, targets, reference):
    """One sentence: is the scene's target met by the reference variant (or why it is not checked); the verdict
    is analysis.targets.check_target's."""
    c = check_target(errors, scene, targets, reference)
    key = RES_KEY.get(scene, "n")
    if c.tolerance is None:
        return ""
    if c.reason.startswith("the reference variant"):
        return f"The reference variant {reference} was not run for this scene, so the target is not checked."
    tol = c.tolerance
    ref = errors[(errors["scene"] == scene) & (errors["variant"].astype(str) == str(reference))]
    if scene == "taylor_green":
        n_t, re_t = int(targets["taylor_green_nx"]), float(targets["taylor_green_re"])
        head = f"Target: decay rate within {pct(tol)} at nx = {n_t}, Re = {re_t:g}"
        if not c.row:
            finest = _finest(ref)
            return (f"{head}. This profile did not run that case (finest nx = {int(finest['resolution'])}, Re = "
                    f"{fv(finest.get('re'))}); at its finest resolution the {reference} error is "
                    f"{pct(finest['error'])}, which "
                    f"{'would meet' if meets(finest['error'], tol) else 'would not meet'} the target.")
        if c.status:
            return (f"{head}: the {reference} run {c.status}, so it does NOT meet the target (no error to check).")
        return (f"{head}: {reference} is off by {pct(c.value)}, so it {_verdict(c.value, tol)}."
                + _falls_with_resolution(ref, reference))
    what = ("transient profiles within {} (L2, relative to the peak speed)" if scene != "lid_driven_cavity"
            else "centrelines within {} of Ghia et al. (relative to the lid speed)").format(pct(tol))
    run = f"The finest {reference} run ({key} = {int(c.row['resolution'])})"
    if c.status:
        return f"Target: {what}. {run} {c.status}, so it does NOT meet the target (no error to check)."
    if scene != "lid_driven_cavity":
        return f"Target: {what}. {run} has a largest profile error of {pct(c.value)}: it {_verdict(c.value, tol)}."
    rms = float(c.row["error"])
    return (f"Target: {what}. {run} deviates by {pct(rms)} RMS and {pct(c.value)} at worst: point by point (the "
            f"target's measure) it {_verdict(c.value, tol)}; in RMS it {_verdict(rms, tol)}.")


def _falls_with_resolution(ref, reference):
    """' Its error falls with nx from ... to ...' (or does not), over the reference variant's ladder."""
    sub = ref.sort_values("resolution")
    e = pd.to_numeric(sub["error"], errors="coerce").to_numpy(float)
    n = sub["resolution"].astype(int).to_numpy()
    if len(e) < 2 or not np.all(np.isfinite(e)):
        return ""
    ladder = ", ".join(f"{pct(x)} (nx = {k})" for x, k in zip(e, n))
    if np.all(np.diff(e) < 0):
        return f" Its error falls with nx from {n[0]} to {n[-1]}: {ladder}."
    return f" Its error does NOT fall monotonically with nx: {ladder}."


def error_vs_resolution(errors, orders, scene, targets, reference):
    df = errors[errors["scene"] == scene]
    key = RES_KEY[scene]
    parts = [f"{scene_title(scene)}: error against resolution ({key}), log–log, one line per variant; dashed "
             f"lines are least-squares fits error = C·{key}^−p. The error is {METRIC[scene]}; the reference is "
             f"{REFERENCE[scene]}."]
    found = []
    for _, row in orders[orders["scene"] == scene].iterrows():
        p = row["order"]
        fin = row.get("finest_status")
        fin = fin if isinstance(fin, str) and fin.startswith("stopped at") else pct(row["error_at_finest"])
        found.append(f"{row['variant']}: p = {fv(p, '.2f') if np.isfinite(p) else 'n/a'}, "
                     f"{fin} at {key} = {int(row['resolution_max'])}")
        st = row.get("stopped")
        if isinstance(st, str) and st:
            found[-1] += f" (left out of the fit: {st})"
    if found:
        parts.append("We find " + "; ".join(found) + ".")
    sub = orders[orders["scene"] == scene]
    diverging = [str(v) for v, p in zip(sub["variant"], sub["order"]) if np.isfinite(p) and p < 0]
    if diverging:
        parts.append(f"The error of {', '.join(diverging)} GROWS with resolution: "
                     f"{'it does' if len(diverging) == 1 else 'they do'} not converge on this ladder.")
    if len(df):
        finest = df[df["resolution"] == df["resolution"].max()]
        fe = pd.to_numeric(finest["error"], errors="coerce")
        if len(finest) > 1 and fe.notna().any():
            best = finest.loc[fe.idxmin()]
            parts.append(f"Most accurate at the finest resolution: {best['variant']}.")
    parts.append("SPH's integral interpolant is second-order accurate, but the summation over disordered "
                 "particles adds an error that does not vanish with resolution alone (thesis Sec. 2.1), so an "
                 "order below 2, or a flattening at fine resolution, is the expected SPH behaviour.")
    parts.append(target_sentence(errors, scene, targets, reference))
    return " ".join(parts)


def error_vs_runtime(errors, scene, targets, reference):
    df = errors[errors["scene"] == scene]
    key = RES_KEY[scene]
    parts = [f"{scene_title(scene)}: error against wall time of the run, log–log, one line per variant; the "
             f"numbers by the points are the resolution {key}."]
    rows = []
    for variant, sub in df.groupby("variant", sort=False):
        f = _finest(sub)
        rows.append((str(variant), float(f["wall_time_s"]), float(f["error"]), int(f["resolution"])))
    if rows:
        parts.append("At each variant's finest resolution: " + "; ".join(
            f"{v} {fv(t, '.3g')} s for {pct(e)} ({key} = {n})" for v, t, e, n in rows) + ".")
        finite = [r for r in rows if np.isfinite(r[1]) and np.isfinite(r[2]) and r[2] > 0]
        if len(finite) > 1:
            cheapest = min(finite, key=lambda r: r[1] * r[2])
            parts.append(f"Smallest error × time product: {cheapest[0]}.")
    return " ".join(parts)


def runtime_panel(errors, scenes):
    total = pd.to_numeric(errors["wall_time_s"], errors="coerce").sum()
    return (f"Error against run time for all {len(list(scenes))} validation scenes, one panel each, one line per "
            f"variant (resolution increases along each line). The {len(errors)} validation runs took "
            f"{fv(total, '.4g')} s of solver wall time in total.")


def channel_profiles(profiles, targets):
    scene = str(profiles.attrs.get("scene"))
    key = profiles.attrs.get("resolution_key", "ny")
    res = profiles.attrs.get("resolution")
    variant = profiles.attrs.get("variant")
    tol = float(targets["profile_rel"])
    times = np.asarray(profiles["snapshot_time"].values, float)
    errs = np.asarray(profiles["profile_error"].values, float)
    each = "; ".join(f"t = {t:.4g} s: {pct(e)}" for t, e in zip(times, errs))
    worst = float(np.nanmax(errs)) if errs.size and np.isfinite(errs).any() else float("nan")
    what = "the upper wall set moving at t = 0" if scene == "couette" else "a body force switched on at t = 0"
    return (f"{scene_title(scene)} from rest with {what}: velocity u of every fluid particle (dots) against "
            f"{REFERENCE[scene]} (lines) at each snapshot time; finest {variant} run, {key} = {res}. Morris, Fox "
            f"& Zhu (1997) report close agreement of their SPH profiles with the series solution at these times. "
            f"We find L2 errors (relative to the peak speed) of {each}. Largest {pct(worst)}: this "
            f"{_verdict(worst, tol)}.")


def cavity_centreline(centreline, targets, meta):
    tol = float(targets["cavity_rel"])
    g = centreline[centreline["kind"] == "ghia"]
    dev = (g["sph"] - g["ghia"]).abs()
    rms = float(np.sqrt(np.mean(dev ** 2))) if len(dev) else float("nan")
    worst = g.loc[dev.idxmax()] if len(dev) else None
    text = (f"Lid-driven cavity at Re = {fv(meta.get('re'))}: u on the vertical centreline and v on the horizontal "
            f"one (SPH, Shepard-interpolated from the final snapshot at t = {fv(meta.get('time'))}, "
            f"{meta.get('variant')} run, nx = {meta.get('resolution')}) against {REFERENCE['lid_driven_cavity']}. "
            f"Deviation relative to the lid speed: {pct(rms)} RMS")
    if worst is not None:
        where = "y" if worst["line"] == "u_vertical" else "x"
        text += (f", largest {pct(float(dev.max()))} ({'u' if where == 'y' else 'v'} at {where} = "
                 f"{float(worst['s']):.4g})")
    text += f". Against the {pct(tol)} target this {_verdict(float(dev.max()) if len(dev) else float('nan'), tol)}"
    text += " point by point" + (f" and {_verdict(rms, tol)} in RMS." if np.isfinite(rms) else ".")
    return text


def decay_table(table, targets):
    tol = float(targets["taylor_green_decay_rel"])
    checked = table[table["meets_target"].notna()]
    text = ("Taylor–Green kinetic-energy decay rate k (fitted to log E over t ≥ 0.1 t_end) against the exact "
            f"16π²ν. Target: within {pct(tol)} at nx = {int(targets['taylor_green_nx'])}, "
            f"Re = {float(targets['taylor_green_re']):g}.")
    if checked.empty:
        return text + " No run of this profile is at the target resolution and Reynolds number."
    met = checked["meets_target"].map(is_met).astype(bool)
    stopped = checked["meets_target"].map(lambda v: isinstance(v, str) and v.startswith("stopped at")).astype(bool)
    fails = checked[~met & ~stopped]
    text += f" {int(met.sum())} of {len(checked)} variants at the target resolution meet it"
    text += (f"; failing: {', '.join(f'{r.variant} ({pct(r.relative_error)})' for r in fails.itertuples())}"
             if len(fails) else "")
    text += (f"; stopped (not met): {'; '.join(f'{r.variant} {r.meets_target}' for r in checked[stopped].itertuples())}"
             if stopped.any() else "")
    return text + "."


def channel_errors_table(table, targets):
    if table.empty:
        return "Couette / Poiseuille profile errors: no runs."
    tol = float(targets["profile_rel"])
    fails = table[~table["meets_target"].map(is_met).astype(bool)]
    return (f"Couette and Poiseuille profile error at every snapshot time of every run (RMS over fluid particles, "
            f"relative to the peak speed), against the {pct(tol)} target: {len(table) - len(fails)} of "
            f"{len(table)} (run, time) pairs meet it.")


def cavity_table(table, targets):
    tol = float(targets["cavity_rel"])
    n_ok = int(table["meets_target"].map(is_met).sum())
    return (f"SPH centreline velocities at the points tabulated by Ghia et al. (1982), beside their values; "
            f"{n_ok} of {len(table)} points lie within {pct(tol)} of the lid speed.")


def errors_table(table):
    text = (f"All {len(table)} validation runs: method preset and settings, size, error (metric per scene as in the "
            f"figures, against the exact Taylor–Green decay, Morris et al.'s start-up series and Ghia et al.'s "
            f"centrelines; signed_error = k/k_exact − 1 for Taylor–Green) and the solver's own wall time "
            f"(wall_time_s, whole run; loop_time_s, time stepping only).")
    if stopped_mask(table).any():
        text += " Runs a guard stopped have no error; column failure says why."
    return text


def orders_table(table):
    return ("Convergence orders p from least-squares fits of log error against log resolution, per scene and "
            "variant, with the error at the finest resolution. SPH's integral interpolant is second order; the "
            "thesis (Sec. 2.1) notes the summation over disordered particles adds an error that does not vanish "
            "with resolution alone, so p < 2 is expected.")


def reversibility_sentence(rev, roundoff=1e-8):
    if not rev:
        return ""
    ladder = rev.get("ladder") or [{"n_steps": rev.get("n_steps"), "max_distance_dp": rev.get("max_distance_dp")}]
    first, last = ladder[0], ladder[-1]
    d0, d1 = float(first["max_distance_dp"]), float(last["max_distance_dp"])
    if not np.isfinite(d1):
        verdict = "the round trip produced no finite distance"
    elif d1 < roundoff:
        verdict = "the particles return to their starting positions to round-off, as the thesis states"
    elif d0 < roundoff:
        verdict = (f"the step is reversible to round-off (the {first['n_steps']}-step round trip ends "
                   f"{fv(d0)} dp from the start), and the longer trips show that round-off being amplified by the "
                   f"chaotic particle dynamics, not a time-asymmetric step")
    else:
        verdict = (f"the particles do NOT return to their starting positions even after {first['n_steps']} steps "
                   f"({fv(d0)} dp): the step is not time-reversible")
    trips = "; ".join(f"{r['n_steps']} steps: {fv(float(r['max_distance_dp']))} dp" for r in ladder)
    return (f"Reversibility (thesis Sec. 2.7: without viscosity the leapfrog of (2.7.6)–(2.7.11), with dρ/dt "
            f"evaluated at the end of the step, is reversible up to machine precision). An inviscid Taylor–Green "
            f"vortex (nx = {rev.get('nx')}, fixed dt = {fv(rev.get('dt'))}, no particle shifting) was run N steps, "
            f"every velocity reversed, and run N steps again; the largest distance from the start is {trips} "
            f"(RMS at the longest trip {fv(rev.get('rms_distance_dp'))} dp). So {verdict}.")


def conservation_sentence(cons):
    if not cons:
        return ""
    px, py = cons.get("momentum_x_drift"), cons.get("momentum_y_drift")
    em, et = cons.get("mechanical_energy_drift"), cons.get("total_energy_drift")
    mom = max(abs(float(px)), abs(float(py)))
    mom_verdict = ("conserved to round-off" if mom < 1e-10 else
                   "not conserved to round-off (the antisymmetric pair forces should make it so)")
    return (f"Conservation (thesis Sec. 2.5.2: antisymmetric pair forces conserve linear momentum; Sec. 2.9: without "
            f"viscosity kinetic plus elastic energy is conserved). Inviscid periodic Taylor–Green, nx = "
            f"{cons.get('nx')}, t_end = {fv(cons.get('t_end'))}, {cons.get('n_steps')} steps: momentum drift "
            f"{fv(px)} (x) and {fv(py)} (y) of M·U, so momentum is {mom_verdict}; kinetic + elastic energy drifts "
            f"by {pct(em)} and the total energy by {pct(et)} of its initial value.")


def stability_table(table):
    if table.empty:
        return "No stability cases in this profile."
    counts = table["outcome"].value_counts()
    summary = ", ".join(f"{int(n)} {k}" for k, n in counts.items())
    bad = table[~table["as_expected"].astype(bool)]
    text = (f"Stiff and extreme Taylor–Green cases: ran = finished (exit 0), refused = the solver declined the "
            f"input before stepping (exit 2, e.g. the step-budget check of a stiff viscous case), stopped = a guard "
            f"ended the run (exit 3). Outcomes: {summary}. ")
    if len(bad):
        text += ("NOT as expected: " + "; ".join(f"{r.case} (expected {r.expected}, got {r.outcome})"
                                                 for r in bad.itertuples()) + ".")
    else:
        text += "Every case behaved as expected."
    return text


def runtime_total(benchmarks):
    if benchmarks is None or benchmarks.empty:
        return ""
    total = float(benchmarks["s"].sum())
    return (f"Wall time of every solver job as Snakemake measured it ({len(benchmarks)} jobs, "
            f"{total:.4g} s in total, {total / 60:.3g} min).")


def isfinite(x):
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


# ----------------------------------------------------------------------------------------------- scaling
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
            "whole job, start-up and output included), so those step times are probably slowed by other load: a "
            "slowed 1-core baseline inflates every speed-up, a slowed multi-core run deflates its own.")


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
            "where the run has no median), core-ns per particle-step = T × cores / particles (1,290 ns is the "
            "1-thread yardstick of PERFORMANCE.md for one rate evaluation at 300²), speed-up and efficiency (strong: "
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


# ----------------------------------------------------------------------------------------------- chapter 5
def _runs(n):
    return f"{int(n)} run{'s' if int(n) != 1 else ''}"


def _t(value, t_end):
    if value is None or not isfinite(value):
        return f"not reached by t = {float(t_end):g}"
    return f"t = {float(value):.3g}"


def decaying_reduction(ens):
    """What this profile reduced against the thesis' chapter 5 (300², t = 60, 12 runs), from the ensemble."""
    a = ens.attrs
    n, t_end, nr = int(a["n"]), float(a["t_end_common"]), int(a["n_runs"])
    parts = []
    if n < L["ch5_n"].value:
        parts.append(f"{n}² fluid particles instead of {L['ch5_n']} (h = {decaying_h(a):.3g} instead of "
                     f"{L['ch5_h']})")
    if t_end < L["ch5_t_L"].value:
        parts.append(f"runs end at t = {t_end:g} instead of t ≥ {L['ch5_t_L'].value:g}")
    if nr < 12:
        parts.append(f"{nr} seed{'s' if nr != 1 else ''} instead of 12")
    method = a.get("cfg_method")
    if method:
        how = (f" Method: the {method} preset ({wall_text(a.get('cfg_wall_order')).split(' (')[0]}, "
               f"{anticlump_text(a.get('cfg_anticlump'), a.get('cfg_anticlump_form'), a.get('cfg_anticlump_tension'))}"
               f", {a.get('cfg_kernel')}, {a.get('cfg_viscosity')})"
               + ("." if method == "thesis" else ", not the thesis' own method."))
    else:
        how = ""
    if not parts:
        return "This profile runs the thesis' own settings (300², t ≥ 60, 12 seeds)." + how
    return "Reduced against the thesis in this profile: " + "; ".join(parts) + "." + how


def decaying_initial_field(fields):
    n = int(fields.attrs.get("n", 0))
    return (f"Initial velocity field (thesis Fig. 5.1), seed {fields.attrs.get('initial_seed')}: arrows are the "
            f"velocity of the fluid particles on the {n}² lattice (at most 40 arrows per side), coloured by "
            "the vorticity from the least-squares gradient (5.3.1); the dots are the four layers of wall particles. "
            "The field is the 65 × 65 Chebyshev series (5.2.1)–(5.2.2), tapered by (5.2.3), projected onto its "
            "divergence-free part (5.2.5) and, unlike the thesis' recipe read literally, with its stream function "
            "tapered too, so that no slip velocity is left at the walls; U_rms = 1, E(0) = 2000.")


def decaying_vorticity(fields, group):
    cls = fields.attrs.get("classes", "")
    if f"{group}_omega" not in fields:
        what = "strong" if group == "strong" else "no or weak"
        return (f"The thesis' Fig. {'5.2' if group == 'strong' else '5.4'} shows a run with {what} spin-up; none of "
                f"our {fields.attrs.get('n_runs')} ensemble runs is in that class (classes {cls}), so there is "
                "nothing to show.")
    seed = fields.attrs.get(f"{group}_seed")
    times = ", ".join(f"{t:.3g}" for t in fields[f"{group}_time"].values)
    fluid = np.asarray(fields[f"{group}_kind"].values) == 0
    peak = np.nanmax(np.abs(np.asarray(fields[f"{group}_omega"].values, float)[:, fluid]), axis=1)
    pale = ""
    if peak.size > 1 and peak[-1] < 0.2 * 5.0:
        first_pale = float(fields[f"{group}_time"].values[int(np.argmax(peak < 1.0))])
        pale = (f" The largest |ω| falls from {peak[0]:.3g} at the first panel to {peak[-1]:.2g} at the last; with "
                f"the thesis' ±5 scale the panels from t = {first_pale:.3g} on are pale because the flow has lost "
                "most of its energy by then (Fig. 5.5), not because the field is missing.")
    if group == "strong":
        return (f"Vorticity of seed {seed}, the ensemble run with the largest |L̃| among the strong spin-up runs "
                f"(classes: {cls}), at t = {times}; colours clipped to ±5 as in the thesis' Fig. 5.2, where the "
                "initial field decays into one large vortex filling the box." + pale)
    other = fields.attrs.get("other_class")
    return (f"Vorticity of seed {seed}, the run with the least spin-up among the '{other}' runs (classes: {cls}), "
            f"at t = {times}; clipped to ±5. The thesis' Fig. 5.4 shows such a run decaying to a dipole rather than "
            "a single monopole." + pale)


def decaying_angular_momentum(ens, runs_table):
    a = ens.attrs
    level, by, t_end = float(a["strong_level"]), float(a["strong_by"]), float(a["t_end_common"])
    reached = pd.to_numeric(runs_table["t_L"], errors="coerce").dropna()
    when = (f"|L̃| reaches {level:g} at a median t = {reached.median():.3g} in {len(reached)} runs"
            if len(reached) else f"no run reaches |L̃| = {level:g} by t = {t_end:g}")
    short = (f" Our runs end at t = {t_end:g}, so a run that would reach {level:g} between t = {t_end:g} and "
             f"{by:g} counts as weak or none here." if t_end < by else "")
    return (f"Normalised angular momentum L̃(t) of each of the {_runs(a['n_runs'])} (thesis Fig. 5.3), from the "
            f"diagnostics at every diag step. Left: L/L_R with L_R = √(2EI), I = 8ρ/3, a rigid rotation of the "
            "same mass and energy (the definition the thesis states); right: the thesis' printed L_n = √(4ρE), "
            "which is √(4/3) = 1.155 times smaller, so the same run reads 15% higher. Thick lines: runs with no "
            f"or weak spin-up (colours: the class from the left-hand, rigid-rotation L̃, in both panels). Classes (|L̃| ≥ {level:g} by t = {by:g} strong, max |L̃| < "
            f"{0.3:g} none, weak between): {int(a['counts_strong'])} strong, {int(a['counts_weak'])} weak, "
            f"{int(a['counts_none'])} none; the thesis found {L['ch5_strong']} strong, {L['ch5_none'].value} "
            f"little or none, Clercx et al. (1999) {L['clercx_strong'].value} strong, {L['clercx_weak'].value} "
            f"weak, {L['clercx_none'].value} none. The thesis' strong runs reach {L['ch5_L_level']} by "
            f"t {L['ch5_t_L']} (Clercx {L['clercx_t_L']}); "
            f"here {when}.{short} {decaying_reduction(ens)}")


def decaying_energy(ens, conv_table=None):
    a = ens.attrs
    t_end, level = float(a["t_end_common"]), float(a["energy_level"])
    t_e = float(a.get("t_E", math.nan))
    e_end = float(ens["energy_norm_mean"].values[-1])
    text = (f"Ensemble mean of E(t)/E(0) over {_runs(a['n_runs'])} (thick; each run thin), E(0) = 2000 (thesis "
            f"Fig. 5.5). The thesis and Clercx et al. (1999) decay from 1 to {L['ch5_E_level']} over about "
            f"{L['clercx_t_E'].value:g} time units at Re = {L['ch5_re']}. " + (f"Ours reaches {level:g} at t = {t_e:.3g}" if isfinite(t_e) else
                               f"Ours does not reach {level:g}: not reached by t = {t_end:g}")
            + f"; E/E(0) = {e_end:.3g} at t = {t_end:g}.")
    if isfinite(t_e) and t_e < 0.75 * L["ch5_t_E"].value and int(a["n"]) < L["ch5_n"].value:
        text += (f" The decay is much faster than the thesis': at {int(a['n'])}² the smoothing length is "
                 f"{decaying_h(a):.3g} (thesis {L['ch5_h']}), so the energetic "
                 "Chebyshev modes of order ~8 (wavelength ~0.5) span only a few h and are dissipated numerically "
                 "within a few time units; see the resolution runs (Fig. 5.7) for how this changes with n.")
    return text + " " + decaying_reduction(ens)


def decaying_k2(ens):
    a = ens.attrs
    parts = [f"Ensemble mean of <k²> = Ω/E (5.6.2) in integer wavenumbers (λ = 2L/k), from the snapshots "
             f"(thesis Fig. 5.6; thin: each run). Dashed: Clercx et al.'s t^{L['clercx_p']} over 0.7 < t < 10 "
             f"and the thesis' t^{L['ch5_p_late'].value:g} after t ≈ 20; dotted: our least-squares fits over the "
             "same windows."]
    for name, who in (("clercx", "0.7 < t < 10"), ("late", "t > 20")):
        p = a.get(f"p_{name}")
        if p is not None and isfinite(p):
            parts.append(f"{who}: p = {float(p):.2f} (samples {float(a[f'p_{name}_from']):g}–"
                         f"{float(a[f'p_{name}_to']):g}).")
        else:
            parts.append(f"{who}: not measured ({a.get(f'p_{name}_why')}).")
    p = a.get("p_clercx")
    if p is not None and isfinite(p) and float(p) > 0:
        parts.append("Our <k²> GROWS over the Clercx window instead of falling: the energetic eddies are "
                     "dissipated faster than the inverse cascade moves energy to large scales, and what enstrophy "
                     "is left sits in the wall boundary layers and in particle-scale noise, so Ω/E rises.")
    return " ".join(parts) + " " + decaying_reduction(ens)


def decaying_spectra(ens, runs, acc=None):
    times = ", ".join(f"{t:.3g}" for t in runs[0]["spectrum_time"].values) if runs else ""
    text = (f"Kinetic energy spectra E(k)/E(0), mean of {int(ens.attrs['n_runs'])} runs, at t = {times}: the SPH "
            "Fourier transform (4.5.2) of the fluid velocities after the mean removal and radial Hann window "
            "(4.5.5) of walled boxes, summed over shells k − 1 < |k| ≤ k (so that the shells add up to the "
            "windowed energy); dashed k^−3 for reference.")
    if acc is not None:
        ka = int(acc.attrs["k_accurate"])
        text += (f" Dotted: k = {ka}, up to which the transform is within {100 * float(acc.attrs['tol']):g}% on "
                 "these particle positions (Section 4.5 test); beyond it, and wherever E(k) rises towards k = N/2, "
                 "the shells measure particle-scale velocity noise rather than the flow.")
    return text + " " + decaying_reduction(ens)


def decaying_spectrum_accuracy(acc):
    a = acc.attrs
    n, ka, ratio = int(a["n_per_side"]), int(a["k_accurate"]), float(a["k_accurate_over_n"])
    text = (f"Accuracy of the SPH Fourier transform (thesis Figs. 4.4–4.5): the test field (4.5.3) with modes "
            f"up to {int(a['kmax_field'])} sampled on the fluid particle positions of a decaying run (seed "
            f"{a.get('seed')}, t = {float(a['snapshot_time']):g}, N = {n} per side), transformed with (4.5.2) and "
            f"shell averaged (4.5.4), against the same average of the exact transform. Within "
            f"{100 * float(a['tol']):g}% up to k = {ka} = {ratio:.2f} N; the thesis finds 0.26 N (k ≈ 80 at "
            "N = 300, on a forced periodic run at t ≈ 31).")
    if ratio < 0.2:
        text += (" Ours is lower, probably because disorder at the particle scale (near the walls and in the "
                 "boundary layers the arrangement is not a smooth deformation of the lattice) leaks power from the "
                 "energetic k < 8 modes into every shell (analysis.spectra), which matters more at small N.")
    return text


def _monotone(values):
    d = np.diff(np.asarray(values, float))
    return "increasing" if np.all(d > 0) else ("decreasing" if np.all(d < 0) else "not monotonic")


def decaying_convergence(table, by):
    """Captions of Figs. 5.7 (by n) and 5.8 (by h/dp) from the convergence table (tables.decaying_convergence_table;
    energy_early = E/E(0) at t_early if the table has it)."""
    df = table.copy()
    early = "energy_early" in df and df["energy_early"].notna().any()
    if by == "n":
        sub = df.sort_values("n")
        each = "; ".join(f"n = {int(r.n)}: " + (f"{float(r.energy_early):.3g} at t = {float(r.t_early):g}, " if early
                                                 else "") + f"{float(r.final_energy_norm):.3g} at t = {float(r.t_end):g}"
                         for r in sub.itertuples())
        trend = _monotone(sub["final_energy_norm"])
        text = ("Fig. 5.7: E(t)/E(0) of one initial field (same seed) at several resolutions, h/Δp fixed. The "
                "thesis finds strong numerical dissipation at its lowest resolution, less as n grows, and no "
                f"significant change beyond 300². Ours, E/E(0): {each}. The energy left at the end is {trend} in n")
        if trend != "increasing":
            text += (": on these coarse lattices the runs are not yet in the thesis' regime. The initial field is "
                     "the same Chebyshev series sampled on each lattice and rescaled to U_rms = 1, so a finer "
                     "lattice holds more of its small-scale content, which then decays within the first time units")
        return text + "."
    each = "; ".join(f"h/Δp = {float(r.h_over_dp):g} (n = {int(r.n)}): E/E(0) = {float(r.final_energy_norm):.3g}"
                     for r in df.sort_values("h_over_dp").itertuples())
    text = ("Fig. 5.8: E(t)/E(0) of one initial field for several h/Δp, n chosen so that h = h/Δp · 2/n stays "
            f"(to rounding) fixed. The thesis (h = {L['ch5_h']}) finds h/Δp = 1.3 markedly more dissipative and "
            f"h/Δp ≥ 1.4 close to the spectral decay. Ours at the end of the runs: {each}.")
    if len(df) > 1:
        low = df.loc[df["final_energy_norm"].idxmin()]
        rest = df[df.index != low.name]["final_energy_norm"]
        text += (f" The most dissipative is h/Δp = {float(low.h_over_dp):g}, which keeps "
                 f"{float(rest.min()) / max(float(low.final_energy_norm), 1e-300):.2g} to "
                 f"{float(rest.max()) / max(float(low.final_energy_norm), 1e-300):.2g} times less energy than the others"
                 + (", as in the thesis." if np.isclose(float(low.h_over_dp), float(df["h_over_dp"].min())) else "."))
    return text


def _preset_sentence(ens):
    a = ens.attrs
    m = a.get("cfg_method", "?")
    nr = int(a["n_runs"])
    seeds = a.get("seeds")
    return (f"Column ours_{m}: the {m} preset, {nr} seed{'s' if nr != 1 else ''}"
            + (f" ({seeds})" if seeds not in (None, "") else "") + f": {preset_text(a)}")


def decaying_comparison(ens, others=()):
    """Caption of the comparison table: what each preset column is (wall treatment, kernel, anti-clumping,
    viscosity form, seeds), read from the runs' resolved config (ensemble attributes cfg_*)."""
    presets = [ens] + [o for o in others]
    text = (f"Chapter 5 at a glance: our ensembles beside the thesis' SPH runs ({L['ch5_n']}, Re = {L['ch5_re']}) "
            "and Clercx et al.'s (1999) pseudospectral ones. " + "; ".join(_preset_sentence(e) for e in presets if "cfg_method" in
                                                      e.attrs) + ". ")
    if len(presets) > 1 and all("counts_strong" in e.attrs for e in presets):
        text += ("Strong spin-up: " + ", ".join(f"{e.attrs.get('cfg_method', '?')} {int(e.attrs['counts_strong'])} "
                                                f"of {int(e.attrs['n_runs'])}" for e in presets)
                 + f" (thesis {L['ch5_strong']}, Clercx et al. {L['clercx_strong']}); E/E(0) reaches the energy "
                 "level at " +
                 ", ".join(f"{e.attrs.get('cfg_method', '?')} {_t(e.attrs.get('t_E'), e.attrs['t_end_common'])}"
                           for e in presets) + f" (thesis and Clercx {L['ch5_t_E']}). ")
    return (text + "The note column is about the first preset. 'Not reached by t = …' means the run ended before "
            "the threshold was crossed. " + decaying_reduction(ens))


# ----------------------------------------------------------------------------------------------- method presets
def _num_text(v):
    try:
        return f"{float(v):g}"
    except (TypeError, ValueError):
        return str(v)


def wall_text(wall_order):
    try:
        order = int(float(wall_order))
    except (TypeError, ValueError):
        return f"walls {wall_order}"
    return ("zeroth-order walls (wall particles carry the wall velocity, Sec. 2.6)" if order == 0 else
            "first-order walls (Morris et al. 1997 extrapolation, β = min(β_max, 1 + d_wall/d_fluid))")


def anticlump_text(eps, form=None, tension=None, n=None):
    eps = float(eps or 0.0)
    tension = float(tension or 0.0) if form == "monaghan" else 0.0
    if eps <= 0 and tension <= 0:
        return "no anti-clumping"
    text = f"anti-clumping ε = {eps:g}" + (f", n = {_num_text(n)}" if n is not None else "")
    if form == "monaghan":
        return text + f", Monaghan (2000) tension form (R = {tension:g}|P|/ρ² for P < 0)"
    return text + " ((2.10.2) as printed)"


def preset_text(a, prefix="cfg_"):
    """The method settings of one preset in words, from a mapping with keys <prefix><key> (summary / ensemble
    attrs: cfg_method, cfg_wall_order, ...) or plain keys (prefix '')."""
    g = (lambda k, d=None: a.get(f"{prefix}{k}", d))
    visc = str(g("viscosity", "?"))
    extra = []
    if g("viscosity_calibration"):
        extra.append(f"{g('viscosity_calibration')} calibration of ν")
    if visc == "monaghan_signal" and g("signal_velocity"):
        extra.append("v_sig = 2(c + |w|)" if g("signal_velocity") == "thesis" else "linear v_sig = c_a + c_b")
    parts = [wall_text(g("wall_order")), f"kernel {g('kernel', '?')}",
             anticlump_text(g("anticlump"), g("anticlump_form"), g("anticlump_tension"), g("anticlump_n")),
             f"viscosity {visc}" + (f" ({', '.join(extra)})" if extra else "")]
    shift = g("shifting")
    if shift is not None and float(shift) > 0:
        parts.append(f"shifting A = {float(shift):g}")
    return "; ".join(parts)


def _variant_settings(errors, variant):
    sub = errors[errors["variant"].astype(str) == str(variant)]
    if sub.empty:
        return {}
    # the Taylor-Green row carries the shifting of the periodic scene; walls come from a walled scene
    rows = sub.to_dict("records")
    out = dict(rows[0])
    walled = [r for r in rows if r.get("scene") != "taylor_green"]
    if walled:
        out["wall_order"] = walled[0].get("wall_order")
    return out


def validation_presets(table, errors, reference):
    """Caption of the side-by-side table (tables.validation_presets_table)."""
    from .tables import preset_columns

    cols = preset_columns(errors, reference)
    desc = []
    for name, method in cols:
        s = _variant_settings(errors, name)
        desc.append(f"{name} = {method} preset ({s.get('kernel')}, {s.get('viscosity')}, "
                    f"{wall_text(s.get('wall_order')) if s.get('wall_order') is not None else 'periodic'}, "
                    f"{anticlump_text(s.get('anticlump'), s.get('anticlump_form'))})")
    parts = ["The thesis' method and ours side by side: the validation error of every run (metric per scene as "
             "in the figures: Taylor–Green |k/k_exact − 1|, channel profiles' largest RMS deviation over the peak "
             "speed, cavity RMS deviation from Ghia et al. over the lid speed), one column per variant: "
             + "; ".join(desc) + ". The thesis states this formulation but does not benchmark it on these flows; "
             "the references are the exact Taylor–Green decay, the start-up series of Morris, Fox & Zhu (1997) and "
             "the centrelines of Ghia, Ghia & Shin (1982)."]
    thesis_cols = [(n, m) for n, m in cols if m == "thesis"]
    ref_col = [(n, m) for n, m in cols if n == str(reference)]
    if thesis_cols and ref_col:
        from .tables import preset_label

        rl = preset_label(*ref_col[0])
        found = []
        for scene, sub in table.groupby("scene", sort=False):
            sub = sub.sort_values("resolution")
            for tn, tm in thesis_cols:
                tl = preset_label(tn, tm)
                ok = sub[[rl, tl]].apply(pd.to_numeric, errors="coerce").dropna()
                if ok.empty:
                    continue
                last = ok.iloc[-1]
                n = int(sub.loc[ok.index[-1], "resolution"])
                found.append(f"{scene_title(scene)} at {RES_KEY.get(scene, 'n')} = {n}: {tn} {pct(last[tl])} "
                             f"against {reference} {pct(last[rl])}")
        if found:
            parts.append("At the finest common resolution: " + "; ".join(found) + ".")
    return " ".join(parts)


def tg_budget(table):
    """Caption of the Taylor-Green error budget (tables.tg_budget_table, values in percent)."""
    parts = ["Taylor–Green error budget, in % of the exact decay rate 16π²ν (signed: + decays too fast). total: "
             "the run's fitted decay-rate error; operator: the instantaneous viscous decay rate −2Σm v·a_visc/Σm v² "
             "of the run's own initial particles (t = 0) against 16π²ν, split into its linear part (the same with "
             "the linear signal velocity c_a + c_b) and the |w| part (the 2|w| of (2.5.18)); lattice floor: the "
             "analytic linear part on a perfect square lattice (lattice sum of the form's shear moment at 45°, "
             "Taylor–Green's orientation, over the continuum; divided by the orientation average when ν was "
             "calibrated on the lattice); remainder = total − operator (time stepping, the disorder that develops, "
             "shifting). The thesis maps the viscosity parameter to ν by the continuum integral, which predicts "
             "no operator error at all."]
    if table is None or table.empty:
        return " ".join(parts)
    for variant, sub in table.groupby("variant", sort=False):
        sub = sub.sort_values("nx")
        last = sub.iloc[-1]
        s = (f"{variant} ({last.get('method')}, {last.get('viscosity')}): at nx = {int(last.nx)} total "
             f"{float(last.total_error_pct):+.2f}%, operator {float(last.operator_error_pct):+.2f}% (linear "
             f"{float(last.linear_part_pct):+.2f}% beside a lattice floor of {float(last.lattice_floor_pct):+.2f}%, "
             f"|w| {float(last.w_part_pct):+.2f}%), remainder {float(last.remainder_pct):+.2f}%")
        w = sub[np.abs(sub["w_part_pct"]) > 1e-9]
        if len(w) > 1:
            prod = (w["w_part_pct"] * w["nx"]).to_numpy(float)
            s += (f"; |w|·nx = {prod.min():.3g}–{prod.max():.3g}%" +
                  (", so the |w| part falls as 1/nx" if prod.max() <= 1.3 * prod.min() else
                   ", not a clean 1/nx"))
        tot = sub["total_error_pct"].abs().to_numpy(float)
        if len(tot) > 1:
            s += ("; |total| falls with nx" if np.all(np.diff(tot) < 0) else "; |total| does not fall monotonically")
        parts.append(s + ".")
    return " ".join(parts)


# thresholds of the anti-clumping verdict (fractions of fluid particles with a neighbour closer than the close
# distance): a method choice stated in the caption, not a result
PREVENTS_BELOW = 0.01
REDUCES_BY = 0.75
VERDICT_PHRASE = {"prevents": "prevents clumping", "reduces": "reduces clumping", "worsens": "increases clumping",
                  "leaves unchanged": "leaves clumping unchanged"}


def anticlump_verdicts(summary):
    """{case: verdict} against the reference case: 'prevents' (below PREVENTS_BELOW), 'reduces' (at most
    REDUCES_BY of the reference), 'worsens' (above 1/REDUCES_BY of it) or 'leaves unchanged'."""
    ref_name = str(summary["reference_case"].iloc[0])
    ref = summary[summary["case"].astype(str) == ref_name]
    f0 = float(ref["close_fraction"].iloc[0]) if len(ref) else math.nan
    out = {}
    for r in summary.itertuples():
        if str(r.case) == ref_name:
            continue
        f = float(r.close_fraction)
        if f < PREVENTS_BELOW and (not isfinite(f0) or f0 >= PREVENTS_BELOW):
            out[str(r.case)] = "prevents"
        elif isfinite(f0) and f <= REDUCES_BY * f0:
            out[str(r.case)] = "reduces"
        elif isfinite(f0) and f > f0 / REDUCES_BY:
            out[str(r.case)] = "worsens"
        else:
            out[str(r.case)] = "leaves unchanged"
    return out


def anticlump(summary):
    """Caption of the anti-clumping figure and table: settings, what the thesis found, ours, and which form
    prevents clumping (from the data)."""
    s = summary.iloc[0]
    close = float(s.get("close_distance_dp", 0.5))
    ref_name = str(s["reference_case"])
    parts = [f"Anti-clumping (Sec. 2.10) on a Taylor–Green vortex, nx = {int(s.nx)}, to t = {_num_text(s.t_end)}: "
             f"kernel {s.kernel}, h/Δp = {_num_text(s.h_over_dp)}, viscosity {s.viscosity}, method {s.method} "
             f"(no shifting: shifting = {_num_text(s.shifting)}), ρ0 = {_num_text(s.rho0_ratio)} ρ (no background "
             "pressure, so half the domain is under tension). The thesis adds (2.10.2) to every cubic-spline run "
             "(Sec. 2.10) and reports (Sec. 7.2) that it lowers R_ρ over 0 < q < 0.25 but leaves the clumping peak "
             "at q ≈ 1 in place; as printed the term strengthens the attraction where P < 0, which Monaghan (2000) "
             "avoids with R = 0.2|P|/ρ² under tension. Clumped = nearest neighbour closer than "
             f"{close:g} Δp (final snapshot); R_close = R_ρ of (7.1.1) over r < {close:g} Δp (0 on a lattice, 1 "
             "for uncorrelated positions)."]
    found = "; ".join(f"{r.case} ({anticlump_text(r.anticlump, r.anticlump_form, r.anticlump_tension)}): "
                      f"{pct(r.close_fraction)} clumped, R_close = {float(r.R_close):.2f}, closest pair "
                      f"{float(r.min_nn_dp):.2f} Δp, decay-rate error {float(r.decay_rate_error):+.1%}"
                      for r in summary.itertuples())
    parts.append(f"Ours: {found}.")
    verdicts = anticlump_verdicts(summary)
    prevents = [c for c, v in verdicts.items() if v == "prevents"]
    if prevents:
        verdict = (f"{' and '.join(prevents)} prevent{'s' if len(prevents) == 1 else ''} clumping (fewer than "
                   f"{pct(PREVENTS_BELOW)} of the particles clumped)")
    else:
        verdict = f"no form prevents clumping here (none brings it below {pct(PREVENTS_BELOW)} of the particles)"
    others = [f"{c} {VERDICT_PHRASE[v]}" for c, v in verdicts.items() if v != "prevents"]
    text = f"Verdict, against {ref_name}: {verdict}"
    if others:
        text += "; " + ", ".join(others) + f" (reduces = at most {REDUCES_BY:g} of the {ref_name} fraction)"
    parts.append(text + ".")
    return " ".join(parts)


def anticlump_table(summary):
    """Short caption of the anti-clumping table (the figure caption has the settings and the thesis' findings)."""
    verdicts = anticlump_verdicts(summary)
    prevents = [c for c, v in verdicts.items() if v == "prevents"]
    ref = str(summary["reference_case"].iloc[0])
    return ("The anti-clumping cases of the figure above: settings, clumped fraction (nearest neighbour closer than "
            f"{float(summary['close_distance_dp'].iloc[0]):g} Δp), R_close, nearest-neighbour distances in Δp, the "
            "Taylor–Green decay-rate error (signed) and the energy-ledger residual. The thesis finds that (2.10.2) "
            "lowers R_ρ at q < 0.25 without removing the clumping peak; here, against " + ref + ": "
            + ", ".join(f"{c} {VERDICT_PHRASE[v]}" for c, v in verdicts.items())
            + (f" ({' and '.join(prevents)} prevent{'s' if len(prevents) == 1 else ''} it)." if prevents
               else " (no form prevents it)."))


def energy_ledger(table, tolerance):
    """Caption of the energy ledger table (tables.energy_ledger_table)."""
    tol = float(tolerance)
    parts = ["Energy ledger of every run (thesis Sec. 2.9: kinetic + elastic energy plus the viscous dissipation "
             "(2.9.8) less the external work (2.9.9) is conserved up to the time discretisation; here the work of "
             "moving walls and lids, anti-clumping, shifting and density re-initialisation is booked too). "
             "residual_rel = max |E_total(t) − E_total(0)| / max KE; the booked terms are their cumulative values "
             "at t_end over max KE."]
    if table is None or table.empty:
        return " ".join(parts)
    res = pd.to_numeric(table["residual_rel"], errors="coerce")
    stop = stopped_mask(table)
    bad = table[~(res <= tol) & ~stop]
    res = res.where(~stop)
    worst = table.loc[res.idxmax()] if res.notna().any() else None
    parts.append(f"{len(table) - len(bad) - int(stop.sum())} of {len(table)} runs stay below {tol:g}")
    if worst is not None:
        parts[-1] += (f"; the largest residual is {float(worst.residual_rel):.2e} ({worst.study} {worst.scene} "
                      f"{worst.variant}, resolution {worst.resolution})")
    if len(bad):
        parts[-1] += (". ABOVE the tolerance: " + ", ".join(f"{r.study} {r.scene} {r.variant} {r.resolution}"
                                                          for r in bad.itertuples()))
    if stop.any():
        parts[-1] += ("; STOPPED by a guard (not counted as below): "
                      + "; ".join(f"{r['study'] if 'study' in r else ''} {r['scene']} {r['variant']} "
                                  f"{r['resolution']} {run_status(r)}" for _, r in table[stop].iterrows()))
    parts[-1] += "."
    return " ".join(parts)
