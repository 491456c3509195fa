"""The report's first table: every target and every thesis / literature number beside ours, with the verdict
(met, missed, stopped, stale, or "compare" for a published number without a target) and a link to the section
that shows it.

Rows come from the same functions the sections use (analysis.targets.check_target for the validation targets,
analysis.scaling.scaling_targets, the energy-ledger and chapter-5 comparison tables), so the first table and the
sections cannot disagree. A row whose run file was made by another solver than the current one says "stale".
"""
from __future__ import annotations

import html
import math
from pathlib import Path

import pandas as pd

from analysis.literature import LITERATURE as L
from analysis.targets import TARGET_SCENES, check_target, meets

from .style import scene_title

COLUMNS = ["quantity", "reference", "target", "ours", "verdict", "section", "runs"]

SCENE_REFERENCE = {
    "taylor_green": ("exact decay " + L["taylor_green"].text, "Taylor & Green (1937)"),
    "couette": ("analytic start-up series", "Morris, Fox & Zhu (1997)"),
    "poiseuille": ("analytic start-up series", "Morris, Fox & Zhu (1997)"),
    "lid_driven_cavity": ("centreline velocities, Re = 100", "Ghia, Ghia & Shin (1982)"),
}
SCENE_QUANTITY = {
    "taylor_green": "kinetic-energy decay-rate error",
    "couette": "largest transient-profile error",
    "poiseuille": "largest transient-profile error",
    "lid_driven_cavity": "largest centreline deviation",
}
# (key of the chapter-5 comparison table, quantity, thesis literature key, Clercx literature key)
CH5_ROWS = (("strong", "strong spin-up"), ("none", "no spin-up"), ("t_L", "time for |L̃| to reach 0.6"),
            ("t_E", "time for mean E/E(0) to reach 0.001"), ("p_clercx", "<k²> ~ t^p, 0.7 < t < 10"),
            ("p_late", "<k²> ~ t^p, t > 20"))


def _pct(x):
    return "n/a" if x is None or not math.isfinite(float(x)) else f"{100 * float(x):.3g}%"


def _norm(path):
    return str(Path(path).resolve()) if path else ""


def _stale_of(paths, stale):
    """The stale entries among ``paths`` (run files), by resolved path."""
    bad = {_norm(r["path"]): r for r in stale}
    return [bad[_norm(p)] for p in paths if _norm(p) in bad]


def _group_paths(run_files, group):
    """The run files of one study folder (results/runs/<group>/...)."""
    return [f for f in run_files if f"/runs/{group}/" in "/" + Path(f).as_posix()]


def _verdict(met, status=""):
    if status:
        return status
    if met is None:
        return "not checked"
    return "met" if met else "missed"


def validation_rows(errors, targets, reference):
    rows = []
    for scene in [s for s in TARGET_SCENES if s in set(errors["scene"])]:
        c = check_target(errors, scene, targets, reference)
        what, who = SCENE_REFERENCE[scene]
        rows.append({"quantity": f"{scene_title(scene)}: {SCENE_QUANTITY[scene]} ({reference}, {c.where})",
                     "reference": f"{what} ({who})", "target": f"≤ {_pct(c.tolerance)}",
                     "ours": c.status or _pct(c.value), "verdict": _verdict(c.met, c.status),
                     "section": f"validation-{scene}", "runs": [c.path] if c.path else []})
    return rows


def ledger_row(ledger, tolerance, run_files):
    """One row: the largest energy residual over every run (relative to its max kinetic energy)."""
    if ledger is None or ledger.empty:
        return []
    res = pd.to_numeric(ledger["residual_rel"], errors="coerce")
    stopped = ledger["failure"].map(lambda f: isinstance(f, str) and bool(f.strip())) if "failure" in ledger else None
    n_stop = int(stopped.sum()) if stopped is not None else 0
    worst = float(res.max())
    met = bool(math.isfinite(worst) and worst <= float(tolerance))
    ours = f"{worst:.3g} (max of {len(ledger)} runs)"
    status = f"{n_stop} run{'s' if n_stop != 1 else ''} stopped" if n_stop else ""
    return [{"quantity": "energy ledger: max |energy_residual| / max KE (forced: / max(KE, E_F)), every run",
             "reference": "closed ledger (thesis Sec. 2.9)", "target": f"≤ {float(tolerance):g}", "ours": ours,
             "verdict": _verdict(met and not n_stop, status), "section": "table-energy_ledger",
             "runs": list(run_files)}]


