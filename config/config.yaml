# Default profile: every study at laptop scale (68 minutes with `snakemake --cores 2` on 2 cores from a fresh clone,
# README's timings; budget 75). Keys and defaults: workflow/schemas/config.schema.yaml; solver keys: docs/interfaces.md.
# A --configfile replaces this file rather than merging with it (see Snakefile).
profile: default
threads_per_run: 1
ranks_per_run: 1          # MPI ranks of every simulate job (1 = no launcher)
mpiexec: "mpiexec --oversubscribe --allow-run-as-root"   # the `mpi` resource; SLURM profile: srun

targets:
  taylor_green_decay_rel: 0.03   # TG kinetic-energy decay rate within 3% ...
  taylor_green_nx: 80            # ... at nx = 80, Re = 100 (issue 8)
  taylor_green_re: 100
  profile_rel: 0.02              # Couette / Poiseuille transient profiles: L2 within 2% of the peak speed
  cavity_rel: 0.05               # cavity centrelines within 5% of Ghia et al. (1982), Re = 100
  cavity_re: 100
  scaling_speedup_2ranks: 1.7    # 2 ranks at least 1.7x faster per step than 1 rank ...
  scaling_ghost_fraction: 0.15   # ... and ghost exchange + migration under 15% of the loop ...
  scaling_nx: 700                # ... at 700^2
  energy_residual_rel: 1.0e-3    # every run: max |energy_residual| below 1e-3 of its max kinetic energy
  non_physical_rel: 0.01         # every run: shifting + density-fix work below 1 % of the same scale

validation:
  # the sphmix method as each scene defines it (solver/scenes: first-order walls, Wendland C2 at h/dp 1.95, Morris'
  # viscosity, shifting on Taylor-Green)
  baseline: {method: sphmix}
  reference_variant: baseline
  variants:
    baseline: {}
    # the thesis' own method: zeroth-order walls, cubic spline with anti-clumping (2.10.2), no shifting, the
    # signal viscosity (2.5.18) mapped to nu by the continuum integral
    thesis: {method: thesis, kernel: cubic_spline, viscosity: monaghan_signal}
    signal: {viscosity: monaghan_signal}   # sphmix with the thesis' viscosity form
    cubic_spline: {kernel: cubic_spline}
    h1.3: {h_over_dp: 1.3}
  budget:
    variants: [baseline, signal, thesis]   # Taylor-Green error budget
  scenes:
    taylor_green:
      resolutions: [20, 30, 50, 80]
      params: {re: 100, t_end: 1.0, jitter: 0.2}   # jitter: a lattice perturbed by +-0.1 dp (seeded)
    couette:
      resolutions: [10, 20, 30, 40]
      params: {t_end: 0.5}   # snapshots at Morris et al.'s 0.0225, 0.045, 0.1125, 0.225 s (scene default)
    poiseuille:
      resolutions: [10, 20, 30, 40]
      params: {t_end: 0.5}   # snapshots at Morris et al.'s 0.0225, 0.045, 0.1125, 0.225 s (scene default)
    lid_driven_cavity:
      resolutions: [20, 30, 50]
      variants: [baseline, thesis]
      # t_end 10 keeps the budget (the scene default 20 is closer to steady); cfl 0.4 (half the default step) keeps
      # the energy residual of this driven flow, second order in dt and growing with t, below 1e-3 of its KE
      params: {re: 100, t_end: 10.0, cfl: 0.4}

anticlump:   # Sec. 2.10: which anti-clumping form prevents clumping (Taylor-Green, half the domain under tension)
  nx: 40
  params: {method: thesis, kernel: cubic_spline, h_over_dp: 1.95, viscosity: monaghan_signal, re: 100, t_end: 1.0,
           rho0_ratio: 1.0}
  cases:
    none: {anticlump: 0.0}
    thesis: {anticlump: 0.01, anticlump_form: thesis}                            # (2.10.2) as printed
    monaghan: {anticlump: 0.01, anticlump_form: monaghan, anticlump_tension: 0.2}  # Monaghan (2000)
  reference_case: none
  close_distance: 0.5

