"""sphmix analysis: validation errors, convergence orders and conservation checks of solver output.

Modules: ``analysis.validation_reference`` (analytic / published reference solutions), ``analysis.validation_fields``
(a run's config and snapshot fields, SPH interpolation), ``analysis.validation_errors`` (per-run error metrics),
``analysis.validation_ledger`` (conservation, the energy ledger), ``analysis.validation_tables`` (the error table,
convergence orders),
``analysis.error_budget`` (Taylor-Green decay-rate budget: t = 0 operator error, lattice floor, remainder),
``analysis.clumping`` (nearest-neighbour clumping fraction, radial particle density R_rho of thesis 7.1.1),
``analysis.turbulence`` (vorticity by least squares, energy, angular momentum, enstrophy, spin-up; Ch. 5),
``analysis.spectra`` (SPH Fourier transform as a NUFFT, windowing, shell spectra, accuracy test; Sec. 4.5),
``analysis.decaying`` (chapter 5 run and ensemble summaries), ``analysis.same_field`` (chapter 5 SPH runs
against the spectral solver from the same initial field: errors, observed orders, the resolved <k^2>),
``analysis.forced_summary`` (chapter 6: one forced run's summary, from ``analysis.forced_viscosity`` (powers,
nu_eff, the vorticity fit's transfer), ``forced_statistics`` (windows, blocks, resolution ladder),
``forced_spectra``, ``forced_pairs`` (structure functions, exit times) and ``forced_density`` (kernel sum)),
``analysis.scaling`` (Sec. 2.12 cost model), ``analysis.io``,
``analysis.targets`` (scene -> target and resolution key, and the one target verdict), ``analysis.literature``
(every published number the report quotes, with its source).
analysis imports from the solver only ``solver.kernels`` and, lazily in ``analysis.error_budget``,
``solver.viscosity.lattice_ratio`` and ``solver.build`` (to rebuild a run's initial state); it never imports
reports or workflow.
"""
