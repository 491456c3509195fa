# Smoke profile (CI): the whole DAG at toy size (3 minutes on 2 cores from a fresh clone, most of it compiling). The numbers it produces
# are NOT converged and the report will say that targets fail; the point is that every rule runs.
#   snakemake --cores 2 --configfile config/smoke.yaml
profile: smoke
threads_per_run: 1
jit: serial   # its toy runs are mostly numba compiling: serial loops compile in half the time (solver/jit.py)

validation:
  baseline: {method: sphmix}   # the sphmix method as each scene defines it (solver/scenes)
  variants:
    baseline: {}
    thesis: {method: thesis, kernel: cubic_spline, viscosity: monaghan_signal}
    signal: {viscosity: monaghan_signal}
  budget:
    variants: [baseline, signal, thesis]
  scenes:
    taylor_green:
      resolutions: [12, 16]
      variant_resolutions: {signal: [16]}
      params: {re: 100, t_end: 0.1, jitter: 0.2}
    couette:
      resolutions: [6, 8]
      variants: [baseline, thesis]
      params: {t_end: 0.05, snapshot_times: [0.0225, 0.045]}
    poiseuille:
      resolutions: [6, 8]
      variants: [baseline, thesis]
      params: {t_end: 0.05, snapshot_times: [0.0225, 0.045]}
    lid_driven_cavity:
      resolutions: [10, 12]
      variants: [baseline, thesis]
      params: {re: 100, t_end: 0.2}

anticlump:   # toy size: 16^2 to t = 0.2
  nx: 16
  params: {method: thesis, kernel: cubic_spline, h_over_dp: 1.95, viscosity: monaghan_signal, re: 100, t_end: 0.2,
           rho0_ratio: 1.0}

reversibility:
  params: {nx: 12}
  n_steps: 20

conservation:
  params: {nx: 12, t_end: 0.1}

stability:
  base: {nx: 12, re: 100, t_end: 0.02}
  cases:
    sound_speed_40:
      description: stiff EOS, c = 40 U
      overrides: {sound_speed: 40}
      expect: ran
    h_over_dp_4:
      description: very wide kernel, h = 4 dp (nx = 20 is the smallest periodic box that holds it)
      overrides: {h_over_dp: 4.0, nx: 20}
      expect: ran
    dt_above_cfl:
      description: fixed dt 10 times the Courant bound 0.4 h/c
      dt_over_cfl: 10
      overrides: {t_end: 0.5}   # long enough for a few of the oversized steps
      expect: stopped
    re_1e6:
      description: nearly inviscid, Re = 1e6
      overrides: {re: 1.0e+6}
      expect: ran
    re_0.01:
      description: stiff viscous limit, Re = 0.01, default step budget
      overrides: {re: 0.01, nx: 20, t_end: 20}   # > 1e6 viscous steps
      expect: refused
    re_0.01_allow_stiff:
      description: the same stiff viscous case with allow_stiff and a short t_end
      overrides: {re: 0.01, nx: 20, t_end: 0.002, allow_stiff: true}
      expect: ran

scaling:   # toy size: 60^2, 5 steps (the median skips the first two)
  n_steps: 5
  job_cores: 2
  strong:
    nx: 60
    runs: [{ranks: 1, threads: 1}, {ranks: 1, threads: 2}, {ranks: 2, threads: 1}]
  weak:
    nx_per_rank: 42.43   # P = 1: 42^2; P = 2: 60^2 (the strong 2-rank run)
    ranks: [1, 2]
  extrapolate_ranks: [4, 16]
  pingpong: {sizes: [8, 65536, 1048576], repeats: 50}

decaying:   # toy size: one seed at 20^2 to t = 0.5 per preset, two resolutions and two h/dp
  method: thesis
  compare: {method: sphmix, seeds: [0]}
  n: 20
  t_end: 0.5
  seeds: [0]
  snapshot_every: 0.25
  snapshot_extra: []
  figure_times: [0, 0.25, 0.5]
  spectrum_times: [0.25, 0.5]
  accuracy_time: 0.5
  convergence:
    seed: 0
    t_end: 0.5
    resolutions: [16, 20]
    h_over_dp: [1.3, 1.95]
    h: 0.195          # n = 13 and 20 (the n = 20 run is the ensemble run itself)

