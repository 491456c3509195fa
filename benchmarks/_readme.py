"""The measured section of benchmarks/README.md: rendered from a run's JSON (measured_section) and spliced in
between the BEGIN/END markers (splice, write_readme). A README without the markers is written whole: the text of
README_template.md (targets and defaults filled in from _config) followed by the marked section.
"""
import statistics
import string

from _config import DEFAULT_REF, HERE, SPLIT, TARGET_N, TARGET_SPEEDUP, TARGET_STEP_RATIO

README_BEGIN = "<!-- BEGIN MEASURED (written by bench_step.py; edits between these markers are lost) -->"
README_END = "<!-- END MEASURED -->"
TEMPLATE = HERE / "README_template.md"


def readme_head():
    """The README text above the measured section: README_template.md with its ${...} fields filled in."""
    return string.Template(TEMPLATE.read_text()).substitute(
        DEFAULT_REF=DEFAULT_REF, TARGET_N=TARGET_N, TARGET_STEP_RATIO=TARGET_STEP_RATIO, TARGET_SPEEDUP=TARGET_SPEEDUP)


def splice(text, section):
    """The README with `section` between the markers: text outside the markers is kept; a text without both
    markers (or None, for a missing file) is replaced by the template's head followed by the marked section."""
    block = f"{README_BEGIN}\n{section}\n{README_END}\n"
    if text is not None and README_BEGIN in text and README_END in text:
        a = text.index(README_BEGIN)
        b = text.index(README_END) + len(README_END)
        rest = text[b:]
        return text[:a] + block.rstrip("\n") + (rest if rest.startswith("\n") else "\n" + rest)
    return readme_head() + "\n" + block


def write_readme(path, result):
    path.write_text(splice(path.read_text() if path.exists() else None, measured_section(result)))


def _f(v, fmt="{:.0f}"):
    return "–" if v is None else fmt.format(v)