def non_physical_row(ledger, bound, run_files):
    """One row: the largest non-physical work (shifting, density fixes) over every run, against the bound."""
    if ledger is None or ledger.empty or "non_physical_rel" not in ledger:
        return []
    if "method" in ledger:  # the sphmix method's bound (the thesis' density smoothing is a study of its own)
        ledger = ledger[ledger["method"].astype(str) == "sphmix"]
    val = pd.to_numeric(ledger["non_physical_rel"], errors="coerce").abs()
    if not val.notna().any():
        return []
    worst = ledger.loc[val.idxmax()]
    above = int((val > float(bound)).sum())
    ours = (f"{_pct(float(val.max()))} ({worst['study']} {worst['variant']} {worst['resolution']}); "
            f"{above} of {int(val.notna().sum())} sphmix runs above")
    return [{"quantity": "non-physical work: max |shifting| + max |density fix| / max KE (forced: / max(KE, E_F)), "
             "every sphmix run", "reference": "no such term in the thesis' equations", "target": f"≤ {_pct(float(bound))}",
             "ours": ours, "verdict": _verdict(above == 0, ""), "section": "table-energy_ledger",
             "runs": list(run_files)}]


def scaling_rows(check, run_files):
    if not check:
        return []
    runs = _group_paths(run_files, "scaling")
    ref = (f"near-linear speed-up to {L['scaling_cpus']} CPUs, {L['scaling_n']} (thesis Sec. 2.12)")
    rows = []
    for key, quantity, fmt, op in (("speedup", "2-rank speed-up", "{:.3g}×", "≥"),
                                   ("ghost_fraction", "2-rank ghost + migration share of the loop", None, "<")):
        c = check[key]
        value = c["value"]
        ours = (fmt.format(value) if fmt else _pct(value)) if math.isfinite(value) else (c.get("why") or "n/a")
        target = f"{op} {c['target']:g}×" if fmt else f"{op} {_pct(c['target'])}"
        rows.append({"quantity": f"parallel scaling: {quantity} at {check['nx']}²", "reference": ref,
                     "target": target, "ours": ours, "verdict": _verdict(c["met"]), "section": "scaling",
                     "runs": runs})
    return rows


def decaying_rows(comparison, run_files):
    """Chapter 5: the thesis' and Clercx et al.'s numbers beside ours (no target: verdict 'compare')."""
    if comparison is None or comparison.empty:
        return []
    runs = _group_paths(run_files, "decaying")
    ours_cols = [c for c in comparison.columns if c.startswith("ours_")]
    rows = []
    by_quantity = list(comparison.itertuples(index=False))
    for key, quantity in CH5_ROWS:
        match = [r for r in by_quantity if _ch5_key(r.quantity) == key]
        if not match:
            continue
        r = match[0]._asdict()
        ours = "; ".join(f"{c[len('ours_'):]}: {r[c]}" for c in ours_cols)
        rows.append({"quantity": f"decaying turbulence: {r['quantity']}",
                     "reference": f"thesis {r['thesis_sph']}; Clercx et al. {r['clercx_1999']}", "target": "–",
                     "ours": ours, "verdict": "compare", "section": "table-decaying_comparison", "runs": runs})
    return rows


def _seconds(v):
    """A plateau time as '280 s', or the table's text ('not reached')."""
    try:
        return f"{float(v):.0f} s"
    except (TypeError, ValueError):
        return str(v)


def mixer_rows(runs_table, mixing, run_files):
    """Chapter 3: the cost per revolution and the mixing time scales beside the thesis' (verdict 'compare')."""
    if runs_table is None or runs_table.empty:
        return []
    runs = _group_paths(run_files, "mixer")
    rows = []
    main = runs_table[runs_table["role"] == "main"]
    if not main.empty:
        m = main.iloc[0]
        rows.append({"quantity": f"twin-cam mixer: CPU minutes per cam revolution at {int(m['fluid particles'])} "
                                 f"particles", "reference": f"thesis {L['ch3_minutes_per_rev']}", "target": "–",
                     "ours": f"{float(m['CPU min per revolution']):.2f}", "verdict": "compare",
                     "section": "table-mixer_table", "runs": runs})
    if mixing is not None and not mixing.empty:
        main_run = main.iloc[0]["run"] if not main.empty else None
        for colouring, key in (("chambers", "ch3_plateau"), ("inner", "ch3_inner_slow")):
            sel = mixing[(mixing["run"] == main_run) & (mixing["colouring"] == colouring)]
            if sel.empty:
                continue
            ours = "; ".join(f"L {r['L (mm)']:g}: {_seconds(r['plateau time (s)'])}" for _, r in sel.iterrows())
            rows.append({"quantity": f"twin-cam mixer: plateau of mean M, {colouring} colouring",
                         "reference": f"thesis {L[key]}", "target": "–",
                         "ours": f"{ours}; slope {sel.iloc[0]['slope order (ours)']}", "verdict": "compare",
                         "section": "table-mixer_mixing", "runs": runs})
    return rows


