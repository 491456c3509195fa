"""sphmix analysis: validation errors, convergence orders and conservation checks of solver output.

Modules: ``analysis.validation`` (analytic / reference solutions and per-run error metrics),
``analysis.turbulence`` (vorticity by least squares, energy, angular momentum, enstrophy, spin-up; Ch. 5),
``analysis.spectra`` (SPH Fourier transform as a NUFFT, windowing, shell spectra, accuracy test; Sec. 4.5).
analysis may import ``solver.kernels`` only; it never imports reports or workflow.
"""
