# Thesis profile: full factorial of the chapter 2 numerical choices over long resolution ladders, for a cluster.
#   snakemake --profile workflow/profiles/<cluster> --configfile config/thesis.yaml
# Expect on the order of 10^3 CPU hours (the cavity at nx = 200 to t = 20 dominates).
profile: thesis
threads_per_run: 4

validation:
  baseline: {method: sphmix}   # the sphmix method as each scene defines it (solver/scenes)
  reference_variant: baseline
  variants:
    baseline: {}
    # the thesis' own method (zeroth-order walls, cubic spline with anti-clumping (2.10.2), no shifting)
    thesis: {method: thesis, kernel: cubic_spline, viscosity: monaghan_signal}
    signal: {viscosity: monaghan_signal}
    summation_density: {density: summation}
    reinit_20: {reinit_every: 20}
  budget:
    variants: [baseline, signal, thesis]
  factorial:        # every combination is one more variant (duplicates of the baseline are dropped)
    kernel: [wendland_c2, cubic_spline]
    h_over_dp: [1.3, 1.5, 1.95]
    viscosity: [monaghan_signal, monaghan_gingold, cleary, morris]
  scenes:
    taylor_green:
      resolutions: [20, 30, 50, 80, 100, 200, 400]
      params: {re: 100, t_end: 1.0, jitter: 0.2}
    couette:
      resolutions: [10, 20, 40, 80, 160]
      params: {t_end: 0.5}
    poiseuille:
      resolutions: [10, 20, 40, 80, 160]
      params: {t_end: 0.5}
    lid_driven_cavity:
      resolutions: [25, 50, 100, 200]
      params: {re: 100, t_end: 20.0, cfl: 0.4}   # cfl 0.4: the energy residual below 1e-3 of KE

anticlump:   # Sec. 2.10 at a finer lattice
  nx: 100
  params: {method: thesis, kernel: cubic_spline, h_over_dp: 1.95, viscosity: monaghan_signal, re: 100, t_end: 1.0,
           rho0_ratio: 1.0}

reversibility:
  params: {nx: 100}
  n_steps: 5000

conservation:
  params: {nx: 100, t_end: 0.5}   # without shifting the inviscid lattice collapses into lines after t ~ 0.8

stability:
  base: {nx: 50, re: 100, t_end: 0.5}
  cases:
    sound_speed_40:
      description: stiff EOS, c = 40 U (16 times the pressure stiffness of c = 10 U)
      overrides: {sound_speed: 40}
      expect: ran
    h_over_dp_4:
      description: very wide kernel, h = 4 dp (about 200 neighbours)
      overrides: {h_over_dp: 4.0}
      expect: ran
    dt_above_cfl:
      description: fixed dt 10 times the Courant bound 0.4 h/c
      dt_over_cfl: 10
      overrides: {t_end: 0.5}   # long enough for a few of the oversized steps
      expect: stopped
    dt_above_cfl_2:
      description: fixed dt twice the Courant bound 0.4 h/c
      dt_over_cfl: 2
      overrides: {t_end: 0.5}
      expect: stopped
    re_1e6:
      description: nearly inviscid, Re = 1e6
      overrides: {re: 1.0e+6}
      expect: ran
    re_0.01:
      description: stiff viscous limit, Re = 0.01, default step budget
      overrides: {re: 0.01, nx: 50, t_end: 10}   # > 1e6 viscous steps
      expect: refused
    re_0.01_allow_stiff:
      description: the same stiff viscous case with allow_stiff and a short t_end
      overrides: {re: 0.01, nx: 50, t_end: 0.002, allow_stiff: true}
      expect: ran

scaling:   # Fig. 2.5 on a cluster: 700^2 on 1..36 ranks (1 thread each), weak at ~13,600 particles per rank
  n_steps: 50
  job_cores: 0      # a job reserves exactly ranks x threads cores (SLURM: tasks x cpus_per_task)
  strong:
    nx: 700
    runs: [{ranks: 1}, {ranks: 2}, {ranks: 4}, {ranks: 9}, {ranks: 16}, {ranks: 25}, {ranks: 36}]
  weak:
    nx_per_rank: 116.67   # P = 36: 700^2
    ranks: [1, 4, 9, 16, 25, 36]
  extrapolate_ranks: [49, 64, 100, 144]

