"""tables_checks: reversibility + conservation numbers, and the stability cases, as tables."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import json
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from reports import tables


def load(paths):
    paths = [paths] if isinstance(paths, str) else list(paths)
    out = []
    for p in paths:
        with open(p) as fh:
            out.append(json.load(fh))
    return out


inp, out = snakemake.input, snakemake.output
rev = load(inp.reversibility)
cons = load(inp.conservation)
if hasattr(out, "method_checks_csv"):
    tables.write_table(tables.method_checks_table(rev[0] if rev else None, cons[0] if cons else None),
                       out.method_checks_csv, out.method_checks_html)
if hasattr(out, "stability_csv"):
    tables.write_table(tables.stability_table(load(inp.stability)), out.stability_csv, out.stability_html,
                       status_column="as_expected")
