"""Captions computed from the data: what the reference (thesis, analytic solution, published data) says, what
our runs found, and, where a target applies, whether we meet it, said plainly.

Every number in a caption comes from the tables passed in; the only fixed numbers here are the published ones
(exact solutions, the thesis' statements, from analysis.literature) and the targets handed in by the workflow
config. Where a caption explains a difference from the thesis, the explanation is the thesis' own or is said to be
a possibility; a measured number is stated as measured.

One module per study, re-exported here so that ``from reports import captions; captions.X`` works for all of them:
  common      pct, the target verdict, the method-preset sentences, the report-wide solver wall time
  validation  chapter 2: validation scenes and targets, method checks, stability, preset comparison, Taylor–Green
              error budget, anti-clumping, energy ledger
  scaling     Sec. 2.12: strong / weak scaling, its targets, the cost model
  decaying    chapter 5: decaying turbulence figures and tables, the comparison table's note column
"""
from .common import anticlump_text, isfinite, pct, preset_text, runtime_total, wall_text
from .decaying import (comparison_notes, decaying_angular_momentum, decaying_comparison, decaying_convergence,
                       decaying_energy, decaying_initial_field, decaying_k2, decaying_reduction, decaying_spectra,
                       decaying_spectrum_accuracy, decaying_vorticity)
from .scaling import (THESIS_SCALING, scaling_figure, scaling_model_table, scaling_model_text, scaling_runs_table,
                      scaling_targets_sentence, starved_runs)
from .validation import (METRIC, PREVENTS_BELOW, REDUCES_BY, REFERENCE, RES_KEY, VERDICT_PHRASE, anticlump,
                         anticlump_table, anticlump_verdicts, cavity_centreline, cavity_table, channel_errors_table,
                         channel_profiles, conservation_sentence, decay_table, energy_ledger, error_vs_resolution,
                         error_vs_runtime, errors_table, orders_table, reversibility_sentence, runtime_panel,
                         stability_table, target_sentence, tg_budget, validation_presets)

__all__ = [
    # common
    "anticlump_text", "isfinite", "pct", "preset_text", "runtime_total", "wall_text",
    # validation (chapter 2)
    "METRIC", "PREVENTS_BELOW", "REDUCES_BY", "REFERENCE", "RES_KEY", "VERDICT_PHRASE", "anticlump",
    "anticlump_table", "anticlump_verdicts", "cavity_centreline", "cavity_table", "channel_errors_table",
    "channel_profiles", "conservation_sentence", "decay_table", "energy_ledger", "error_vs_resolution",
    "error_vs_runtime", "errors_table", "orders_table", "reversibility_sentence", "runtime_panel", "stability_table",
    "target_sentence", "tg_budget", "validation_presets",
    # scaling (Sec. 2.12)
    "THESIS_SCALING", "scaling_figure", "scaling_model_table", "scaling_model_text", "scaling_runs_table",
    "scaling_targets_sentence", "starved_runs",
    # decaying (chapter 5)
    "comparison_notes", "decaying_angular_momentum", "decaying_comparison", "decaying_convergence", "decaying_energy",
    "decaying_initial_field", "decaying_k2", "decaying_reduction", "decaying_spectra", "decaying_spectrum_accuracy",
    "decaying_vorticity",
]
