"""Chapter 3 captions (the twin-cam mixer): the thesis' statements (analysis.literature) beside our numbers,
computed from the run summaries (analysis.twin_cam.mixer_summary). ``runs``: list of (run dict, summary)."""
from __future__ import annotations

import numpy as np

from analysis import twin_cam as tw
from analysis.literature import LITERATURE as L
from solver.scenes import twin_cam as geometry

NOT_AVAILABLE = ("The thesis shows the experiment of Avalosse & Crochet (1997) and the FEM results of Avalosse & "
                 "Crochet and Bertrand et al. (2003) beside its SPH panels; those images are not available here, "
                 "so our SPH panels are drawn with what the thesis says of the comparison.")


def _f(v, fmt=".3g"):
    return format(float(v), fmt) if v is not None and np.isfinite(float(v)) else "–"


def _p(summary):
    return tw.run_params_from_summary(summary)


def by_role(runs):
    out = {}
    for r, s in runs:
        out.setdefault(r["role"], []).append((r, s))
    return out


def setting(r, s):
    """One run's setting in words."""
    p, a = _p(s), s.attrs
    return (f"{r['label']} ({r['name']}: {a['n_fluid']} fluid particles, Δp = {a['dp']:g} mm, {p['method']} method, "
            f"{p['boundary']} walls, {p['kernel']} h/Δp = {p['h_over_dp']:g} {p['smoothing_length']} h, "
            f"μ = {p['mu']:g} Pa s, c0 = {a['sound_speed']:.3g} mm/s = {p['sound_speed']:g} tip speeds, "
            f"{p['rotation']}-rotating at {p['rpm']:g} rpm, to t = {a['t_end']:g} s)")


def reduction(runs):
    """What this profile runs against the thesis."""
    m = by_role(runs)
    main_r, main = m["main"][0]
    txt = (f"The thesis runs 160 particles across ({L['ch3_particles']} particles) to 5000 s (about 41 revolutions), "
           f"and 240 and 400 across to 160 s. This profile: " +
           "; ".join(f"{r['name']} {r['n']} across to {r['t_end']:g} s" for r, _ in runs) + ". ")
    if main.attrs["t_end"] < 5000:
        txt += (f"The main run stops at {main.attrs['t_end']:g} s, so Fig. 3.12's curves end there" +
                (" (the long run, coarser, continues them)" if "long" in m else "") + ". ")
    p = _p(main)
    txt += (f"Inferred, not stated by the thesis: the geometry (Fig. 3.3 below), the sound speed "
            f"({p['sound_speed']:g} tip speeds; 10 compresses the fluid by ~10 % in the tip gaps and stops the run), "
            f"the cams' start ({p['spin_up']:g} s sin² spin-up), the blob and rectangle, and the inner region's "
            f"radius. The thesis' method: {'boundary-force particles' if p['boundary'] == 'force' else p['boundary']}"
            f", {p['kernel']} with h/Δp = {p['h_over_dp']:g}, {p['smoothing_length']} h, Monaghan's signal "
            "viscosity and anti-clumping (Sec. 3.3).")
    return txt


def geometry_caption(runs):
    main = by_role(runs)["main"][0][1]
    p = _p(main)
    W, R, rc = p["width"], p["barrel_radius"], p["cam_radius"]
    cu = geometry.cusps(W, R)
    counts = {r["n"]: s.attrs["n_fluid"] for r, s in runs}
    thesis = {160: L["ch3_particles"], 240: L["ch3_particles_240"], 400: L["ch3_particles_400"]}
    have = "; ".join(f"{n} across: {counts[n]} (thesis {thesis[n]})" for n in sorted(counts) if n in thesis)
    have = f" ({have})" if have else ""
    return (f"Fig. 3.3, the twin-cam geometry. The thesis' drawing has no dimensions; ours are inferred: width W = "
            f"{W:g} mm (L = W/150 = 0.8125 mm and W/8 = 15 mm of Sec. 3.6.3), barrel radius R = {R:g} mm so that the "
            f"upper cusp is at ({cu[0, 0]:g}, {cu[0, 1]:.2f}) mm (Sec. 3.6.2's 'top corner of the outside chamber' "
            f"(60, 55)); centres {W - 2 * R:.2f} mm apart; equilateral cams of circumradius {rc:g} mm (tip gap "
            f"{R - rc:.2f} mm), chosen so that the fluid particle counts come near the thesis'{have}. The cams' "
            f"initial orientation is not given (a tip at {p['cam_angle']:g}°).")