# chapter 6: (column of Table 6.1's CSV, its thesis column, quantity)
CH6_ROWS = (("<f_F.v>", "thesis <f_F.v>", "forcing power ⟨f_F·v⟩ per unit mass"),
            ("nu_eff/nu", "thesis nu_eff/nu", "ν_eff/ν, least-squares vorticity as fitted"),
            ("nu_eff/nu corrected ± s.e.", "thesis nu_eff/nu", "ν_eff/ν, estimator-corrected (⟨ω²⟩/T)"),
            ("<omega^2> corrected", "thesis <omega^2>", "⟨ω²⟩, estimator-corrected"),
            ("ladder: a + b/n at 300², nu_eff/nu corrected", "thesis nu_eff/nu",
             "ν_eff/ν corrected, the resolution ladder extrapolated to 300²"))
# the Table 6.1 column whose verdict a glance row shows (the others compare without one)
CH6_VERDICTS = {"nu_eff/nu corrected ± s.e.": "verdict, corrected nu_eff vs the thesis' columns",
                "ladder: a + b/n at 300², nu_eff/nu corrected": "ladder verdict (vs the thesis' columns)"}


def _ch6_verdict(row, col):
    """The Table 6.1 verdict of a glance row's column (CH6_VERDICTS), or 'compare' where it has none."""
    v = row.get(CH6_VERDICTS.get(col, ""), None)
    return v if isinstance(v, str) and v not in ("", "–") else "compare"


def forced_rows(table, run_files):
    """Chapter 6: the main run's Table 6.1 numbers beside the thesis' (verdict 'compare'; ± the window scatter),
    with our power over the thesis' in each row, since every other number depends on it."""
    if table is None or table.empty or "role" not in table:
        return []
    main = table[table["role"] == "main"]
    if main.empty:
        return []
    r = main.iloc[0]
    runs = _group_paths(run_files, "forced")
    ratio = float(r.get("power / thesis power", float("nan")))
    rows = []
    for col, thesis_col, quantity in CH6_ROWS:
        if col not in r or thesis_col not in r:
            continue
        rows.append({"quantity": f"forced turbulence, main run ({r['setting']}): {quantity}",
                     "reference": f"thesis Table 6.1 (300²): {r[thesis_col]}", "target": "–",
                     "ours": f"{r[col]} (power {ratio:.2g} × the thesis')",
                     "verdict": _ch6_verdict(r, col),
                     "section": "table-forced_table", "runs": runs})
    return rows


def kernel_rows(table, run_files):
    """Chapter 7: how many R_rho peaks the exact 2D transform's q* predicts, and how many sit at q0 (the thesis'
    Fig. 7.3 reading), over the runs with a spline point (the q0 sweep and the cubic)."""
    if table is None or table.empty or "mechanism" not in table:
        return []
    sweep = table[pd.to_numeric(table["q0 (spline point)"], errors="coerce").notna()]
    if sweep.empty:
        return []
    q0 = pd.to_numeric(sweep["q0 (spline point)"], errors="coerce")
    qp = pd.to_numeric(sweep["R_ρ peak q"], errors="coerce")
    pred = int((sweep["mechanism"] == "predicted").sum())
    at_q0 = int(((qp - q0).abs() <= 0.15).sum())
    runs = _group_paths(run_files, "forced")
    return [{"quantity": "kernels: R_ρ peak where the 2D transform first turns negative (q* = 1/k̄), q0 sweep",
             "reference": f"thesis Fig. 7.3: {L['ch7_q0_peak']}", "target": "–",
             "ours": f"{pred} of {len(sweep)} at the predicted q*; {at_q0} of {len(sweep)} at q0",
             "verdict": "compare", "section": "table-kernels_table", "runs": runs}]


