"""Chapter 2 captions: the validation scenes (Taylor–Green, Couette, Poiseuille, lid-driven cavity) and their
targets, the method checks (reversibility, conservation), the stability cases, the preset comparison, the
Taylor–Green error budget, anti-clumping and the energy ledger."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from analysis.targets import RESOLUTION_KEY, check_target, meets

from ..style import scene_title
from ..format import format_value as fv
from ..format import is_met, preset_columns, preset_label, run_status, stopped_mask
from .common import _num_text, _verdict, anticlump_text, isfinite, pct, wall_text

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


def _finest(df):
    return df.sort_values("resolution").iloc[-1]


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
                   f"{fv(d0)} dp from the start), and the larger distances of the longer trips are consistent with that "
                   f"round-off being amplified by the chaotic particle dynamics rather than with a time-asymmetric "
                   f"step")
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


def energy_ledger(table, tolerance, non_physical_bound=0.01):
    """Caption of the energy ledger table (tables.energy_ledger_table)."""
    tol = float(tolerance)
    parts = ["Energy ledger of every run (thesis Sec. 2.9: kinetic + elastic energy plus the viscous dissipation "
             "(2.9.8) less the external work (2.9.9) is conserved up to the time discretisation; here the work of "
             "moving walls and lids, anti-clumping, shifting and density re-initialisation is booked too). "
             "residual_rel = max |E_total(t) − E_total(0)| / max KE (forced runs: / the larger of max KE and the "
             "forcing input E_F, the energy that passed through them: the thesis' 'under 0.1 % of the energy input "
             "from the forcing term'; runs driven by moving walls, lids and cams likewise by the walls' work); the "
             "booked terms are their cumulative values at t_end over the same scale. What the residual tests: every "
             "work term is booked from the same accelerations that move the particles, so it closes by construction "
             "for each of them (a viscous force 3 times too strong still closes it) and measures only the time "
             "discretisation of the pressure–continuity pair; the viscous term is checked apart, against the "
             "dissipation measured from the velocity field, ν Σ m ω² (enstrophy_dissipation). The shifting and "
             "smoothing columns are non-physical sources (+) and sinks (−)."]
    if table is None or table.empty:
        return " ".join(parts)
    res = pd.to_numeric(table["residual_rel"], errors="coerce")
    stop = stopped_mask(table)
    bad = table[~res.map(lambda v: meets(v, tol)) & ~stop]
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
    parts.append(_non_physical_sentence(table, float(non_physical_bound)))
    return " ".join(p for p in parts if p)


def _non_physical_sentence(table, bound):
    """The non-physical work (max_t |shifting| + max_t |smoothing| over the run's scale) against the bound: how many
    runs stay below it, which do not, and, where the same-field study ran one option on both of its fields at one
    n, the two values side by side (the quiet field is resolved at every n; the thesis field's 65 modes are not
    below n ~ 130)."""
    if "non_physical_rel" not in table.columns:
        return ""
    val = pd.to_numeric(table["non_physical_rel"], errors="coerce").abs()
    ours = table["method"].astype(str) == "sphmix" if "method" in table.columns else val.notna()
    have = val.notna() & ours
    if not have.any():
        return ""
    above = table[have & (val > bound)]
    out = (f"Non-physical work (column non-physical: max_t |shifting| + max_t |smoothing|, over the same scale; "
           f"no term of the thesis' equations does it; bounded for the sphmix method, while the thesis method's "
           f"density re-initialisation is a study of its own, Sec. 6.3.4): {int(have.sum()) - len(above)} of "
           f"{int(have.sum())} sphmix runs stay at or below {pct(bound)}")
    if len(above):
        out += "; ABOVE it: " + ", ".join(f"{r.study} {r.variant} {r.resolution} "
                                         f"({pct(abs(float(r.non_physical_rel)))})" for r in above.itertuples())
    out += "."
    pairs = []
    same = table[table["study"].astype(str) == "same_field"] if "study" in table.columns else table.iloc[0:0]
    names = {str(v): float(x) for v, x in zip(same["variant"], pd.to_numeric(same["non_physical_rel"],
                                                                                errors="coerce").abs())}
    for name, quiet in names.items():
        if name.startswith("quiet_") and name[len("quiet_"):] in names and np.isfinite(quiet):
            base = name[len("quiet_"):]
            pairs.append(f"{base}: {pct(names[base])} from the thesis field, {pct(quiet)} from the quiet one")
    if pairs:
        out += (" Same option and n, the two same-field initial fields: " + "; ".join(pairs) + " (the shift erases "
                "the particle disorder a flow makes at scales the lattice cannot resolve, so its work grows with "
                "the energy the field puts there).")
    return out

