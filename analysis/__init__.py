"""sphmix analysis: validation errors, convergence orders and conservation checks of solver output.

Modules: ``analysis.validation`` (analytic / reference solutions and per-run error metrics).
analysis may import ``solver.kernels`` only; it never imports reports or workflow.
"""