decaying:   # thesis Ch. 5: 300^2, Re 1500, 12 seeds to t = 60; Fig. 5.7 ladder and Fig. 5.8 at h = 0.013
  method: thesis
  compare: {method: sphmix, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]}
  n: 300
  t_end: 60
  seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
  snapshot_every: 1.0
  snapshot_extra: [0.25, 0.5, 0.7, 1.5, 2.5, 3.5]
  figure_times: [0, 2, 5, 10, 25, 60]
  spectrum_times: [1, 5, 20, 40]
  accuracy_time: 31   # the thesis' t ~ 31 (Fig. 4.4)
  ranks: 4
  threads: 1
  convergence:
    seed: 0
    t_end: 60
    resolutions: [100, 150, 200, 300, 400]
    h_over_dp: [1.3, 1.4, 1.5, 1.95]    # n = 200, 215, 231, 300
    h: 0.013

same_field:   # Ch. 5 beyond the thesis at full scale: the reference at N = 160 (96 and 128 as checks), n up to 300
  re: 1500
  fields:
    thesis: {kind: thesis, n: 400, modes: 65, seed: 0}
    quiet: {kind: quiet, n: 201, degree: 4, seed: 0}
  spectral: {modes: 160, check_modes: [96, 128], cfl: 0.5, grid: 201}
  times: [0.5, 1, 2, 4]
  highlight: sphmix
  options:    # named SPH variants: decaying_box keys (each names every key it changes from the sphmix preset)
    thesis: {method: thesis}   # cubic spline + anti-clumping, zeroth-order walls, the signal viscosity (2.5.18)
    previous: {method: sphmix, kernel: cubic_spline, viscosity: monaghan_signal, shifting: 0.0,
               mean_density: free}   # the sphmix preset before this study
    wendland: {method: sphmix, viscosity: monaghan_signal, shifting: 0.0, mean_density: free}
    shifted: {method: sphmix, viscosity: monaghan_signal, mean_density: free}   # + shifting 20
    morris: {method: sphmix, mean_density: free}    # + Morris' viscosity (2.5.19)
    sphmix: {method: sphmix}   # the preset: Wendland C2, Morris, shifting 20, mean density fixed
    wide: {method: sphmix, h_over_dp: 2.3}
    wendland_c4: {method: sphmix, kernel: wendland_c4}
  runs:
    sphmix_n60: {field: thesis, n: 60, t_end: 4, option: sphmix}
    sphmix_n120: {field: thesis, n: 120, t_end: 4, option: sphmix}
    sphmix_n200: {field: thesis, n: 200, t_end: 4, option: sphmix}
    sphmix_n300: {field: thesis, n: 300, t_end: 4, option: sphmix}
    thesis_n60: {field: thesis, n: 60, t_end: 4, option: thesis}
    thesis_n120: {field: thesis, n: 120, t_end: 4, option: thesis}
    thesis_n200: {field: thesis, n: 200, t_end: 4, option: thesis}
    thesis_n300: {field: thesis, n: 300, t_end: 4, option: thesis}
    previous_n120: {field: thesis, n: 120, t_end: 2, option: previous}
    wendland_n120: {field: thesis, n: 120, t_end: 2, option: wendland}
    shifted_n120: {field: thesis, n: 120, t_end: 2, option: shifted}
    morris_n120: {field: thesis, n: 120, t_end: 2, option: morris}
    wide_n120: {field: thesis, n: 120, t_end: 2, option: wide}
    wendland_c4_n120: {field: thesis, n: 120, t_end: 2, option: wendland_c4}
    previous_n200: {field: thesis, n: 200, t_end: 2, option: previous}
    morris_n200: {field: thesis, n: 200, t_end: 2, option: morris}
    quiet_sphmix_n120: {field: quiet, n: 120, t_end: 4, option: sphmix}
    quiet_thesis_n120: {field: quiet, n: 120, t_end: 4, option: thesis}