reversibility:
  params: {nx: 30}
  dt: 0            # 0 = 0.2 h/c
  n_steps: 500

conservation:
  params: {nx: 30, t_end: 0.5}   # without shifting the inviscid lattice collapses into lines after t ~ 0.8

stability:
  base: {nx: 20, re: 100, t_end: 0.1}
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
    re_1e6:
      description: nearly inviscid, Re = 1e6 (nu = 1e-6)
      overrides: {re: 1.0e+6}
      expect: ran
    re_0.01:
      description: stiff viscous limit, Re = 0.01 (viscous dt = 0.125 h^2/nu), default step budget
      overrides: {re: 0.01, nx: 50, t_end: 10}   # > 1e6 viscous steps
      expect: refused
    re_0.01_allow_stiff:
      description: the same stiff viscous case with allow_stiff and a short t_end, so it runs
      overrides: {re: 0.01, nx: 50, t_end: 0.002, allow_stiff: true}
      expect: ran

scaling:   # thesis Sec. 2.12, Fig. 2.5; about 2 minutes on 2 cores (4 runs of 30 steps, ping-pong)
  params: {re: 100, n_snapshots: 1, diag_every: 1000, checkpoint_interval: 0}
  n_steps: 30
  dt: 0              # half the smaller of 0.4 h/c and 0.125 h^2/nu
  job_cores: 2       # every timing job has both cores to itself
  strong:
    nx: 700
    runs: [{ranks: 1, threads: 1}, {ranks: 1, threads: 2}, {ranks: 2, threads: 1}]
  weak:
    nx_per_rank: 495   # P = 1: 495^2; P = 2: 700^2 (the strong 2-rank run)
    ranks: [1, 2]
    threads: 1
  extrapolate_ranks: [4, 9, 16, 25, 36, 64]

report:
  title: "sphmix: Turbulence and Viscous Mixing using SPH, regenerated"

decaying:   # thesis Ch. 5 at laptop scale: 40^2 instead of 300^2, t_end 30 instead of 60, 12 seeds as the thesis (2 with
  # the sphmix method); 40^2, 2 sphmix seeds and the convergence runs n <= 56 to t = 10 keep chapter 5 with the
  # same-field study below within its share of the 75 minutes (at 48^2: 2350 job-seconds; the workstation profile
  # runs the ensemble at 48^2)
  method: thesis      # the ensemble, its figures and the convergence runs use the thesis' own method ...
  compare:            # ... and an ensemble with the sphmix method stands beside it in the comparison table
    method: sphmix
    seeds: [0, 1]
  n: 40
  t_end: 30
  seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
  snapshot_every: 1.0
  snapshot_extra: [0.25, 0.5, 0.7, 1.5, 2.5, 3.5]
  figure_times: [0, 2, 5, 10, 20, 30]
  spectrum_times: [1, 5, 20]
  accuracy_time: 31   # the forced periodic run's positions at t ~ 31 (Figs. 4.4-4.5), as the thesis
  ranks: 1
  threads: 1
  convergence:
    seed: 0
    t_end: 10
    cfl: 0.4          # half the scene's step: the coarse runs' energy residual (second order in dt) stays < 1e-3
    resolutions: [24, 32, 40, 56]   # Fig. 5.7 at h/dp = 1.95 (80 costs 290 CPU-s at cfl 0.4; the thesis profile runs it)
    h_over_dp: [1.3, 1.4, 1.5, 1.95]    # Fig. 5.8 at h = 0.0696 (= 1.95 x 2 / 56): n = 37, 40, 43, 56
    h: 0.069643

