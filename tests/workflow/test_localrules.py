"""A cluster profile submits only the jobs that run the solver: every plot, table, analysis and report rule is
local, no rule that runs the solver is."""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOLVER_RULES = {"simulate", "simulate_decaying", "simulate_forced", "simulate_scaling", "stability_case", "reversibility",
                "mpi_pingpong", "analyse_tg_budget", "warm_jit"}


def _rules_and_local():
    text = "".join(p.read_text() for p in sorted((ROOT / "workflow" / "rules").glob("*.smk")))
    text += (ROOT / "Snakefile").read_text()
    rules = set(re.findall(r"^rule (\w+):", text, re.M))
    local = set()
    for block in re.findall(r"^localrules:\n((?:    \w+,?\n)+)", text, re.M):
        local |= set(re.findall(r"(\w+)", block))
    return rules, local


def test_small_jobs_are_local_and_solver_jobs_are_not():
    rules, local = _rules_and_local()
    assert local <= rules, local - rules  # no stale names
    assert not (local & SOLVER_RULES)
    for r in rules:
        if r.startswith(("plot_", "table_", "tables_", "extract_")) or r == "build_report":
            assert r in local, r
    assert SOLVER_RULES <= rules  # the list above names real rules