forced:   # thesis Ch. 6: 300^2 to t = 375 walled (1.44 million steps, ~17 h on 2 threads here), periodic to 210
  method: thesis
  runs:
    main: {role: main, n: 300, t_end: 375}
    main_sphmix: {role: compare, n: 300, t_end: 375, method: sphmix}
    periodic: {role: periodic, n: 300, t_end: 210, overrides: {boundary: periodic}}
    # Sec. 6.3 at 300^2 (the main run is the base point; sweeps compare at their common end time)
    res1000: {role: sweep, n: 1000, t_end: 19.2, sweeps: [resolution], label: "1000²"}
    res300: {role: sweep, n: 300, t_end: 19.2, sweeps: [resolution], label: "300²"}
    hdp195: {role: sweep, n: 300, t_end: 60, sweeps: [h_over_dp, viscosity, smoothing, kernel, smoothing_length],
             overrides: {snapshot_accelerations: true},
             label: "h/Δp 1.95, Monaghan"}
    varh: {role: sweep, n: 300, t_end: 60, sweeps: [smoothing_length], label: "variable h",
           overrides: {smoothing_length: variable}}
    varh_omega: {role: sweep, n: 300, t_end: 60, sweeps: [smoothing_length], label: "variable h, Ω-corrected",
                 overrides: {smoothing_length: variable, omega_correction: true}}
    cubic: {role: sweep, n: 300, t_end: 50, sweeps: [kernel], label: "cubic spline", overrides: {kernel: cubic_spline}}
    tuned: {role: sweep, n: 300, t_end: 50, sweeps: [kernel], label: "modified cubic (q0 = 0.5)",
            overrides: {kernel: generalised_cubic, q0: 0.5, dt_factor: 50}}   # the ledger closes (config.yaml)
    cubic_nu3: {role: sweep, n: 300, t_end: 50, sweeps: [kernel], label: "cubic spline, ν = 3e-4",
                overrides: {kernel: cubic_spline, nu: 3.0e-4}}
    hdp13: {role: sweep, n: 300, t_end: 60, sweeps: [h_over_dp], label: "h/Δp 1.3", overrides: {h_over_dp: 1.3}}
    hdp4: {role: sweep, n: 300, t_end: 60, sweeps: [h_over_dp], label: "h/Δp 4.0",
           overrides: {h_over_dp: 4.0, wall_layers: 8, snapshot_accelerations: true}}   # Fig. 6.19: P_v
    cleary: {role: sweep, n: 300, t_end: 60, sweeps: [viscosity], label: "Cleary (literal)",
             overrides: {viscosity: cleary_literal}}
    morris: {role: sweep, n: 300, t_end: 60, sweeps: [viscosity], label: "Morris", overrides: {viscosity: morris}}
    c10: {role: sweep, n: 300, t_end: 60, sweeps: [sound_speed], label: "c = 10 v_m", overrides: {dt_factor: 100}}
    c20: {role: sweep, n: 300, t_end: 60, sweeps: [sound_speed], label: "c = 20 v_m",
          overrides: {dt_factor: 100, sound_speed: 20}}
    c40: {role: sweep, n: 300, t_end: 60, sweeps: [sound_speed], label: "c = 40 v_m",
          overrides: {dt_factor: 100, sound_speed: 40}}
    smooth_none: {role: sweep, n: 150, t_end: 10, sweeps: [smoothing], label: "150², τ = 1, ν = 3e-4, no smoothing",
                  overrides: {forcing_tau: 1.0, nu: 3.0e-4, rho0_ratio: 1.0, forcing_length: half_width}}
    smooth_inviscid: {role: sweep, n: 150, t_end: 10, sweeps: [smoothing], label: "150², τ = 1, ν = 0, smoothing",
                      overrides: {forcing_tau: 1.0, viscosity: none, rho0_ratio: 1.0, reinit_every: 50,
                                  forcing_length: half_width}}
    smooth_both: {role: sweep, n: 150, t_end: 10, sweeps: [smoothing], label: "150², τ = 1, ν = 3e-4, smoothing",
                  overrides: {forcing_tau: 1.0, nu: 3.0e-4, rho0_ratio: 1.0, reinit_every: 50,
                              forcing_length: half_width}}
    smooth_main: {role: sweep, n: 300, t_end: 60, sweeps: [smoothing], label: "300², smoothing every 50 steps",
                  overrides: {reinit_every: 50}}
  snapshot_every: 2.0       # snapshots stream to a spool beside the checkpoint (190 of 94,864 particles ~ 0.9 GB)
  snapshot_extra: [0.2, 3.3, 47.3, 125.6]
  window: [20, 50]
  cascade_window: [10, 30]
  spectrum_times: [0.2, 3.3, 47.3, 125.6]
  spectrum_average: 8.0
  structure_time: 47.3
  figure_times: [0.5, 3, 15, 30, 70, 100, 375]
  spinning:   # Sec. 6.6 to t~ = 10 oscillations (the thesis gives no resolution; 300^2 as the rest of chapter 6)
    runs:
      spin: {n: 300, t_end: 62.8319}
      spin_sphmix: {n: 300, t_end: 62.8319, method: sphmix}
    snapshot_every: 0.5
    window: [9, 10]
    figure_times: [0.5, 1, 2, 4, 7, 10]