def reference_sentence(s, reference, times, colour="blob"):
    """Our Stokes reference's panels beside the SPH ones: their settings, the share in the left barrel and the
    dyed patches' mismatch (mm) at each time both have."""
    if reference is None:
        return (" Our own Stokes reference (mixer.reference) is off in this profile, so only SPH is drawn.")
    a = reference.attrs
    W = tw.run_params_from_summary(reference)["width"]
    parts = []
    for t in times:
        sph, ref = tw.panel_positions(s, t, colour), tw.panel_positions(reference, t, colour)
        if sph is None or ref is None or ref[0].size == 0:
            continue
        parts.append(f"t = {t:g} s: {100 * float(np.mean(ref[0] < 0.5 * W)):.0f} % left, mismatch "
                     f"{tw.blob_mismatch(*sph, *ref):.2g} mm")
    return (f" The bottom row is our own reference in their place: the same particles carried from t = 0 by the "
            f"quasi-static Stokes flow of the experiment (Taylor–Hood FEM, element size {float(a['reference_h']):g} "
            f"mm, {int(a['reference_n_angles'])} solves per period, the spin-up included; analysis.stokes): "
            + ("; ".join(parts) or "no common time") + " (mismatch: mean distance of each dyed particle to the "
            "nearest of the other set; two samplings of one shape give about half a spacing).")


def blob_caption(runs, colour="blob", reference=None):
    m = by_role(runs)
    r, s = m["main"][0]
    times = [float(t) for t in np.atleast_1d(s.attrs["figure_times"])]
    fr = {t: tw.split_fraction(s, t, colour) for t in times}
    n = int((s[f"colour_{colour}"].values == 1).sum())
    shape = ("round blob" if colour == "blob" else "rectangle")
    split = "; ".join(f"t = {t:g} s: {100 * fr[t]:.0f} %" for t in times if np.isfinite(fr[t]))
    fig = "Fig. 3.4" if colour == "blob" else "Fig. 3.5"
    thesis = (f"Thesis: {L['ch3_blob_split']}, and {L['ch3_hook']}." if colour == "blob" else
              "Thesis: the FEM runs start from a rectangle approximating the experiment's blob; SPH and Avalosse & "
              "Crochet underestimate the leading edges of the two separated segments, Bertrand et al. overestimate "
              "them.")
    return (f"{fig}, the dyed {shape} ({n} particles; its shape and place are not given: ours is chosen between the "
            f"cams) at the figure times, {setting(r, s)}. {NOT_AVAILABLE} {thesis} Ours: the share of the dyed "
            f"particles in the left barrel, {split} — a value away from 0 and 100 % is the split into two segments."
            + reference_sentence(s, reference, times, colour))


def mismatches(ref, s, times, colour="blob"):
    """{t: blob mismatch (mm) of s against ref} at the times both have."""
    out = {}
    for t in times:
        a, b = tw.panel_positions(ref, t, colour), tw.panel_positions(s, t, colour)
        if a is not None and b is not None:
            out[t] = tw.blob_mismatch(*a, *b)
    return out


def mismatch_sentence(rows, times, colour="blob"):
    """Blob mismatch (mm) of each row against the first row at each time, and its growth over its t = 0 value
    (the sampling of the shape alone)."""
    ref_label, ref = rows[0]
    parts = []
    for label, s in rows[1:]:
        mm = mismatches(ref, s, times, colour)
        vals = ", ".join(f"t = {t:g} s: {v:.2f} mm" for t, v in mm.items())
        base = mm.get(0.0)
        growth = (", i.e. " + ", ".join(f"{v / base:.1f}× the t = 0 value at {t:g} s" for t, v in mm.items() if t > 0)
                  if base and base > 0 else "")
        parts.append(f"{label} against {ref_label}: {vals}{growth}")
    return "; ".join(parts)


def resolution_caption(runs):
    m = by_role(runs)
    rows = sorted([m["main"][0]] + m.get("resolution", []), key=lambda rs: rs[0]["n"])
    times = [float(t) for t in np.atleast_1d(m["main"][0][1].attrs["figure_times"])]
    finest = rows[-1]
    ordered = [(finest[0]["label"], finest[1])] + [(r["label"], s) for r, s in rows[:-1]]
    dps = ", ".join(f"{r['label']}: Δp {s.attrs['dp']:g} mm" for r, s in rows)
    return (f"Fig. 3.6, the blob at {', '.join(r['label'] for r, _ in rows)} ({dps}). Thesis: "
            f"{L['ch3_resolution']}. Ours, the blob mismatch (mean distance from each dyed particle to the nearest "
            f"dyed particle of the other run; two samplings of one shape give about half a spacing): "
            f"{mismatch_sentence(ordered, times)}, against the coarser spacing {max(s.attrs['dp'] for _, s in rows):g} "
            f"mm. The thesis' finding would be a mismatch near its t = 0 value up to 120 s that grows after it.")


