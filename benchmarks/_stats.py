"""Statistics of a step benchmark run: the rounds of a thread count combined into medians (combine_rounds), and the
table of ratios to the yardstick, speed-ups and targets derived from them (derive).

Both work on the JSON-able dicts the workers return (see _step_worker.py); nothing here runs or times anything.
"""
import json
import statistics

from _config import (TARGET_FLAT, TARGET_FLAT_SIZES, TARGET_MEMORY_GB, TARGET_MEMORY_N, TARGET_N, TARGET_SMALL_N,
                     TARGET_SMALL_RATIO, TARGET_SPEEDUP, TARGET_STEP_RATIO)


def combine_rounds(ws):
    """One worker entry per thread count from its rounds: eval and step times, pairs and the split are medians
    over rounds; everything else (the step-0 evaluation, the feature comparison) is the first round's. Every
    round's own figures stay under sizes[i]['rounds']."""
    base = json.loads(json.dumps(ws[0]))
    base["process_wall_seconds"] = [w["process_wall_seconds"] for w in ws]
    base["solver_source_sha256"] = sorted({w["solver_source_sha256"] for w in ws})[0]
    med = statistics.median
    for i, s in enumerate(base["sizes"]):
        rs = [w["sizes"][i] for w in ws]
        N = s["N"]
        s["rounds"] = [{"eval_ns_per_particle": r["eval"]["ns_per_particle"],
                        "step_ns_per_particle_step": r["step"]["ns_per_particle_step"],
                        "split_total_ns_per_particle": 1e9 * r["split"]["total_seconds_per_step"] / N,
                        "other_cpu_fraction": r["other_cpu_fraction"], "steps_timed": [r["first_step_number"],
                                                                                        r["last_step_number"]]}
                       for r in rs]
        for key in ("eval", "step"):
            t = med(r[key]["seconds"] for r in rs)
            pairs = med(r[key]["pairs"] for r in rs)
            s[key]["seconds"] = t
            s[key]["pairs"] = pairs
            s[key]["pairs_per_particle"] = pairs / N
            s[key]["pairs_per_second"] = pairs / t
            s[key]["cpu_per_wall"] = med(r[key]["cpu_per_wall"] for r in rs)
            s[key]["samples"] = [r[key]["samples"] for r in rs]
        if all("rebuilds_per_step" in r["step"] for r in rs):
            s["step"]["rebuilds_per_step"] = med(r["step"]["rebuilds_per_step"] for r in rs)
        s["eval"]["ns_per_particle"] = 1e9 * s["eval"]["seconds"] / N
        s["step"]["ns_per_particle_step"] = 1e9 * s["step"]["seconds"] / N
        cats = {c: med(r["split"]["seconds_per_step"][c] for r in rs) for c in s["split"]["seconds_per_step"]}
        s["split"]["seconds_per_step"] = cats
        s["split"]["total_seconds_per_step"] = sum(cats.values())
        s["split"]["note"] = "categories are medians over rounds; paths_seconds_per_step is the first round's"
        s["other_cpu_fraction"] = max((r["other_cpu_fraction"] for r in rs if r["other_cpu_fraction"] is not None),
                                      default=None)
    return base


