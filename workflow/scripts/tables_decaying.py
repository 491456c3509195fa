"""tables_decaying: the chapter 5 comparison table (each preset's ensemble beside the thesis and Clercx et al.),
the per-run table of every preset and the convergence runs (CSV + HTML fragment)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from analysis.io import load_nc as load
from reports import tables
from reports.captions.decaying import comparison_notes

inp, out = snakemake.input, snakemake.output
# decaying.method first, then the compare preset (common.smk DECAYING_METHODS)
ensembles = [load(p) for p in inp.ensembles]
runs = [pd.read_csv(p) for p in inp.runs]
acc = load(inp.accuracy)
tables.write_table(tables.decaying_comparison_table(ensembles[0], runs[0], acc,
                                                    others=list(zip(ensembles[1:], runs[1:])),
                                                    notes=comparison_notes),
                   out.decaying_comparison_csv, out.decaying_comparison_html)
tables.write_table(tables.decaying_runs_table(pd.concat(runs, ignore_index=True)), out.decaying_runs_csv,
                   out.decaying_runs_html)
if hasattr(out, "decaying_convergence_csv"):
    conv = [load(p) for p in list(inp.resolution) + list(inp.h_over_dp)]
    figs = ["5.7"] * len(inp.resolution) + ["5.8"] * len(inp.h_over_dp)
    tables.write_table(tables.decaying_convergence_table(conv, figs), out.decaying_convergence_csv,
                       out.decaying_convergence_html)
