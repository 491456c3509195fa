"""table_mixer: chapter 3's tables (the runs with their cost per revolution; the mixing numbers; CSV + HTML)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc
from reports import tables
from reports.mixer_tables import HEADERS, mixing_table, runs_table

runs = [(r, load_nc(p)) for r, p in zip(snakemake.params.runs, snakemake.input.summaries)]
o = snakemake.output
tables.write_table(runs_table(runs), o.csv, o.html, headers=HEADERS)
tables.write_table(mixing_table(runs), o.mixing_csv, o.mixing_html)