same_field:   # Ch. 5 beyond the thesis: SPH and a spectral solver (solver/spectral.py) from one initial field
  re: 1500
  fields:     # `sphmix field` options; thesis: the seed's field (5.2.1)-(5.2.5) on a 400^2 lattice plus the walls
    thesis: {kind: thesis, n: 400, modes: 65, seed: 0}
    quiet: {kind: quiet, n: 201, degree: 4, seed: 0}     # analytic, divergence-free, no slip at t = 0
  spectral: {modes: 96, check_modes: [64], cfl: 0.5, grid: 129}   # N = 96 is within 0.3 % of N = 160 at t = 1
  times: [0.5, 1, 2, 4]      # errors at these times (and the snapshots)
  highlight: sphmix          # the option whose resolutions the figures draw against the spectral curve
  options:    # named SPH variants: decaying_box keys (each names every key it changes from the sphmix preset)
    thesis: {method: thesis}   # cubic spline + anti-clumping, zeroth-order walls, the signal viscosity (2.5.18)
    previous: {method: sphmix, kernel: cubic_spline, viscosity: monaghan_signal, shifting: 0.0,
               mean_density: free}   # the sphmix preset before this study
    wendland: {method: sphmix, viscosity: monaghan_signal, shifting: 0.0, mean_density: free}
    shifted: {method: sphmix, viscosity: monaghan_signal, mean_density: free}   # + shifting 20
    morris: {method: sphmix, mean_density: free}    # + Morris' viscosity (2.5.19)
    sphmix: {method: sphmix}   # the preset: Wendland C2, Morris, shifting 17 (density by the kernel-sum change)
    wide: {method: sphmix, h_over_dp: 2.3}
    wendland_c4: {method: sphmix, kernel: wendland_c4}
  runs:
    sphmix_n40: {field: thesis, n: 40, t_end: 4, option: sphmix}
    sphmix_n48: {field: thesis, n: 48, t_end: 4, option: sphmix}
    sphmix_n60: {field: thesis, n: 60, t_end: 4, option: sphmix}
    sphmix_n120: {field: thesis, n: 120, t_end: 2, option: sphmix}   # to t = 2 (the targets' times; workstation: 4)
    thesis_n60: {field: thesis, n: 60, t_end: 4, option: thesis}
    thesis_n120: {field: thesis, n: 120, t_end: 1, option: thesis}
    previous_n60: {field: thesis, n: 60, t_end: 1, option: previous}
    wendland_n60: {field: thesis, n: 60, t_end: 1, option: wendland}
    shifted_n60: {field: thesis, n: 60, t_end: 1, option: shifted}
    morris_n60: {field: thesis, n: 60, t_end: 1, option: morris}
    wide_n60: {field: thesis, n: 60, t_end: 1, option: wide}
    wendland_c4_n60: {field: thesis, n: 60, t_end: 1, option: wendland_c4}
    quiet_sphmix_n60: {field: quiet, n: 60, t_end: 2, option: sphmix}
    quiet_thesis_n60: {field: quiet, n: 60, t_end: 2, option: thesis}