same_field:   # toy size: one small thesis field, a 24-mode spectral reference (16 as the check), two 16^2 SPH runs
  re: 1500
  fields:
    thesis: {kind: thesis, n: 40, modes: 8, seed: 0}
  spectral: {modes: 24, check_modes: [16], cfl: 0.5, grid: 33}
  times: [0.1, 0.2]
  highlight: sphmix
  options:
    thesis: {method: thesis}
    sphmix: {method: sphmix}
  runs:
    sphmix_n16: {field: thesis, n: 16, t_end: 0.2, option: sphmix}
    sphmix_n20: {field: thesis, n: 20, t_end: 0.2, option: sphmix}
    thesis_n16: {field: thesis, n: 16, t_end: 0.2, option: thesis}

forced:   # toy size: 16^2 to t = 0.6 (walls, the other preset, periodic)
  method: thesis
  runs:
    main: {role: main, n: 16, t_end: 0.6}
    main_sphmix: {role: compare, n: 16, t_end: 0.6, method: sphmix}
    periodic: {role: periodic, n: 16, t_end: 0.6, overrides: {boundary: periodic}}
    base: {role: sweep, n: 12, t_end: 0.3,
           sweeps: [resolution, h_over_dp, viscosity, sound_speed, smoothing, kernel, smoothing_length]}
    res16: {role: sweep, n: 16, t_end: 0.3, sweeps: [resolution]}
    hdp4: {role: sweep, n: 12, t_end: 0.3, sweeps: [h_over_dp],
           overrides: {h_over_dp: 4.0, wall_layers: 8, snapshot_accelerations: true}}
    morris: {role: sweep, n: 12, t_end: 0.3, sweeps: [viscosity], overrides: {viscosity: morris}}
    c20: {role: sweep, n: 12, t_end: 0.3, sweeps: [sound_speed], overrides: {sound_speed: 20, dt_factor: 100}}
    smooth: {role: sweep, n: 12, t_end: 0.3, sweeps: [smoothing], overrides: {reinit_every: 5}}
    cubic: {role: sweep, n: 12, t_end: 0.3, sweeps: [kernel], overrides: {kernel: cubic_spline}}
    varh: {role: sweep, n: 12, t_end: 0.3, sweeps: [smoothing_length],
           overrides: {smoothing_length: variable, omega_correction: true}}
  snapshot_every: 0.2
  snapshot_extra: []
  window: [0.2, 0.6]
  cascade_window: [0.2, 0.6]
  spectrum_times: [0.2, 0.6]
  spectrum_average: 0.2
  structure_time: 0.6
  pressure_time: 0.4
  tracks: {start: 0.2, end: 0.6, interval: 0.02, pairs: 2000}
  figure_times: [0.2, 0.6]
  spinning:   # one tiny oscillating box through every rule
    runs:
      spin: {n: 16, t_end: 1.0}
    snapshot_every: 0.25
    window: [0, 0.2]
    figure_times: [0.08, 0.16]

kernels:   # toy size: two of the chapter's own runs, the rest mapped onto the chapter-6 toy runs
  runs:
    q150: {n: 12, t_end: 0.3, overrides: {kernel: generalised_cubic, q0: 1.5}}
    quintic: {n: 12, t_end: 0.3, overrides: {kernel: quintic_spline}}
  use:
    fig_7_1: cubic
    fig_7_3: [cubic, q150]
    fig_7_4: q150
    fig_7_6: base
    fig_7_7: [cubic, base]
    fig_7_9: [cubic, hdp4]
    anticlump: [cubic, base]
    tensile: [cubic, base]
    beyond: [base, quintic]
  from_time: 0.1
  pairs: 2000
  bench: {n: 12, steps: 2, rounds: 2}

mixer:   # toy size: 40 across, a faster cam (6 rpm: one revolution in 10 s) for a few revolutions
  params: {rpm: 6.0, spin_up: 0.5}
  runs:
    co: {role: main, n_across: 40, t_end: 20}
    counter: {role: counter, n_across: 40, t_end: 10, overrides: {rotation: counter}}
    res60: {role: resolution, n_across: 60, t_end: 5}
    c60: {role: transport, n_across: 40, t_end: 3.4, overrides: {sound_speed: 60}}
  reference: {enabled: true, runs: [co, c60], pairs: [[c60, co]], h: 8.0, n_angles: 4, dt: 0.25, poincare_periods: 5,
              poincare_spacing: 15.0}
  snapshot_every: 2.5
  figure_times: [0, 5]
  ftle: {horizon: 5, times: [5, 7.5], growth_horizons: [2.5, 5, 10]}
  map_time: 20
  counter_time: 10
  slope_window: 10