def measured_section(result):
    m = result["machine"]
    ref = result["reference"]
    others = [b.get("other_cpu_fraction") for w in result["workers"] for sz in w["sizes"]
              for b in [sz["eval_initial_lattice"], sz["split"], sz.get("features", {})] + sz.get("rounds", [sz])]
    others += [r.get("other_cpu_fraction") for rs in ref["runs"].values() for r in rs]
    others = [o for o in others if o is not None]
    la0, la1 = result["load"]["start"], result["load"].get("end")
    L = [f"Measured {m['date']} on {m['cpu_model']} ({m['logical_cpus']} logical CPUs), Python {m['python']}, "
         f"numba {m['numba']}, numpy {m['numpy']}, commit `{m['git_commit'][:10]}`"
         f"{' (solver/ modified)' if m['git_solver_dirty'] else ''} (solver sources sha256 "
         f"{', '.join(h[:12] for h in result['solver_source_sha256'])}); repeats {result['config']['repeats']}, "
         f"{result['config'].get('rounds', 1)} round(s), {result['config']['warmup_steps']} warm-up steps. "
         + (f"Other processes used at most {100 * max(others):.0f}% of the CPUs during any measurement block "
            f"(median {100 * statistics.median(others):.0f}%); " if others else "")
         + f"load average {la0['1min'] if la0 else '?'} at start, {la1['1min'] if la1 else '?'} at end. "
         f"Full data: `{result.get('out', 'benchmarks/results/step.json')}`.", ""]
    refs = ", ".join(f"{t} thread{'s' if t != '1' else ''}: **{v:.0f} ns/particle** (runs: "
                     + ", ".join(f"{r['ns_per_particle']:.0f}" for r in ref["runs"][t]) + ")"
                     for t, v in sorted(ref["ns_per_particle"].items(), key=lambda kv: int(kv[0])))
    L += [f"Yardstick (`reference_rates.py --n {ref['n']}`, one neighbour search + one gather rate evaluation, "
          f"{ref['pairs_per_particle']:.1f} pairs/particle): {refs}.", ""]
    L += ["| N | threads | pairs/particle | eval ns/particle | eval Mpairs/s | eval / ref(t) | eval / ref(1) "
          "| step ns/particle-step | step Mpairs/s | step / ref(t) | step / ref(1) | step speed-up vs 1 thread "
          "| eval ns/particle at step 0 |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in result["table"]:
        L.append(f"| {r['n']}² | {r['threads']} | {r['pairs_per_particle']:.1f} | {r['eval_ns_per_particle']:.0f} | "
                 f"{r['eval_pairs_per_second'] / 1e6:.1f} | {_f(r.get('eval_ns_per_particle_over_ref_same_threads'), '{:.2f}')} | "
                 f"{_f(r.get('eval_ns_per_particle_over_ref_1_thread'), '{:.2f}')} | "
                 f"{r['step_ns_per_particle_step']:.0f} | {r['step_pairs_per_second'] / 1e6:.1f} | "
                 f"{_f(r.get('step_ns_per_particle_step_over_ref_same_threads'), '{:.2f}')} | "
                 f"{_f(r.get('step_ns_per_particle_step_over_ref_1_thread'), '{:.2f}')} | "
                 f"{_f(r.get('step_speedup_vs_1_thread'), '{:.2f}')} | {r['eval_initial_ns_per_particle']:.0f} |")
    byt = {w["numba_threads"]: w for w in result["workers"]}
    nr = result["config"].get("rounds", 1)
    if nr > 1:
        L += ["", f"Per round ({nr} rounds of fresh workers, alternating thread counts; the table above gives the "
              "medians):", "",
              "| N | threads | step ns/particle-step by round | eval ns/particle by round | step speed-up vs 1 thread by round |",
              "|---|---|---|---|---|"]
        for t, w in sorted(byt.items()):
            for i, sz in enumerate(w["sizes"]):
                steps = [r["step_ns_per_particle_step"] for r in sz["rounds"]]
                evals = [r["eval_ns_per_particle"] for r in sz["rounds"]]
                sp = "–"
                if 1 in byt and t != 1:
                    b = byt[1]["sizes"][i]["rounds"]
                    sp = ", ".join(f"{x['step_ns_per_particle_step'] / y:.2f}" for x, y in zip(b, steps))
                L.append(f"| {sz['n']}² | {t} | {', '.join(f'{v:.0f}' for v in steps)} | "
                         f"{', '.join(f'{v:.0f}' for v in evals)} | {sp} |")
    L += ["", "Split of the step (ns per particle-step; share of the profiled step in brackets):", "",
          "| N | threads | " + " | ".join(SPLIT.values()) + " | rebuilds per step |",
          "|---|---|" + "---|" * (len(SPLIT) + 1)]
    for r in result["table"]:
        ns, fr = r["split_ns_per_particle"], r["split_fraction"]
        L.append(f"| {r['n']}² | {r['threads']} | " + " | ".join(
            f"{ns[k]:.0f} ({100 * fr[k]:.0f}%)" if k in ns else "–" for k in SPLIT)
            + f" | {_f(r.get('rebuilds_per_step'), '{:.3f}')} |")
    L += ["", "Unused features (step time over the plain periodic step, same simulation, interleaved):", "",
          "| N | threads | no-op forcing hook | zero-motion wall config | both | plain again (control) |",
          "|---|---|---|---|---|---|"]
    for w in sorted(result["workers"], key=lambda w: w["numba_threads"]):
        for s in w["sizes"]:
            f = s["features"]
            rr = f["ratio_to_plain"]
            L.append(f"| {s['n']}² | {w['numba_threads']} | {rr['forcing_noop']:.3f} | {rr['zero_motion']:.3f} | "
                     f"{rr['forcing_and_zero_motion']:.3f} | {rr['plain_control']:.3f} |")
    j = result["jit"]
    L += ["", f"JIT, import to the end of the first step (TG {j['n']}², {j['threads']} thread(s)): "
          f"cold **{j['cold']['import_to_first_step_end_seconds']:.1f} s** "
          f"({j['compiled_cache_entries']} cache index entries written), warm (same cache) "
          f"**{j['warm']['import_to_first_step_end_seconds']:.2f} s**; process wall times "
          f"{j['cold']['process_wall_seconds']:.1f} s / {j['warm']['process_wall_seconds']:.1f} s.", ""]
    t1, t2 = result["targets"]["step_1_thread_vs_reference"], result["targets"]["step_2_thread_speedup"]

    def status(t, better):
        if t["met"] is None:
            return "not measured in this run"
        return f"{t['measured']:.2f} — {'met' if t['met'] else 'MISSED'}" + (
            "" if t["met"] else f" (by a factor {t['missed_by_factor']:.2f}; {better})")
    L += ["Targets:", "",
          f"* whole step at {TARGET_N}², 1 thread ≤ {TARGET_STEP_RATIO}× the yardstick's ns per particle (1 thread): "
          + status(t1, "the step would have to be that much faster"),
          f"* 2 threads ≥ {TARGET_SPEEDUP}× faster than 1 (whole step at {TARGET_N}²): "
          + status(t2, "the speed-up would have to be that much larger")]
    return "\n".join(L + size_lines(result))


def size_lines(result):
    """The cost-against-size table and its targets (only when this run measured several sizes on 1 thread)."""
    one = [r for r in result["table"] if r["threads"] == 1]
    if len(one) < 2:
        return []
    L = ["", "Cost against size (1 thread; bytes per particle: every array the simulation holds; peak resident "
         "memory of the timing process after that size, the sizes run smallest first; plot: "
         "`results/sizes.png`):", "",
         "| N | particles | step ns/particle-step | / 300² | array bytes per particle | peak resident memory |",
         "|---|---|---|---|---|---|"]
    ref = next((r for r in one if r["n"] == TARGET_N), None)
    for r in one:
        rel = f"{r['step_ns_per_particle_step'] / ref['step_ns_per_particle_step']:.2f}" if ref else "–"
        rss = f"{r['peak_rss_bytes'] / 1e6:.0f} MB" if r.get("peak_rss_bytes") else "–"
        L.append(f"| {r['n']}² | {r['N']} | {r['step_ns_per_particle_step']:.0f} | {rel} | "
                 f"{_f(r.get('array_bytes_per_particle'))} | {rss} |")
    tg = result["targets"]
    for key, what in (("flat_cost", "flat cost"), ("small_scene", "small scene"), ("memory", "memory")):
        if key in tg:
            t = tg[key]
            v = f"{t['measured']:+.1%}" if key == "flat_cost" else (
                f"{t['measured']:.2f}×" if key == "small_scene" else f"{t['measured']:.2f} GB")
            L.append(f"* {what}: {t['target'].replace('^2', '²')}: {v} — {'met' if t['met'] else 'MISSED'}")
    return L