kernels:   # thesis Ch. 7: the forced box at 300^2 (the Wendland, cubic, tuned, h/dp 1.3 and 4 runs are forced.runs')
  method: thesis
  runs:
    cubic_noac: {n: 300, t_end: 50, overrides: {kernel: cubic_spline, anticlump: 0.0}}
    q075: {n: 300, t_end: 50, overrides: {kernel: generalised_cubic, q0: 0.75, dt_factor: 50}}
    q150: {n: 300, t_end: 50, overrides: {kernel: generalised_cubic, q0: 1.5}}
    cubic_hdp13: {n: 300, t_end: 50,
                  overrides: {kernel: cubic_spline, anticlump: 0.0, h_over_dp: 1.3}}
    cubic_tensile: {n: 300, t_end: 50,
                    overrides: {kernel: cubic_spline, anticlump: 0.0, h_over_dp: 1.4625}}
    wendland_c4: {n: 300, t_end: 50, overrides: {kernel: wendland_c4}}
    wendland_c6: {n: 300, t_end: 50, overrides: {kernel: wendland_c6}}
    quintic: {n: 300, t_end: 50, overrides: {kernel: quintic_spline}}
    quintic_h13: {n: 300, t_end: 50, overrides: {kernel: quintic_spline, h_over_dp: 1.3}}
  use:
    fig_7_1: cubic_noac
    fig_7_3: [tuned, q075, cubic_noac, q150]
    fig_7_4: tuned
    fig_7_6: hdp195
    fig_7_7: [cubic_noac, tuned, hdp195]
    fig_7_9: [cubic_hdp13, hdp4]
    anticlump: [cubic_noac, cubic]
    tensile: [cubic_tensile, hdp195]
    beyond: [hdp195, wendland_c4, wendland_c6, quintic, quintic_h13]
  from_time: 20
  pairs: 90000
  bench: {n: 300, steps: 10, rounds: 5}

mixer:   # thesis Ch. 3 in full: 160 across to 5000 s (about 41 revolutions), resolutions 240 and 400, mu 0.05
  method: thesis
  runs:
    co: {role: main, n_across: 160, t_end: 5000, label: "160 across"}
    counter: {role: counter, n_across: 160, t_end: 245, overrides: {rotation: counter}}
    res240: {role: resolution, n_across: 240, t_end: 160, label: "240 across"}
    res400: {role: resolution, n_across: 400, t_end: 160, label: "400 across"}
    mu05: {role: viscosity, n_across: 160, t_end: 160, label: "μ = 0.05 Pa s", overrides: {mu: 0.05, sound_speed: 95}}
    co_sphmix: {role: compare, n_across: 160, t_end: 500, method: sphmix, label: "sphmix method"}
    # the thesis' method with the fixed-layer walls instead of boundary-force particles (the walls alone compared)
    co_layers: {role: compare, n_across: 160, t_end: 500, label: "fixed-layer walls", overrides: {boundary: layers}}
  snapshot_every: 10