def viscosity_caption(runs):
    m = by_role(runs)
    rows = list(m["viscosity"])
    if len(rows) == 1 and rows[0][0]["n"] == m["main"][0][0]["n"]:
        rows = [m["main"][0]] + rows
    times = [float(t) for t in np.atleast_1d(rows[0][1].attrs["figure_times"])]
    mus = ", ".join(f"{r['label']}: μ = {_p(s)['mu']:g} Pa s, c0 = {s.attrs['sound_speed']:.3g} mm/s, "
                    f"{s.attrs['n_steps']} steps" for r, s in rows)
    return (f"The viscosity check of Sec. 3.5.1 ({mus}; {rows[0][1].attrs['n_fluid']} particles). Thesis: "
            f"{L['ch3_mu_check'].quote}. The experiment's {L['ch3_mu_experiment']} would need "
            f"{L['ch3_steps_per_rev']} (the solver refuses it as stiff). Ours, the blob mismatch: "
            f"{mismatch_sentence([(r['label'], s) for r, s in rows], times)}, against the spacing "
            f"{rows[0][1].attrs['dp']:g} mm.")


def compare_caption(runs):
    m = by_role(runs)
    main_r, main = m["main"][0]
    rows = [(main_r["label"] + " (thesis method)", main)] + [(r["label"], s) for r, s in m["compare"]]
    times = [float(t) for t in np.atleast_1d(main.attrs["figure_times"])]
    diffs = []
    for r, s in m["compare"]:
        p0, p1 = _p(main), _p(s)
        diffs.append(", ".join(f"{k} {p0[k]} → {p1[k]}" for k in ("boundary", "kernel", "h_over_dp", "anticlump",
                                                                   "smoothing_length", "viscosity_calibration",
                                                                   "signal_velocity") if p0[k] != p1[k]))
    return (f"Our method beside the thesis' (deviations from the thesis' method: {'; '.join(diffs) or 'none'}). "
            f"The blob mismatch: {mismatch_sentence(rows, times)}, against the spacing {main.attrs['dp']:g} mm.")


def ftle_caption(runs):
    r, s = by_role(runs)["main"][0]
    T = s.attrs["ftle_horizon"]
    parts = []
    for t0, d in ((0.0, 1), (T, -1)):
        from reports.mixer_figures import ftle_case
        k = ftle_case(s, t0, d)
        if k is None:
            continue
        f = s["ftle"].values[k]
        x, _ = tw.ridge_points(s, t0, d)
        parts.append(f"{'forward' if d > 0 else 'backward'} (t0 = {t0:g} s): median σ = {np.nanmedian(f):.3g} 1/s, "
                     f"99th percentile {np.nanquantile(f, 0.99):.3g} 1/s, {np.isnan(f).mean() * 100:.1f} % of the "
                     f"particles without enough neighbours, ridge extracted along {x.size} grid points")
    return (f"Fig. 3.7, FTLE from the particles (3.4.5, 3.4.9: the least-squares map of the neighbours within "
            f"{s.attrs['ftle_radius']:.3g} mm, σ = ln s_max / |T|) over T = ±{T:g} s, {setting(r, s)}. Thesis: "
            f"{L['ch3_ftle_ridges']}. Backward FTLE uses the snapshots at t0 − T and t0 (no reverse run). Ours: "
            + "; ".join(parts) + "." + ftle_growth_sentence(s))


def ftle_growth_sentence(s):
    """Beyond the thesis: how the forward FTLE's log-stretch grows with the horizon (the bottom panels)."""
    if "ftle_hist" not in s:
        return ""
    hs, med = s["growth_horizon"].values, s["ftle_stretch_median"].values
    q90 = s["ftle_stretch_q90"].values
    each = ", ".join(f"{m:.2g} at T = {T:g} s" for T, m in zip(hs, med))
    grow = ""
    if len(hs) > 1 and med[0] > 0:
        fold, t_fold = med[-1] / med[0], hs[-1] / hs[0]
        late = (med[-1] - med[-2]) / (hs[-1] - hs[-2])
        grow = (f"; from T = {hs[0]:g} to {hs[-1]:g} s the median grows {fold:.2g}-fold against {t_fold:.2g}-fold in T"
                + (f", about the same: stretching at a steady rate, a Lyapunov exponent of about "
                   f"{med[-1] / hs[-1]:.2g} 1/s" if fold >= 0.8 * t_fold else
                   f", more slowly: part of the fluid stretches less than linearly (regular regions) or the "
                   f"neighbourhood fit saturates once a neighbourhood is stretched across the mixer; the last "
                   f"interval's rate is {late:.2g} 1/s")
                + f"; the 90th percentile {q90[0]:.2g} → {q90[-1]:.2g}")
    return (" Beyond the thesis (which shows the fields only), the bottom panels: the forward FTLE's histograms from "
            f"t0 = 0 at each horizon, and its log-stretch σT = ln s_max against T: median {each}" + grow + ".")