forced:   # thesis Ch. 6 at laptop scale: 96^2 instead of 300^2, t_end 60 instead of 375 (periodic 50 instead of ~210);
          # the forcing is our width reading of (6.1.10) (the scene default; forcing_length: half_width is the literal one)
  method: thesis
  runs:
    main: {role: main, n: 96, t_end: 60, sweeps: [resolution], label: "96²"}   # Figs. 6.3-6.11, Table 6.1
    # the sphmix method beside base64 (64^2 to t = 30, like for like; the workstation profile: 96^2 to t = 60 beside main)
    main_sphmix: {role: compare, n: 64, t_end: 30, method: sphmix}
    # Sec. 6.5, Table 6.1 at 80^2 (the workstation profile: 96^2, as the main run)
    periodic: {role: periodic, n: 80, t_end: 50, overrides: {boundary: periodic}}
    # Sec. 6.3 sweeps at 64^2 (thesis 300^2); the base point serves three of them
    base64: {role: sweep, n: 64, t_end: 30, sweeps: [resolution, h_over_dp, viscosity, smoothing, kernel,
                                                      smoothing_length],
             overrides: {snapshot_accelerations: true},
             label: "64², h/Δp 1.95, Monaghan"}
    # res48 is also the sound-speed sweep's time-step pair with c10 (the same c at four times the step); 128^2 and
    # 192^2 are the workstation profile's
    res48: {role: sweep, n: 48, t_end: 15, sweeps: [resolution, sound_speed], label: "48²"}
    hdp13: {role: sweep, n: 64, t_end: 30, sweeps: [h_over_dp], label: "h/Δp 1.3", overrides: {h_over_dp: 1.3}}
    hdp4: {role: sweep, n: 64, t_end: 30, sweeps: [h_over_dp], label: "h/Δp 4.0",
           overrides: {h_over_dp: 4.0, wall_layers: 8, snapshot_accelerations: true}}   # Fig. 6.19: P_v
    cleary: {role: sweep, n: 64, t_end: 30, sweeps: [viscosity], label: "Cleary (literal)",
             overrides: {viscosity: cleary_literal}}
    morris: {role: sweep, n: 64, t_end: 30, sweeps: [viscosity], label: "Morris", overrides: {viscosity: morris}}
    # at 48^2 to t = 10 (E has levelled off by t ~ 5; 3 x 80 CPU-s at four times the thesis' step; the workstation
    # profile: 64^2 to t = 15 beside base64)
    c10: {role: sweep, n: 48, t_end: 10, sweeps: [sound_speed], label: "c = 10 v_m", overrides: {dt_factor: 100}}
    c20: {role: sweep, n: 48, t_end: 10, sweeps: [sound_speed], label: "c = 20 v_m",
          overrides: {dt_factor: 100, sound_speed: 20}}
    c40: {role: sweep, n: 48, t_end: 10, sweeps: [sound_speed], label: "c = 40 v_m",
          overrides: {dt_factor: 100, sound_speed: 40}}
    # Table 6.1's other kernels beside base64 (Wendland), with the thesis method's anti-clumping for the cubic
    # spline; nu = 3e-4 is the viscosity with which the thesis' cubic row adds up (the text states 5e-4)
    cubic: {role: sweep, n: 64, t_end: 30, sweeps: [kernel], label: "cubic spline", overrides: {kernel: cubic_spline}}
    # the modified cubic's steep inner part needs half the thesis' dt for the ledger to close (32^2 to t = 6: the
    # residual is 1.3 % of the forcing input at dt = h/(25 v_m), 0.16 % at h/(50 v_m); Wendland 0.05 % / 0.01 %)
    tuned: {role: sweep, n: 64, t_end: 30, sweeps: [kernel], label: "modified cubic (q0 = 0.5)",
            overrides: {kernel: generalised_cubic, q0: 0.5, dt_factor: 50}}
    cubic_nu3: {role: sweep, n: 64, t_end: 30, sweeps: [kernel], label: "cubic spline, ν = 3e-4",
                overrides: {kernel: cubic_spline, nu: 3.0e-4}}
    # Sec. 6.3.5: variable h (2.8.1) beside base64's constant h, to t = 30 (thesis 300^2 to t = 60)
    varh: {role: sweep, n: 64, t_end: 30, sweeps: [smoothing_length], label: "variable h",
           overrides: {smoothing_length: variable}}
    # Sec. 6.3.4 density smoothing: the 150^2, tau = 1, rho0 = rho, nu = 3e-4 runs "for the first few seconds" (at
    # 48^2 to t = 4; without a background pressure and with tau = 1 they run close to the 10 % density guard (at
    # half the dt one of them crosses it) and their ledger closes to 0.2-0.25 % of the forcing input), and the main
    # parameters with the Shepard re-initialisation every 50 steps (beside base64). The tau = 1 runs keep the literal
    # forcing (half_width, a deviation the report names): at the width reading they cross the density guard by
    # t ~ 0.6, and the literal one's kinetic energy (1300-1600) already exceeds the thesis' ~1000
    smooth_none: {role: sweep, n: 48, t_end: 4, sweeps: [smoothing], label: "τ = 1, ν = 3e-4, no smoothing",
                  overrides: {forcing_tau: 1.0, nu: 3.0e-4, rho0_ratio: 1.0, forcing_length: half_width}}
    smooth_inviscid: {role: sweep, n: 48, t_end: 4, sweeps: [smoothing], label: "τ = 1, ν = 0, smoothing / 50 steps",
                      overrides: {forcing_tau: 1.0, viscosity: none, rho0_ratio: 1.0, reinit_every: 50,
                                  forcing_length: half_width}}
    smooth_both: {role: sweep, n: 48, t_end: 4, sweeps: [smoothing], label: "τ = 1, ν = 3e-4, smoothing / 50 steps",
                  overrides: {forcing_tau: 1.0, nu: 3.0e-4, rho0_ratio: 1.0, reinit_every: 50,
                              forcing_length: half_width}}
    smooth_main: {role: sweep, n: 64, t_end: 30, sweeps: [smoothing], label: "main parameters, smoothing / 50 steps",
                  overrides: {reinit_every: 50}}
  snapshot_every: 1.0
  snapshot_extra: [0.2, 3.3]
  window: [20, 50]          # Table 6.1's window
  cascade_window: [10, 30]
  spectrum_times: [0.2, 3.3, 47.3]
  spectrum_average: 8.0     # 6.3 turnover times of T = 1.27
  structure_time: 47.3
  figure_times: [0.5, 3, 15, 30, 60]
  spinning:   # Sec. 6.6, the oscillating box at 64^2 to t~ = 4 oscillations (thesis: resolution not given, t~ ~ 10;
    # the workstation profile: 200^2)
    runs:
      spin: {n: 64, t_end: 25.1327}
      spin_sphmix: {n: 64, t_end: 25.1327, method: sphmix}
    snapshot_every: 0.5
    window: [1, 4]
    figure_times: [0.5, 1, 2, 3, 4]

