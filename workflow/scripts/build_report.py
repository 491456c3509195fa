"""build_report: everything -> results/report/index.html (reports.report.build_report)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from reports.report import build_report


def one(x):
    if isinstance(x, str):
        return x
    x = list(x)
    return x[0] if x else None


inp, p = snakemake.input, snakemake.params
build_report(
    snakemake.output.index,
    title=p.title, profile=p.profile, targets=p.targets, reference=p.reference_variant, scenes=p.scenes,
    figures=p.figures, report_figures=p.report_figures, tables_=p.tables, report_tables=p.report_tables,
    errors_csv=one(inp.errors), orders_csv=one(inp.orders), details_json=one(inp.details),
    profiles=dict(p.profiles), centreline_csv=one(inp.centreline),
    reversibility_json=one(inp.reversibility), conservation_json=one(inp.conservation),
    benchmarks=[inp.benchmarks] if isinstance(inp.benchmarks, str) else list(inp.benchmarks),
    repo=p.repo, config=p.config, configfiles=p.configfiles,
    scaling_runs_csv=one(inp.scaling_runs), scaling_model_csv=one(inp.scaling_model),
    scaling_params_json=one(inp.scaling_params),
    decaying={"ensemble": one(inp.decaying_ensemble), "runs": one(inp.decaying_runs),
              "fields": one(inp.decaying_fields), "accuracy": one(inp.decaying_accuracy),
              "summaries": [inp.decaying_summaries] if isinstance(inp.decaying_summaries, str)
              else list(inp.decaying_summaries),
              "ensembles": [inp.decaying_ensembles] if isinstance(inp.decaying_ensembles, str)
              else list(inp.decaying_ensembles)},
    anticlump_csv=one(inp.anticlump), ledger_tolerance=p.targets["energy_residual_rel"],
    run_files=list(p.run_files),
    forced={"names": list(p.forced_names), "core": list(p.forced_core),
            "sweeps": {k: [tuple(m) for m in v] for k, v in dict(p.forced_sweeps).items()},
            "summaries": [inp.forced_summaries] if isinstance(inp.forced_summaries, str) else list(inp.forced_summaries),
            "spinning_names": list(p.spinning_names),
            "spinning_summaries": [inp.spinning_summaries] if isinstance(inp.spinning_summaries, str)
            else list(inp.spinning_summaries)},
    kernels={"names": list(p.kernel_names), "use": dict(p.kernel_use),
             "clumping": [inp.kernel_clumping] if isinstance(inp.kernel_clumping, str) else list(inp.kernel_clumping),
             "summaries": [inp.kernel_summaries] if isinstance(inp.kernel_summaries, str)
             else list(inp.kernel_summaries),
             "cost": one(inp.kernel_cost)},
    same_field={"table": one(inp.same_field), "times": list(p.same_field["times"]),
                "highlight": p.same_field["highlight"], "re": p.same_field["re"]},
    mixer={"runs": [dict(r) for r in p.mixer_runs],
           "summaries": [inp.mixer_summaries] if isinstance(inp.mixer_summaries, str) else list(inp.mixer_summaries),
           "reference": one(inp.mixer_reference)},
)
print("report written:", snakemake.output.index)