def hyperbolic_sentence(s, reference):
    """Where the Stokes reference's period map has its hyperbolic point at each manifold time, and how far the
    SPH crossing nearest to it lies."""
    if reference is None or "periodic_t0" not in reference:
        return ""
    t0 = reference["periodic_t0"].values
    hyp = reference["periodic_kind"].values == "hyperbolic"
    if not hyp.any():
        return (f" The Stokes reference's period map ({reference.attrs['period']:g} s) has no hyperbolic point in the "
                f"fluid at this profile's reference resolution.")
    parts = []
    for k in np.flatnonzero(hyp):
        pt = (float(reference["periodic_x"].values[k]), float(reference["periodic_y"].values[k]))
        d = tw.nearest_crossing(s, float(t0[k]), pt)
        dp_ = tw.nearest_crossing(s, float(t0[k]), pt, persistent=True)
        parts.append(f"t0 = {t0[k]:g} s: ({pt[0]:.1f}, {pt[1]:.1f}) mm, multiplier "
                     f"{float(reference['periodic_lambda'].values[k]):.1f}, the nearest SPH crossing "
                     + (f"{d:.2g} mm from it" if np.isfinite(d) else "none")
                     + (f" (the nearest persistent one {dp_:.2g} mm)" if s.attrs.get("persistence_variants") else ""))
    lam = reference["periodic_lambda"].values[hyp]
    spread = (f" The multipliers (the period map's stretching eigenvalue, the same at every phase for one periodic "
              f"orbit) spread by {100 * (lam.max() - lam.min()) / lam.mean():.1f} %: the reference's own time "
              f"resolution." if lam.size > 1 else "")
    return (f" The hyperbolic point, located as the periodic point of the Stokes reference's stroboscopic map over "
            f"one flow period ({reference.attrs['period']:g} s; Newton's method from the smallest |P(x) − x|, "
            f"gold star): " + "; ".join(parts) + "." + spread)


def manifold_caption(runs, reference=None):
    r, s = by_role(runs)["main"][0]
    p = _p(s)
    centre = (0.5 * p["width"], p["barrel_radius"])
    times = sorted({float(t) for t in s["crossing_t0"].values}) if s["crossing_t0"].size else []
    persistent = tw.crossing_persistent(s)
    checked = bool(s.attrs.get("persistence_variants"))

    def at(t):
        sel = np.abs(s["crossing_t0"].values - t) < 1e-3 * max(t, 1)
        text = f"t = {t:g} s: {int(sel.sum())} crossings"
        if checked:
            d = tw.nearest_crossing(s, t, centre, persistent=True)
            text += (f", {int((sel & persistent).sum())} of them persistent, the nearest persistent one "
                     + (f"{d:.2g} mm" if np.isfinite(d) else "none") + " from the centre")
        else:
            text += f", the nearest {tw.nearest_crossing(s, t, centre):.2g} mm from the centre"
        return text + f" ({centre[0]:g}, {centre[1]:g})"

    parts = [at(t) for t in times]
    persistence = (f" A crossing counts as persistent when the ridges cross within "
                   f"{s.attrs['persistence_tolerance']:.2g} mm of it under every other ridge setting too "
                   f"({s.attrs['persistence_variants']}, one at a time): the count of all crossings depends on "
                   f"those settings, the persistent ones' positions do not." if checked else "")
    return (f"Fig. 3.8, beyond the thesis: the ridges extracted automatically (height-and-Hessian criterion on the "
            f"FTLE interpolated to a grid of {s.attrs['ridge_grid']:g} Δp and smoothed over "
            f"{s.attrs['ridge_smooth']:g} Δp, heights above the field's {s.attrs['ridge_quantile']:g} quantile; the thesis extracted them by eye and names automatic "
            f"extraction as future work, Sec. 8.1.1): stable manifolds (forward-FTLE ridges, blue), unstable "
            f"(backward, red) and their crossings (black). Thesis: {L['ch3_homoclinic']}. Ours: "
            + ("; ".join(parts) if parts else "no crossings found") + "." + persistence
            + hyperbolic_sentence(s, reference))


def poincare_caption(reference):
    """The Poincare section: what it is, how many seeds are chaotic, and where the regular islands lie against the
    inner region the mixing measure uses (a key)."""
    if reference is None or "poincare_x" not in reference:
        return ""
    from analysis.mixer_reference import CHAOS_GROWTH

    chaotic = reference["poincare_chaotic"].values.astype(bool)
    x0, y0 = reference["poincare_x"].values[0], reference["poincare_y"].values[0]
    n, m = chaotic.size, int((~chaotic).sum())
    where = ""
    if m:
        where = (f"; the regular seeds start between x = {x0[~chaotic].min():.0f} and {x0[~chaotic].max():.0f} mm, "
                 f"y = {y0[~chaotic].min():.0f} and {y0[~chaotic].max():.0f} mm")
    return (f"Beyond the thesis: the Poincaré section of our Stokes reference flow, its period map "
            f"({reference.attrs['period']:g} s) iterated {reference['poincare_x'].shape[0] - 1} times from "
            f"t = {float(reference.attrs['poincare_t0']):g} s for seeds on a {reference.attrs['poincare_spacing']:g} mm "
            f"lattice in the fluid, each with a twin 1e-6 mm away; a seed whose twin parts by more than "
            f"{CHAOS_GROWTH:.0e} times is chaotic (grey), the others are regular (coloured: the islands, which do not "
            f"mix). {n - m} of {n} seeds are chaotic, so the islands take about {100 * m / max(n, 1):.0f} % of the "
            f"fluid area{where}. The periodic points are the period map's fixed points (Fig. 3.8's hyperbolic one: "
            f"a cross). The thesis has no Poincaré section; it reads the mixing from the FTLE (Fig. 3.7) and M.")