kernels:   # thesis Ch. 7 on the forced box of Ch. 6 at 64^2 to t = 30 (thesis 300^2): its own runs and Ch. 6's by name
  method: thesis
  runs:
    # the thesis' Ch. 7 runs have no anti-clumping (Sec. 7.2); q0 = 0.5 and the Wendland kernel are Ch. 6's tuned
    # and base64 runs; q0 = 0.75 has a steep inner part like q0 = 0.5, so the same halved dt (config forced.runs).
    # The runs only R_rho needs end at t = 15 (R_rho from t = 10, E has levelled off by t ~ 5; no nu_eff, whose
    # window is 20-30 here)
    cubic_noac: {n: 64, t_end: 30, overrides: {kernel: cubic_spline, anticlump: 0.0}}
    q075: {n: 64, t_end: 15, overrides: {kernel: generalised_cubic, q0: 0.75, dt_factor: 50}}
    q150: {n: 64, t_end: 15, overrides: {kernel: generalised_cubic, q0: 1.5}}
    cubic_hdp13: {n: 64, t_end: 15,
                  overrides: {kernel: cubic_spline, anticlump: 0.0, h_over_dp: 1.3}}
    # Sec. 7.4: q_m h/dp of the cubic (q_m = 2/3) at h/dp 1.4625 equals the Wendland's (q_m = 1/2) at 1.95
    cubic_tensile: {n: 64, t_end: 15,
                    overrides: {kernel: cubic_spline, anticlump: 0.0, h_over_dp: 1.4625}}
    # beyond the thesis (Sec. 7.3 suggests the higher Wendland orders). R_rho only, to t = 15 (their nu_eff needs
    # the window 20-30: the workstation profile runs them to t = 30, and the quintic spline, which reaches 3h)
    wendland_c4: {n: 64, t_end: 15, overrides: {kernel: wendland_c4}}
    wendland_c6: {n: 64, t_end: 15, overrides: {kernel: wendland_c6}}
  use:
    fig_7_1: cubic_noac
    fig_7_3: [tuned, q075, cubic_noac, q150]
    fig_7_4: tuned
    fig_7_6: base64
    fig_7_7: [cubic_noac, tuned, base64]
    fig_7_9: [cubic_hdp13, hdp4]
    anticlump: [cubic_noac, cubic]
    tensile: [cubic_tensile, base64]
    beyond: [base64, wendland_c4, wendland_c6]
  from_time: 10      # R_rho pools the snapshots of 10 <= t <= t_end
  pairs: 90000       # as Fig. 7.2
  bench: {n: 64, steps: 20, rounds: 5}