def same_field_rows(table, run_files, highlight="sphmix", n=120, t=1.0, tolerance=0.10):
    """Chapter 5 against the spectral solver: the highlighted option's E/E(0) error at t (target 10 % at n = 120,
    issue 14) and the thesis' method beside it (or the largest n of each when no run has n)."""
    if table is None or table.empty:
        return []
    runs = _group_paths(run_files, "same_field")
    main = table["field"].iloc[0]
    col = f"err_E_t{t:g}"
    rows = []
    for option in (highlight, "thesis"):
        sub = table[(table["field"] == main) & (table["option"] == option)].sort_values("n")
        if sub.empty or col not in sub:
            continue
        at = sub[sub["n"] == n]
        r = at.iloc[0] if not at.empty else sub.iloc[-1]
        err = float(r[col])
        met = meets(abs(err), tolerance) if err == err else None
        rows.append({"quantity": f"same field as the spectral solver: E/E(0) error at t = {t:g}, {option}, "
                                 f"n = {int(r['n'])}",
                     "reference": "spectral solver from the same field (the thesis: excess numerical dissipation)",
                     "target": f"|error| ≤ {100 * tolerance:g} %" if option == highlight else "–",
                     "ours": f"{100 * err:+.1f} %" if err == err else "–",
                     "verdict": _verdict(met) if option == highlight else "compare",
                     "section": "table-same_field", "runs": runs})
    return rows


def _ch5_key(quantity):
    """The comparison table's row key from its quantity text (tables.decaying_comparison_table)."""
    q = str(quantity)
    if q.startswith("strong spin-up"):
        return "strong"
    if q == "no spin-up":
        return "none"
    if q.startswith("time for |L̃|") and "rigid" in q:
        return "t_L"
    if q.startswith("time for mean E/E(0)"):
        return "t_E"
    if q.startswith("<k²> ~ t^p, 0.7"):
        return "p_clercx"
    if q.startswith("<k²> ~ t^p, t > 20"):
        return "p_late"
    return ""


def glance_table(rows, stale):
    """DataFrame of the rows; a row any of whose run files is stale has ' — STALE' on its verdict."""
    out = []
    for r in rows:
        r = dict(r)
        bad = _stale_of(r.get("runs") or [], stale)
        if bad:
            r["verdict"] = f"{r['verdict']} — STALE ({len(bad)} run{'s' if len(bad) != 1 else ''} by another solver)"
        r["runs"] = len(r.get("runs") or [])
        out.append(r)
    return pd.DataFrame(out, columns=COLUMNS)


def verdict_class(verdict):
    v = str(verdict)
    if "STALE" in v:
        return "stale"
    if v == "met" or v.startswith("reproduced"):
        return "pass"
    if v.startswith("not reproduced"):
        return "fail"
    if v in ("missed",) or v.startswith("stopped") or "stopped" in v:
        return "fail"
    return "info"


def glance_html(table):
    """The table as HTML: each quantity links to its section; the verdict cell carries pass / fail / stale."""
    head = ("<table class=\"data glance\"><thead><tr><th>quantity</th><th>thesis / literature</th><th>target</th>"
            "<th>ours</th><th>verdict</th></tr></thead><tbody>")
    body = []
    for r in table.itertuples(index=False):
        cls = verdict_class(r.verdict)
        body.append(f'<tr class="{cls}"><td><a href="#{html.escape(r.section, quote=True)}">'
                    f"{html.escape(str(r.quantity))}</a></td><td>{html.escape(str(r.reference))}</td>"
                    f"<td>{html.escape(str(r.target))}</td><td>{html.escape(str(r.ours))}</td>"
                    f'<td class="verdict">{html.escape(str(r.verdict))}</td></tr>')
    return head + "".join(body) + "</tbody></table>"


def caption(table):
    counts = table["verdict"].map(verdict_class).value_counts()
    parts = [f"{int(counts.get('pass', 0))} met", f"{int(counts.get('fail', 0))} missed or stopped"]
    if counts.get("stale"):
        parts.append(f"{int(counts['stale'])} stale")
    parts.append(f"{int(counts.get('info', 0))} published numbers to compare with (no target)")
    return ("Every target of this profile and every thesis or literature number the report compares with, beside "
            "ours (" + ", ".join(parts) + "). Each quantity links to the section that shows it; 'stopped' means a "
            "guard stopped the run the target is checked on, 'STALE' that a run behind the row was made by "
            "another solver version (see Provenance).")