def counter_caption(runs):
    r, s = by_role(runs)["counter"][0]
    tc = s.attrs["counter_time"]
    p = _p(s)
    mid = 0.5 * p["width"]
    frac0, _ = tw.side_changes(s, tc)
    frac, y = tw.side_changes(s, tc, band=3.0)
    T = s.attrs["ftle_horizon"]
    top, bottom = geometry.cusps(p["width"], p["barrel_radius"])
    cover = [tw.ridge_cover_near(s, t0, d, mid, 3.0, bottom[1], top[1]) for t0, d in ((0.0, 1), (T, -1))]
    return (f"Fig. 3.9, counter-rotating cams, {setting(r, s)}. Thesis: {L['ch3_counter_interface']}; "
            f"{L['ch3_counter_manifold']}. Ours: by t = {tc:g} s {100 * frac:.1f} % of the particles lie more than "
            f"3 mm beyond x = {mid:g} mm on the other side ({100 * frac0:.1f} % on the other side at all), mean height "
            f"of those {_f(y)} mm (the top cusp is at {top[1]:.1f} mm); a forward-FTLE ridge within 3 mm of "
            f"x = {mid:g} mm runs along {_f(100 * cover[0], '.0f')} % and a backward one along "
            f"{_f(100 * cover[1], '.0f')} % of the opening between the cusps (y = {bottom[1]:.1f}-{top[1]:.1f} mm). "
            + _mirror_note(p))


def _mirror_note(p):
    """Why the counter-rotating cams are out of phase: the mirrored arrangement's collision radius against the
    particle counts (computed from the scene's geometry)."""
    mid, rc = 0.5 * p["width"], p["cam_radius"]
    r_max = geometry.mirrored_collision_radius(p["width"], p["barrel_radius"])
    counts = geometry.THESIS_FLUID_COUNTS
    n = min(counts)
    ours = geometry.fluid_count(p, n)
    at_max = geometry.fluid_count(dict(p, cam_radius=r_max), n)
    return (f"Our cams are not mirror images about x = {mid:g} mm: mirror-image counter-rotating cams collide for "
            f"any cam radius above half the centre distance, {r_max:.2f} mm (their tips meet at x = {mid:g} mm once a "
            f"turn), and no such radius fits the thesis' particle counts: at {n} across the lattice holds "
            f"{ours} fluid particles at our {rc:g} mm ({100 * (ours / counts[n] - 1):+.1f} % against the thesis' "
            f"{counts[n]}) but {at_max} at {r_max:.2f} mm ({100 * (at_max / counts[n] - 1):+.1f} %). So the thesis' "
            f"counter-rotating cams must have been out of phase, like ours (`rotation: counter`: mirrored about the "
            f"line through the centres, 60° out of phase, symmetric about x = {mid:g} mm only after half a flow "
            f"period), and the flow has no exact left/right symmetry.")


def inner_region_text(s):
    """Where a run's inner region comes from (analysis.twin_cam.inner_radius_of)."""
    a = s.attrs
    if a.get("inner_source", "key") == "ridges":
        return (f"within {a['inner_radius']:.3g} mm of each cam centre, the median over {a['inner_sectors']} angular "
                f"sectors (of both cams) of the distance to the nearest stable-manifold (forward-FTLE) ridge at "
                f"t = 0, quartiles {a['inner_radius_q25']:.3g}–{a['inner_radius_q75']:.3g} mm; the key's {a['inner_radius_key']:g} mm "
                "is the fallback of runs without that FTLE")
    return f"within {a['inner_radius']:g} mm of each cam centre, the key inner_radius"


