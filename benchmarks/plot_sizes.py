#!/usr/bin/env python
"""Plot of cost against size from a bench_step.py JSON: ns per particle-step (each thread count) and array bytes
per particle against N, with the targets' band (±15 % of the 300² figure on 1 thread).

    python benchmarks/plot_sizes.py [benchmarks/results/step_issue10.json] [--out benchmarks/results/sizes.png]
"""
import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from _config import TARGET_FLAT, TARGET_N  # noqa: E402


def plot(result, out):
    rows = result["table"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for t in sorted({r["threads"] for r in rows}):
        rr = sorted((r for r in rows if r["threads"] == t), key=lambda r: r["N"])
        a1.plot([r["N"] for r in rr], [r["step_ns_per_particle_step"] for r in rr], "o-", label=f"{t} thread(s)")
    ref = next((r for r in rows if r["threads"] == 1 and r["n"] == TARGET_N), None)
    if ref:
        v = ref["step_ns_per_particle_step"]
        a1.axhspan(v * (1 - TARGET_FLAT), v * (1 + TARGET_FLAT), color="0.9", label=f"target: ±15 % of {TARGET_N}², 1 thread")
    a1.set(xscale="log", xlabel="particles N", ylabel="ns per particle-step", ylim=(0, None),
           title="whole step, Taylor–Green, Wendland C2, h = 1.95 Δp")
    a1.legend()
    one = sorted((r for r in rows if r["threads"] == 1 and r.get("array_bytes_per_particle")), key=lambda r: r["N"])
    a2.plot([r["N"] for r in one], [r["array_bytes_per_particle"] for r in one], "o-", label="arrays the simulation holds")
    a2.plot([r["N"] for r in one], [r["peak_rss_bytes"] / r["N"] for r in one], "s--",
            label="peak resident memory / N (Python, numba included)")
    a2.set(xscale="log", yscale="log", xlabel="particles N", ylabel="bytes per particle", title="memory")
    a2.legend()
    fig.savefig(out, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json", nargs="?", default=str(HERE / "results" / "step_issue10.json"))
    ap.add_argument("--out", default=str(HERE / "results" / "sizes.png"))
    a = ap.parse_args(argv)
    plot(json.loads(Path(a.json).read_text()), a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
