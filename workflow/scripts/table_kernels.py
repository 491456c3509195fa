"""table_kernels: chapter 7's table (clumping, nu_eff/nu and cost per step of every run it shows; CSV + HTML)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import json

from analysis.io import load_nc as load
from reports import tables
from reports.captions.kernels import run_label
from reports.kernel_tables import HEADERS, kernels_table

p, i = snakemake.params, snakemake.input
cost = json.loads(open(i.cost).read())
rows = []
for n, c, s, path in zip(p.names, i.clumping, i.summaries, p.paths):
    clumping = load(c)
    rows.append((n, run_label(clumping.attrs), clumping, load(s), path))
tables.write_table(kernels_table(rows, cost), snakemake.output.csv, snakemake.output.html, headers=HEADERS)