def mixing_map_caption(runs):
    r, s = by_role(runs)["main"][0]
    if "mixing_map" not in s:
        return (f"Figs. 3.10-3.11: the run ends before t = {s.attrs['map_time']:g} s, so the M maps are not drawn. "
                f"Thesis: {L['ch3_chambers_500']}.")
    means = {c: float(np.mean(s["mixing_map"].values[i])) for i, c in enumerate(tw.MIXING_COLOURINGS)}
    return (f"Figs. 3.10-3.11: the chamber colouring (left/right) and the inner colouring ({inner_region_text(s)}; "
            f"the thesis' inner region lies 'between the manifolds and the cam walls', 'approximated as a circular "
            f"area' of unstated radius) at t = 0 and {s.attrs['map_time']:g} s, and the mixing measure M "
            f"(3.4.10-3.4.13) at L = {s.attrs['map_length']:g} mm (thesis {L['ch3_map_length']}). Thesis: "
            f"{L['ch3_chambers_500']}; in the inner case only slow diffusion at the grey region's boundary. Ours: "
            f"mean M = {means['chambers']:.2f} (chambers), {means['inner']:.2f} (inner)"
            + (": the inner region mixes more slowly, but it is not left unmixed (not reproduced; "
               + ("the region is bounded by the stable manifolds' ridges, so it is not a choice of ours: the "
                  "manifolds do not isolate it as the thesis found; the settings table gives the verdict at other "
                  "radii)." if s.attrs.get("inner_source") == "ridges" else
                  "the region's radius is our choice and sets how much of the swept fluid it holds).")
               if means["inner"] > 0.5 else "."))


def curves_caption(runs, verdicts=None):
    """Fig. 3.12; verdicts: the verdict table of runs (built by across_runs unless given)."""
    m = by_role(runs)
    r, s = m["main"][0]
    from reports.mixer_tables import ORDER_TEXT, judged_order
    lengths = s["length"].values
    parts = []
    orders = {}
    for i, c in enumerate(tw.MIXING_COLOURINGS):
        ok = s["resolved"].values if "resolved" in s else np.ones(lengths.size, bool)
        pl = ", ".join(f"L = {Lm:g}: " + ("not judged" if not k else "not reached" if not np.isfinite(t) else
                                         f"{t:.0f} s") for Lm, t, k in zip(lengths, s["plateau_time"].values[i], ok))
        orders[c] = judged_order(s, i)
        parts.append(f"{c}: plateau ({100 * s.attrs['plateau_fraction']:.0f} % of the rise) {pl}; the slope of the "
                     f"headroom used over 0-{s.attrs['slope_window']:g} s {ORDER_TEXT[orders[c]]}")
    verdict = (("The chambers' slope rises with L as in the thesis; " if orders["chambers"] == 1 else
                "The chambers' slope does not rise with L at every step as in the thesis; ") +
               ("the inner region's order is reversed as in the thesis in this run" if orders["inner"] == -1 else
                "the inner region's order is not the thesis' reversal in this run") + across_runs(runs, verdicts) + ".")
    verdict += thesis_plateau_sentence(s)
    long = ""
    if "long" in m:
        lr, ls = m["long"][0]
        lparts = []
        for i, c in enumerate(tw.MIXING_COLOURINGS):
            pl = ", ".join(f"L = {Lm:g}: {'not reached' if not np.isfinite(t) else f'{t:.0f} s'}"
                           for Lm, t in zip(ls["length"].values, ls["plateau_time"].values[i]))
            lparts.append(f"{c}: {pl}")
        long = (f" The long run ({lr['label']}, Δp = {ls.attrs['dp']:g} mm, to {ls.attrs['t_end']:g} s, dashed): "
                + "; ".join(lparts) + f". An L below a run's spacing holds the particle itself only, so its M "
                f"measures nothing (the long run's L < {ls.attrs['dp']:g} mm).")
    return (f"Fig. 3.12, mean M over all particles against time for L = {', '.join(f'{v:g}' for v in lengths)} mm "
            f"(thesis {L['ch3_lengths']}), the chamber and the inner colourings, {setting(r, s)}. Thesis: chambers "
            f"plateau {L['ch3_plateau']} and {L['ch3_slope_chambers']}; {L['ch3_slope_inner']}. Ours: "
            + "; ".join(parts) + ". " + ceiling_sentence(s) + verdict + long + window_sentence(m) + segregation_sentence(s)
            + exchange_sentence(s) + diffusion_sentence(s))


def across_runs(runs, table=None):
    """Whether the runs of the verdict table's longest window (table: verdict_table(runs), built here unless given)
    agree with the main run's orders against the thesis'; where they do not, the verdict is undecided and the
    table's caption names the setting that moves it."""
    from reports.mixer_tables import ORDER_TEXT, THESIS_ORDER, verdict_table
    table = verdict_table(runs) if table is None else table
    if not len(table):
        return ""
    g = table[table["window (s)"] == f"0-{table.attrs['windows'][-1][0]:g}"]
    split = {c: int((g[f"{c}: slope order"] == ORDER_TEXT[o]).sum()) for c, o in THESIS_ORDER.items()}
    undecided = [f"{c} {k} of {len(g)}" for c, k in split.items() if 0 < k < len(g)]
    return ("" if not undecided else f" (over {g['window (s)'].iloc[0]} s the thesis' order holds in "
            + ", ".join(undecided) + " runs of the verdict table: undecided, that table's caption names what moves it)")