def derive(result):
    """Ratios to the yardstick and the targets."""
    ref = result["reference"]["ns_per_particle"]  # {threads: ns}
    by_t = {w["numba_threads"]: w for w in result["workers"]}
    rows = []
    for t, w in sorted(by_t.items()):
        for s in w["sizes"]:
            n = s["n"]
            base = by_t.get(1)
            base_s = next((b for b in base["sizes"] if b["n"] == n), None) if base else None
            row = {"n": n, "N": s["N"], "threads": t, "pairs_per_particle": s["eval"]["pairs_per_particle"],
                   "eval_ns_per_particle": s["eval"]["ns_per_particle"],
                   "eval_pairs_per_second": s["eval"]["pairs_per_second"],
                   "step_ns_per_particle_step": s["step"]["ns_per_particle_step"],
                   "step_pairs_per_second": s["step"]["pairs_per_second"],
                   "step_cpu_per_wall": s["step"]["cpu_per_wall"],
                   "rebuilds_per_step": s["step"].get("rebuilds_per_step"),
                   "eval_initial_ns_per_particle": s["eval_initial_lattice"]["ns_per_particle"],
                   "steps_timed": [s["first_step_number"], s["last_step_number"]],
                   "array_bytes_per_particle": s.get("array_bytes_per_particle"),
                   "peak_rss_bytes": s.get("peak_rss_bytes")}
            for key in ("eval_ns_per_particle", "step_ns_per_particle_step"):
                if str(t) in ref:
                    row[key + "_over_ref_same_threads"] = row[key] / ref[str(t)]
                if "1" in ref:
                    row[key + "_over_ref_1_thread"] = row[key] / ref["1"]
            if base_s is not None:
                row["eval_speedup_vs_1_thread"] = base_s["eval"]["seconds"] / s["eval"]["seconds"]
                row["step_speedup_vs_1_thread"] = base_s["step"]["seconds"] / s["step"]["seconds"]
            split = s["split"]["seconds_per_step"]
            tot = s["split"]["total_seconds_per_step"]
            row["split_fraction"] = {k: v / tot for k, v in split.items()}
            row["split_ns_per_particle"] = {k: 1e9 * v / s["N"] for k, v in split.items()}
            row["feature_ratio_to_plain"] = s["features"]["ratio_to_plain"]
            rows.append(row)
    result["table"] = rows
    tg = {}
    r1 = next((r for r in rows if r["n"] == TARGET_N and r["threads"] == 1), None)
    r2 = next((r for r in rows if r["n"] == TARGET_N and r["threads"] == 2), None)
    if r1 and "step_ns_per_particle_step_over_ref_1_thread" in r1:
        v = r1["step_ns_per_particle_step_over_ref_1_thread"]
        tg["step_1_thread_vs_reference"] = {"target": f"<= {TARGET_STEP_RATIO}", "measured": v,
                                            "met": v <= TARGET_STEP_RATIO, "missed_by_factor": v / TARGET_STEP_RATIO}
    else:
        tg["step_1_thread_vs_reference"] = {"target": f"<= {TARGET_STEP_RATIO}", "measured": None, "met": None}
    if r2 and "step_speedup_vs_1_thread" in r2:
        v = r2["step_speedup_vs_1_thread"]
        tg["step_2_thread_speedup"] = {"target": f">= {TARGET_SPEEDUP}", "measured": v, "met": v >= TARGET_SPEEDUP,
                                       "missed_by_factor": TARGET_SPEEDUP / v}
    else:
        tg["step_2_thread_speedup"] = {"target": f">= {TARGET_SPEEDUP}", "measured": None, "met": None}
    tg.update(size_targets(rows))
    result["targets"] = tg


def size_targets(rows):
    """The cost-against-size targets from the 1-thread rows (those whose sizes this run measured)."""
    one = {r["n"]: r for r in rows if r["threads"] == 1}
    tg = {}
    ref = one.get(TARGET_N)
    flat = [n for n in one if TARGET_FLAT_SIZES[0] <= n <= TARGET_FLAT_SIZES[1]]
    if ref and len(flat) > 1 and TARGET_FLAT_SIZES[1] in one:
        dev = {n: one[n]["step_ns_per_particle_step"] / ref["step_ns_per_particle_step"] - 1.0 for n in sorted(flat)}
        worst = max(dev.values(), key=abs)
        tg["flat_cost"] = {"target": f"within +-{TARGET_FLAT:.0%} of {TARGET_N}^2, {TARGET_FLAT_SIZES[0]}^2 to "
                                     f"{TARGET_FLAT_SIZES[1]}^2", "deviation_by_n": dev, "measured": worst,
                           "met": abs(worst) <= TARGET_FLAT}
    if ref and TARGET_SMALL_N in one:
        v = one[TARGET_SMALL_N]["step_ns_per_particle_step"] / ref["step_ns_per_particle_step"]
        tg["small_scene"] = {"target": f"{TARGET_SMALL_N}^2 <= {TARGET_SMALL_RATIO}x {TARGET_N}^2", "measured": v,
                             "met": v <= TARGET_SMALL_RATIO}
    big = one.get(TARGET_MEMORY_N)
    if big and big.get("peak_rss_bytes"):
        v = big["peak_rss_bytes"] / 1e9
        tg["memory"] = {"target": f"{TARGET_MEMORY_N}^2 peak resident memory <= {TARGET_MEMORY_GB} GB",
                        "measured": v, "met": v <= TARGET_MEMORY_GB}
    return tg


def reference_summary(runs, n):
    """The yardstick's figures from its runs ({threads: [run, ...]}, one run before each round of workers and
    one after all): ns per particle is the median of the runs at each thread count."""
    return {"n": n, "runs": runs,
            "ns_per_particle": {t: statistics.median(r["ns_per_particle"] for r in rs) for t, rs in runs.items()},
            "pairs_per_particle": runs["1"][0]["pairs_per_particle"],
            "note": "ns_per_particle is the median of the runs (one before each round of workers, one after all)"}