mixer:   # thesis Ch. 3, the twin-cam mixer (scene twin_cam, mm and s): 160 across as the thesis, shorter runs (main run
  # 400 s instead of 5000, the long run coarser; resolution 200 across instead of 240 and 400): 29 CPU-minutes,
  # 14 min 44 s with --cores 2 from a fresh clone
  method: thesis
  runs:
    co: {role: main, n_across: 160, t_end: 400, label: "160 across"}          # Figs. 3.4, 3.5, 3.7, 3.8, 3.10-3.12
    counter: {role: counter, n_across: 160, t_end: 245, overrides: {rotation: counter}}   # Fig. 3.9
    res200: {role: resolution, n_across: 200, t_end: 160, label: "200 across"}   # Fig. 3.6 (thesis 240 and 400)
    # Fig. 3.12 beyond the main run (thesis 5000 s); at 80 across the cams' 4 mm closest approach is 2.7 spacings and squeezes
    # the fluid there past the 10 % density guard by t ~ 900 s
    long: {role: long, n_across: 100, t_end: 1000, label: "100 across"}
    # Sec. 3.5.1's viscosity check at 80 across (mu = 0.05 needs 10x the viscous steps and a faster sound speed:
    # its viscous pressure is 10x, so c0 ~ sqrt(10) x)
    mu005: {role: viscosity, n_across: 80, t_end: 160, label: "μ = 0.005 Pa s"}
    mu05: {role: viscosity, n_across: 80, t_end: 160, label: "μ = 0.05 Pa s", overrides: {mu: 0.05, sound_speed: 95}}
    co_sphmix: {role: compare, n_across: 160, t_end: 160, method: sphmix, label: "sphmix method"}
    # the c0 pairs of the viscosity runs: the Stokes comparison reads their first period (mixer.reference), and to
    # 160 s, as the viscosity runs, they join the verdict table's 0-160 s window (the verdicts under c0 and walls)
    mu005_c60: {role: transport, n_across: 80, t_end: 160, overrides: {sound_speed: 60}}
    mu05_c190: {role: transport, n_across: 80, t_end: 160, overrides: {mu: 0.05, sound_speed: 190}}
    # the sound-speed ladder: how far c0 must rise before doubling it moves particles < 2 % of their displacement
    mu005_c120: {role: transport, n_across: 80, t_end: 40, overrides: {sound_speed: 120}}
    mu005_c240: {role: transport, n_across: 80, t_end: 40, overrides: {sound_speed: 240}}
    # the same ladder with fixed-layer walls, whose force does not scale with c0^2 as the boundary force's beta does
    mu005_layers_c60: {role: transport, n_across: 80, t_end: 160, overrides: {boundary: layers, sound_speed: 60}}
    mu005_layers_c120: {role: transport, n_across: 80, t_end: 40, overrides: {boundary: layers, sound_speed: 120}}
    mu005_layers: {role: transport, n_across: 80, t_end: 160, overrides: {boundary: layers}}
  reference:   # the quasi-static Stokes flow (analysis.stokes) beside the SPH transport, particle by particle
    enabled: true
    runs: [mu005, mu005_c60, mu005_c120, mu005_c240, mu05, mu05_c190, mu005_layers, mu005_layers_c60,
           mu005_layers_c120]
    pairs: [[mu005_c60, mu005], [mu005_c120, mu005_c60], [mu005_c240, mu005_c120], [mu05_c190, mu05], [mu05, mu005],
            [mu005_layers, mu005], [mu005_layers_c60, mu005_layers], [mu005_layers_c120, mu005_layers_c60]]
  snapshot_every: 10
  map_time: 400      # Figs. 3.10-3.11's M maps at 400 s (thesis 500 s): the main run ends there