def thesis_plateau_sentence(s):
    """The thesis' plateau statement read as it is made (all chamber curves close to their maximums by about
    1000 s of a 5000 s run): the part of its rise each judged curve has made by then, where the run goes beyond
    it; otherwise when the curves that plateau do so, over the shorter window the run has."""
    T = L["ch3_plateau"].value
    w = list(s["plateau_window"].values) if "rise_by_window" in s else []
    if T in w and T < s.attrs["t_end"]:
        rise = s["rise_by_window"].values[0, w.index(T)]
        rise = rise[np.isfinite(rise)]
        return (f" By the thesis' {T:g} s the judged chamber curves have made {100 * rise.min():.1f}-"
                f"{100 * rise.max():.1f} % of their rise to their maximum over the run's {s.attrs['t_end']:g} s: "
                + ("close to their maximums, as in the thesis." if rise.min() >= s.attrs["plateau_fraction"] else
                   f"not all within {100 * s.attrs['plateau_fraction']:.0f} % (not reproduced)."))
    reached = [float(t) for t in s["plateau_time"].values[0] if np.isfinite(t)]
    return (f" The chamber curves that plateau do so by {max(reached):.0f} s, over a window of "
            f"{s.attrs['t_end']:g} s against the thesis' {L['ch3_inner_slow'].value:g} s (a curve that still rises "
            f"slowly plateaus later the longer it is watched: below).") if reached else ""


def window_sentence(m):
    """The chamber plateaus of the main and long runs over each window 0-W they reach (the early plateaus'
    diagnosis: a curve still rising slowly plateaus later the longer it is watched; the thesis watched 5000 s)."""
    parts = []
    for r, s in [m[k][0] for k in ("main", "long") if k in m and "plateau_window_time" in m[k][0][1]]:
        ok = s["resolved"].values
        per = [f"0-{W:g} s: " + (", ".join(f"L {Lm:g}: {t:.0f}" for Lm, t, k in zip(s["length"].values, row, ok)
                                          if k and np.isfinite(t)) or "none plateaus")
               for W, row in zip(s["plateau_window"].values, s["plateau_window_time"].values[0])]
        parts.append(f"{r['label']}, " + "; ".join(per))
    return (" The chamber plateaus against the window watched (s; L in mm; a curve still rising at the window's "
            "end has none): " + " | ".join(parts) + ".") if parts else ""


def diffusion_sentence(s):
    """The early plateaus' suspect, numerical diffusion: adjacent pairs where the flow hardly stretches, and the
    time their random walk needs to blur each judged L, beside the plateau times."""
    a = s.attrs
    if not a.get("pair_count") or not np.isfinite(a.get("pair_D", np.nan)):
        return ""
    D = float(a["pair_D"])
    lengths = s["length"].values
    ok = s["resolved"].values if "resolved" in s else np.ones(lengths.size, bool)
    blur = ", ".join(f"L = {Lm:g}: {Lm * Lm / (4 * D):.3g} s" for Lm, k in zip(lengths, ok) if k) if D > 0 else ""
    return (f" Why the plateaus come early (beyond the thesis): {a['pair_count']} pairs of particles side by side at "
            f"t = 0 (closer than 1.5 Δp) in the least-stretching {100 * a['pair_quantile']:.0f} % of the fluid (forward "
            f"FTLE over {a['ftle_horizon']:g} s) drift apart over 0-{a['pair_fit_time']:g} s as <Δd²> = 8Dt + ct² with "
            f"D = {D:.3g} mm²/s (each "
            f"particle's random walk, numerical diffusion: the exact flow separates such pairs by shear, ct², alone) "
            f"and c = {float(a['pair_shear']):.3g} mm²/s²"
            + (f"; that walk alone blurs a scale L in L²/(4D): {blur}, to set beside the plateau times above"
               if blur else "; D is not positive, so no diffusion is seen") + ".")


def exchange_sentence(s):
    """Beyond the thesis: how fast the inner regions trade particles with the rest (analysis.twin_cam.inner_exchange)."""
    if "inner_exchange_mean" not in s.attrs:
        return ""
    a = s.attrs
    half = a["inner_half_life_s"]
    survival = float(s["inner_survival"].values[-1])
    lose = (f"lose {100 * a['inner_exchange_mean']:.0f} ± {100 * a['inner_exchange_std']:.0f} % of their particles "
            f"per flow period ({a['flow_period']:g} s; mean ± scatter over {a['inner_exchange_pairs']} periods after "
            "the spin-up)" if a["inner_exchange_pairs"] else
            f"have no two snapshots one flow period ({a['flow_period']:.3g} s) apart, so no exchange per period")
    return (f" Exchange and residence (beyond the thesis), read at the {_snapshot_step(s):g} s snapshots: the inner "
            f"regions ({inner_region_text(s)}) {lose}; of the particles inside at "
            f"t = 0, {100 * survival:.0f} % have never been seen outside by {a['t_end']:g} s, "
            + (f"half had left by {half:g} s" if np.isfinite(half) else "fewer than half have left")
            + f", and their mean residence time is {'at least ' if survival > 0 else ''}{a['inner_residence_s']:.0f} s.")


