"""table_mixer: chapter 3's tables (the runs with their cost per revolution; the mixing numbers; the verdicts of
every run over a common window; the main run's verdicts under the analysis settings; the Stokes transport;
CSV + HTML)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc
from reports import tables
from reports.mixer_tables import HEADERS, mixing_table, runs_table, settings_table, transport_table, verdict_table

runs = [(r, load_nc(p)) for r, p in zip(snakemake.params.runs, snakemake.input.summaries)]
o = snakemake.output
import numpy as np

main = next(s for r, s in runs if r["role"] == "main")
times = [float(t) for t in np.atleast_1d(main.attrs["figure_times"]) if t > 0]
tables.write_table(runs_table(runs, at=times[0] if times else 120.0), o.csv, o.html, headers=HEADERS)
tables.write_table(mixing_table(runs), o.mixing_csv, o.mixing_html)
tables.write_table(verdict_table(runs), o.verdicts_csv, o.verdicts_html)
tables.write_table(settings_table(main), o.settings_csv, o.settings_html)
if snakemake.input.reference:
    tables.write_table(transport_table(load_nc(snakemake.input.reference)), o.transport_csv, o.transport_html)