def _snapshot_step(s):
    t = np.asarray(s["time"].values, float)
    return float(np.median(np.diff(t))) if t.size > 1 else float("nan")


def segregation_sentence(s):
    """Beyond the thesis: Danckwerts' intensity of segregation from the same discs, where it ends and how much of
    its fall to the permuted colouring's floor it has made, and whether it orders the scales as M's headroom does."""
    if "segregation" not in s:
        return ""
    lengths = s["length"].values
    ok = s["resolved"].values if "resolved" in s else np.ones(lengths.size, bool)
    parts = []
    for i, c in enumerate(tw.MIXING_COLOURINGS):
        seg, rem, used = s["segregation"].values[i], s["segregation_removed"].values[i], s["headroom_used"].values[i]
        vals = ", ".join(f"L = {Lm:g}: I {seg[0, j]:.3g} → {seg[-1, j]:.3g} (floor "
                         f"{float(s['segregation_floor'].values[i, j]):.3g}; {100 * rem[-1, j]:.0f} % of the fall, "
                         f"M's headroom {100 * used[-1, j]:.0f} %)" for j, Lm in enumerate(lengths) if ok[j])
        parts.append(f"{c}: {vals}")
    return (" Beyond the thesis (which has no such measure): Danckwerts' intensity of segregation I, the variance of "
            "the local colour fractions over the same discs of radius L divided by its value for fully segregated "
            "colours (1 segregated, ~1/n for colours placed at random among n particles; the dotted floors are "
            f"the permuted colouring's), at t = 0 and {s.attrs['t_end']:g} s for the judged scales: "
            + "; ".join(parts) + ".")


def ceiling_sentence(s):
    """How the curves are judged: the ceiling a perfectly mixed colouring reads at each L, and the scales the
    run's spacing leaves out."""
    if "mixing_ceiling" not in s:
        return ""
    lengths = s["length"].values
    ceil = ", ".join(f"{Lm:g}: {v:.2f}" for Lm, v in zip(lengths, s["mixing_ceiling"].values[0]))
    dropped = [f"{Lm:g}" for Lm, ok in zip(lengths, s["resolved"].values) if not ok]
    return (f"A perfectly mixed colouring (a random permutation of the chambers' one, seed {s.attrs['ceiling_seed']}) "
            f"reads M_ceil = {ceil} at these L, so slopes and plateaus are judged on the headroom used, "
            f"(M − M0)/(M_ceil − M0)"
            + (f", and L = {', '.join(dropped)} mm (below {s.attrs['min_length_dp']:g} Δp = "
               f"{s.attrs['min_length_dp'] * s.attrs['dp']:.3g} mm) is drawn but judged on nothing" if dropped else "")
            + ". ")


def table_caption(runs):
    main = by_role(runs)["main"][0][1]
    from reports.mixer_tables import cpu_minutes_per_revolution
    cpu = cpu_minutes_per_revolution(main.attrs)
    th = L["ch3_minutes_per_rev"].value
    same = _p(main)["n_across"] == 160
    versus = (f"{th / cpu:.0f} times longer (a 2005 processor" if same else
              f"for {L['ch3_particles']} particles, not comparable with this run's size (this profile")
    return (f"The twin-cam runs. Cost: {cpu:.2f} CPU-minutes per revolution at {main.attrs['n_fluid']} particles "
            f"(main run, one core of this machine) against the thesis' {L['ch3_minutes_per_rev']}, {versus}"
            f", and the thesis' sound speed and step are not stated; ours: c0 = "
            f"{main.attrs['sound_speed']:.3g} mm/s, "
            f"{main.attrs['n_steps'] / (main.attrs['t_end'] / main.attrs['revolution_period']):.0f} steps per "
            f"revolution). Error against run time: the blob mismatch at the first figure time after 0 of each resolution, viscosity and "
            f"method run against the run it is compared with, beside its cost. The ledger column is max "
            f"|energy_residual| over the larger of the walls' booked work and the kinetic energy.")


def mixing_table_caption(runs):
    return ("Mean mixing measure per length scale: the value at the end of the run, the plateau time (the first "
            "time the curve has made its plateau fraction of the rise to its maximum; 'not reached' while it "
            "still rises over the last quarter of the run) and the early slope, beside the thesis' statements "
            "(Sec. 3.6.3); beyond the thesis, Danckwerts' intensity of segregation I at the end, its floor (the "
            "permuted colouring) and the part of its fall from t = 0 to that floor made (the thesis has no such "
            "measure).")
