# JSON schema (draft 07) of the sphmix workflow configuration (config/*.yaml).
#
# workflow/rules/common.smk validates the merged config against this file before any rule is defined and fills
# in the defaults given here. Every object is closed (additionalProperties: false), so a misspelt key stops
# the workflow with one line that names it. Solver keys and their meaning: docs/interfaces.md.
# The per-scene parameter sets share the solver's common keys through YAML merge keys (<<: *common).
$schema: "http://json-schema.org/draft-07/schema#"
title: sphmix workflow configuration
type: object
additionalProperties: false

definitions:
  # ---- keys every scene takes (docs/interfaces.md "Keys every scene takes") ----
  common_keys: &common
    method: {type: string, enum: [sphmix, thesis]}
    kernel: {type: string, enum: [cubic_spline, wendland_c2, generalised_cubic, wendland_c4, wendland_c6, quintic_spline]}
    q0: {type: number, exclusiveMinimum: 0, maximum: 2}
    generalised_cubic_beta: {type: string, enum: [exact, printed]}
    h_over_dp: {type: number, minimum: 0.5}
    smoothing_length: {type: string, enum: [constant, variable]}
    omega_correction: {type: boolean}
    viscosity: {type: string, enum: [monaghan_signal, monaghan_gingold, cleary, cleary_literal, morris, none]}
    signal_velocity: {type: string, enum: [thesis, linear]}
    viscosity_calibration: {type: string, enum: [continuum, lattice]}
    sound_speed: {type: number, exclusiveMinimum: 0}
    density: {type: string, enum: [continuity, summation]}
    reinit_every: {type: integer, minimum: 0}
    rho0_ratio: {type: number, exclusiveMinimum: 0}
    mean_density: {type: string, enum: [free, fixed]}
    anticlump: {type: number, minimum: 0}
    anticlump_n: {type: integer, minimum: 1}
    anticlump_form: {type: string, enum: [thesis, monaghan]}
    anticlump_tension: {type: number, minimum: 0}
    shifting: {type: number, minimum: 0}
    shift_density: {type: string, enum: [mean, kernel_sum]}
    shift_velocity: {type: string, enum: [taylor, keep]}
    t_end: {type: number, exclusiveMinimum: 0}
    seed: {type: integer, minimum: 0}
    dt: {type: number, minimum: 0}
    cfl: {type: number, exclusiveMinimum: 0}
    visc_factor: {type: number, exclusiveMinimum: 0}
    force_factor: {type: number, exclusiveMinimum: 0}
    n_snapshots: {type: integer, minimum: 1}
    snapshot_times:
      oneOf:
        - {type: "null"}
        - {type: array, minItems: 1, items: {type: number, minimum: 0}}
    snapshot_accelerations: {type: boolean}
    tracks_every: {type: integer, minimum: 0}
    tracks_start: {type: number, minimum: 0}
    tracks_end:
      oneOf:
        - {type: "null"}
        - {type: number, minimum: 0}
    tracks_particles: {type: integer, minimum: 0}
    diag_every: {type: integer, minimum: 1}
    checkpoint_interval: {type: number, minimum: 0}
    max_steps: {type: integer, minimum: 1}
    allow_stiff: {type: boolean}
    density_bound: {type: number, exclusiveMinimum: 0}
    wall_layers:  # null (unset): max(4, ceil(kernel support x h_over_dp))
      oneOf:
        - {type: "null"}
        - {type: integer, minimum: 1}
    wall_order: {type: integer, enum: [0, 1]}
    wall_beta_max: {type: number, minimum: 1}
    boundary_beta: {type: number, minimum: 0}  # boundary-force particles only (Section 2.6)
    boundary_dt_factor: {type: number, exclusiveMinimum: 0}  # (2.7.14), boundary-force particles only
    decomposition: {type: string, pattern: '^(auto|[1-9][0-9]*x[1-9][0-9]*)$'}

  solver_overrides:
    description: numerical settings shared by every scene (a variant or the baseline)
    type: object
    additionalProperties: false
    properties:
      <<: *common

  taylor_green_params:
    type: object
    additionalProperties: false
    properties:
      <<: *common
      nx: {type: integer, minimum: 4}
      re: {type: number, exclusiveMinimum: 0}
      jitter: {type: number, minimum: 0}

  channel_keys: &channel
    ny: {type: integer, minimum: 4}
    nu: {type: number, exclusiveMinimum: 0}
    width: {type: number, exclusiveMinimum: 0}
    boundary: {type: string, enum: [layers, force]}
    boundary_spacing: {type: number, minimum: 0.05, maximum: 1.0}

  couette_params:
    type: object
    additionalProperties: false
    properties:
      <<: [*common, *channel]
      wall_speed: {type: number, exclusiveMinimum: 0}

  poiseuille_params:
    type: object
    additionalProperties: false
    properties:
      <<: [*common, *channel]
      body_force: {type: number, exclusiveMinimum: 0}

  lid_driven_cavity_params:
    type: object
    additionalProperties: false
    properties:
      <<: *common
      nx: {type: integer, minimum: 4}
      re: {type: number, enum: [100, 1000], description: Ghia et al. (1982) tabulate Re 100 and 1000}

  decaying_box_params:
    type: object
    additionalProperties: false
    properties:
      <<: *common
      n: {type: integer, minimum: 8}
      re: {type: number, exclusiveMinimum: 0}
      modes: {type: integer, minimum: 1}
      projection: {type: string, enum: [taper, neumann]}
      initial_field:  # null (unset): the scene's own random field; else a field file (sphmix field)
        oneOf:
          - {type: "null"}
          - {type: string}

  forced_box_params:
    type: object
    additionalProperties: false
    properties:
      <<: *common
      n: {type: integer, minimum: 8}
      boundary: {type: string, enum: [walls, periodic]}
      nu: {type: number, exclusiveMinimum: 0}
      v_m: {type: number, exclusiveMinimum: 0}
      dt_factor: {type: number, minimum: 0}
      forcing_amplitude: {type: number, minimum: 0}
      forcing_tau: {type: number, exclusiveMinimum: 0}
      forcing_kmin: {type: integer, minimum: 1}
      forcing_kmax: {type: integer, minimum: 1}
      forcing_modes: {type: string, enum: [full, half_plane]}
      forcing_phase: {type: string, enum: [gaussian, uniform]}
      forcing_length: {type: string, enum: [half_width, width]}
      forcing_factor: {type: number, minimum: 0}

  spinning_box_params:
    type: object
    additionalProperties: false
    properties:
      <<: *common
      n: {type: integer, minimum: 8}
      spin_amplitude: {type: number, exclusiveMinimum: 0}
      spin_frequency: {type: number, exclusiveMinimum: 0}
      re: {type: number, exclusiveMinimum: 0}
      initial_rms: {type: number, minimum: 0}
      modes: {type: integer, minimum: 1}
      frame: {type: string, enum: [rotating, lab]}
      v_m: {type: number, exclusiveMinimum: 0}

  twin_cam_params:
    type: object
    additionalProperties: false
    properties:
      <<: *common
      n_across: {type: integer, minimum: 20}
      width: {type: number, exclusiveMinimum: 0}
      barrel_radius: {type: number, exclusiveMinimum: 0}
      cam_radius: {type: number, exclusiveMinimum: 0}
      cam_angle: {type: number}
      rotation: {type: string, enum: [co, counter, mirrored]}
      rpm: {type: number, exclusiveMinimum: 0}
      spin_up: {type: number, minimum: 0}
      mu: {type: number, exclusiveMinimum: 0}
      boundary: {type: string, enum: [force, layers]}
      boundary_spacing: {type: number, minimum: 0.05, maximum: 1}
      clearance: {type: number, minimum: 0}

  resolutions:
    description: resolution ladder (particles across the domain), strictly increasing
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 4}

  variant_resolutions:
    description: >-
      another resolution ladder for some of this scene's variants (variant -> list), e.g. fewer resolutions for
      a variant that is not a method preset; the others run `resolutions`
    type: object
    propertyNames: {$ref: "#/definitions/name_map_key"}
    additionalProperties: {$ref: "#/definitions/resolutions"}
    default: {}

  variant_list:
    description: names of validation.variants to run for this scene (default all)
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string}

  rank_layout:
    type: object
    additionalProperties: false
    required: [ranks]
    properties:
      ranks: {type: integer, minimum: 1}
      threads: {type: integer, minimum: 1, default: 1}

  name_map_key:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.+-]*$"

properties:
  profile:
    description: name of this configuration profile, shown in the report
    type: string
    pattern: "^[A-Za-z0-9_.-]+$"
    default: default

  threads_per_run:
    description: numba threads per simulation job (NUMBA_NUM_THREADS); also the job's Snakemake threads
    type: integer
    minimum: 1
    default: 1

  jit:
    description: >-
      how the solver compiles its parallel loops (environment variable SPHMIX_JIT of every job, solver/jit.py):
      parallel (numba's parallel=True) or serial (plain loops: about half the compile time, steps about 20 %
      slower, one thread only; the smoke profile's choice, whose toy runs are mostly compile). The scaling
      study's timing runs compile parallel whatever this says. Results are the same bits either way
    type: string
    enum: [parallel, serial]
    default: parallel

  warm_scripts:
    description: >-
      in a local run, short jobs hand themselves to a warm interpreter that has imported the heavy modules once,
      instead of each importing them anew (solver/warm.py): the Python scripts to one that has numpy, xarray,
      scipy, matplotlib and the analysis and report packages (1.2-1.5 s of a typical 2 s job), `sphmix run` to one
      with the solver and the simulation jobs' environment (1 s of a toy run's 1.7 s). Never in a cluster's jobs;
      a job with another thread count or jit mode, or an MPI rank, runs in its own Python. Same code, same bits
      either way; a handed-over job's benchmark record has its wall time but not its memory or CPU time (a script's
      log ends with those)
    type: boolean
    default: true

  ranks_per_run:
    description: >-
      MPI ranks of every `simulate` job (1 = a plain `sphmix run`, no launcher); the job reserves
      ranks_per_run x threads_per_run Snakemake threads
    type: integer
    minimum: 1
    default: 1

  mpiexec:
    description: >-
      MPI launcher of the MPI rules (their Snakemake `mpi` resource); a leading `mpiexec` is the pinned
      install's (.venv/bin/mpiexec). --oversubscribe lets a small machine start more ranks than it has cores;
      --allow-run-as-root lets Open MPI run in root containers (no effect otherwise). The SLURM profile
      replaces it with srun (set-resources).
    type: string
    minLength: 1
    default: "mpiexec --oversubscribe --allow-run-as-root"

  targets:
    description: acceptance targets the report checks our numbers against
    type: object
    additionalProperties: false
    default: {}
    properties:
      taylor_green_decay_rel:
        description: relative error allowed in the Taylor-Green kinetic-energy decay rate
        type: number
        exclusiveMinimum: 0
        default: 0.03
      taylor_green_nx:
        description: resolution at which the decay-rate target applies (the default profile asks for 3% at nx = 80)
        type: integer
        minimum: 4
        default: 80
      taylor_green_re:
        type: number
        exclusiveMinimum: 0
        default: 100
      profile_rel:
        description: Couette / Poiseuille transient profiles, L2 error relative to the peak speed
        type: number
        exclusiveMinimum: 0
        default: 0.02
      cavity_rel:
        description: cavity centrelines, deviation from Ghia et al. (1982) relative to the lid speed
        type: number
        exclusiveMinimum: 0
        default: 0.05
      cavity_re:
        type: number
        enum: [100, 1000]
        default: 100
      scaling_speedup_2ranks:
        description: 2 MPI ranks (1 thread each) at least this many times faster per step than 1 rank
        type: number
        exclusiveMinimum: 0
        default: 1.7
      scaling_ghost_fraction:
        description: ghost exchange + migration below this fraction of the loop time on 2 ranks
        type: number
        exclusiveMinimum: 0
        default: 0.15
      scaling_nx:
        description: lattice (nx^2 particles) at which the two scaling targets apply
        type: integer
        minimum: 4
        default: 700
      energy_residual_rel:
        description: >-
          energy ledger (thesis Sec. 2.9): max |energy_residual| / max kinetic energy allowed in every run (the
          ledger table flags a run above it)
        type: number
        exclusiveMinimum: 0
        default: 1.0e-3
      non_physical_rel:
        description: >-
          non-physical work (max_t |shifting_energy| + max_t |smoothing_energy|) allowed in every run, over the same
          scale as energy_residual_rel (the ledger table flags a run above it)
        type: number
        exclusiveMinimum: 0
        default: 0.01

  validation:
    description: "chapter 2 validation study: every (scene, variant, resolution) is one run"
    type: object
    additionalProperties: false
    default: {}
    properties:
      baseline:
        description: numerical settings every validation run starts from; a variant overrides some of them
        $ref: "#/definitions/solver_overrides"
        default: {kernel: wendland_c2, h_over_dp: 1.95, viscosity: monaghan_signal}
      reference_variant:
        description: variant whose finest run is shown in the profile and centreline figures
        type: string
        default: baseline
      variants:
        description: named sets of overrides applied on top of the baseline
        type: object
        propertyNames: {$ref: "#/definitions/name_map_key"}
        additionalProperties: {$ref: "#/definitions/solver_overrides"}
        default: {baseline: {}}
      factorial:
        description: >-
          optional full-factorial design: key -> list of values; every combination becomes a variant named
          after its values (added to variants, duplicates of an existing variant are dropped)
        type: object
        additionalProperties: false
        default: {}
        properties:
          kernel: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/definitions/common_keys/kernel"}}
          h_over_dp: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/definitions/common_keys/h_over_dp"}}
          viscosity: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/definitions/common_keys/viscosity"}}
          density: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/definitions/common_keys/density"}}
      budget:
        description: >-
          Taylor-Green error budget: per variant and nx, the decay-rate error split into the t = 0 viscous operator
          error (its linear part and the |w| part of the signal velocity), the analytic lattice floor
          (solver.viscosity.lattice_ratio at 45 degrees) and the remainder (time stepping, disorder, shifting)
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          variants:
            description: Taylor-Green variants to analyse (null = every Taylor-Green variant)
            oneOf:
              - {type: "null"}
              - {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
            default: null
      scenes:
        description: scenes of the validation study; a scene left out is not run
        type: object
        additionalProperties: false
        default: {}
        properties:
          taylor_green:
            type: object
            additionalProperties: false
            required: [resolutions]
            properties:
              resolution_key: {type: string, enum: [nx], default: nx}
              resolutions: {$ref: "#/definitions/resolutions"}
              variants: {$ref: "#/definitions/variant_list"}
              variant_resolutions: {$ref: "#/definitions/variant_resolutions", default: {}}
              params: {$ref: "#/definitions/taylor_green_params", default: {}}
          couette:
            type: object
            additionalProperties: false
            required: [resolutions]
            properties:
              resolution_key: {type: string, enum: [ny], default: ny}
              resolutions: {$ref: "#/definitions/resolutions"}
              variants: {$ref: "#/definitions/variant_list"}
              variant_resolutions: {$ref: "#/definitions/variant_resolutions", default: {}}
              params: {$ref: "#/definitions/couette_params", default: {}}
          poiseuille:
            type: object
            additionalProperties: false
            required: [resolutions]
            properties:
              resolution_key: {type: string, enum: [ny], default: ny}
              resolutions: {$ref: "#/definitions/resolutions"}
              variants: {$ref: "#/definitions/variant_list"}
              variant_resolutions: {$ref: "#/definitions/variant_resolutions", default: {}}
              params: {$ref: "#/definitions/poiseuille_params", default: {}}
          lid_driven_cavity:
            type: object
            additionalProperties: false
            required: [resolutions]
            properties:
              resolution_key: {type: string, enum: [nx], default: nx}
              resolutions: {$ref: "#/definitions/resolutions"}
              variants: {$ref: "#/definitions/variant_list"}
              variant_resolutions: {$ref: "#/definitions/variant_resolutions", default: {}}
              params: {$ref: "#/definitions/lid_driven_cavity_params", default: {}}

  anticlump:
    description: >-
      anti-clumping comparison (thesis Sec. 2.10, Monaghan 2000): one Taylor-Green run per case (params, then the
      case's keys) at nx; the final snapshot's clumping (fraction of fluid particles with a neighbour closer than
      close_distance dp, and the radial particle density R_rho of thesis (7.1.1)) against reference_case
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      nx: {description: particles per side, type: integer, minimum: 4, default: 40}
      params:
        description: Taylor-Green keys of every case (nx is set by anticlump.nx)
        $ref: "#/definitions/taylor_green_params"
        default: {method: thesis, kernel: cubic_spline, h_over_dp: 1.95, viscosity: monaghan_signal, re: 100,
                  t_end: 1.0, rho0_ratio: 1.0}
      cases:
        description: case name -> anti-clumping keys (anticlump, anticlump_form, anticlump_tension, anticlump_n)
        type: object
        minProperties: 1
        propertyNames: {$ref: "#/definitions/name_map_key"}
        additionalProperties: {$ref: "#/definitions/taylor_green_params"}
        default:
          none: {anticlump: 0.0}
          thesis: {anticlump: 0.01, anticlump_form: thesis}
          monaghan: {anticlump: 0.01, anticlump_form: monaghan, anticlump_tension: 0.2}
      reference_case: {description: the case without anti-clumping the others are compared with, type: string, default: none}
      close_distance:
        description: a fluid particle is clumped when its nearest neighbour is closer than this many dp
        type: number
        exclusiveMinimum: 0
        default: 0.5

  reversibility:
    description: >-
      inviscid Taylor-Green run with a fixed dt, advanced n_steps, velocities reversed, advanced n_steps again
      (solver Python API); the particles should return to their start (thesis Sec. 2.7)
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      params:
        description: scene overrides (viscosity none is forced)
        $ref: "#/definitions/taylor_green_params"
        default: {nx: 20}
      dt:
        description: fixed time step; 0 = 0.2 h/c (half the 0.4 h/c that the 0.8 h/(c_a + c_b) Courant bound gives)
        type: number
        minimum: 0
        default: 0
      n_steps: {type: integer, minimum: 1, default: 200}

  conservation:
    description: inviscid periodic Taylor-Green run through the CLI; drift of momentum and energy
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      params:
        description: scene overrides (viscosity none is forced)
        $ref: "#/definitions/taylor_green_params"
        default: {nx: 20, t_end: 0.5}

  stability:
    description: stiff and extreme cases; each records whether the solver ran, refused (exit 2) or stopped (exit 3)
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      base:
        description: Taylor-Green overrides every case starts from
        $ref: "#/definitions/taylor_green_params"
        default: {nx: 20, t_end: 0.1}
      cases:
        type: object
        propertyNames: {$ref: "#/definitions/name_map_key"}
        default: {}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [expect]
          properties:
            description: {type: string, default: ""}
            overrides: {$ref: "#/definitions/taylor_green_params", default: {}}
            dt_over_cfl:
              description: fixed dt as a multiple of the Courant bound 0.4 h/c (h = h_over_dp / nx, c = sound_speed)
              type: number
              exclusiveMinimum: 0
            expect:
              description: the outcome we expect
              type: string
              enum: [ran, refused, stopped]
            timeout_s:
              description: wall-clock limit of this case (seconds); a case that hits it is recorded as timeout
              type: number
              exclusiveMinimum: 0
              default: 600

  scaling:
    description: >-
      parallel scaling of the periodic Taylor-Green lattice (thesis Sec. 2.12, Fig. 2.5): time per step of
      strong scaling (fixed nx, several ranks x threads) and weak scaling (fixed particles per rank); every
      run takes n_steps fixed steps and each job has the machine to itself (job_cores)
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      params:
        description: Taylor-Green overrides of every scaling run (nx, t_end and dt are set by the study)
        $ref: "#/definitions/taylor_green_params"
        default: {re: 100, n_snapshots: 1, diag_every: 1000, checkpoint_interval: 0}
      n_steps:
        description: fixed steps per run (t_end = n_steps dt); the step-time median skips the first two
        type: integer
        minimum: 3
        default: 30
      dt:
        description: fixed step; 0 = half the smaller of the Courant bound 0.4 h/c and the viscous bound 0.125 h^2/nu of each run
        type: number
        minimum: 0
        default: 0
      job_cores:
        description: >-
          Snakemake threads every scaling job reserves at least, so that nothing runs beside it (the
          machine's cores for fair timings); 0 = ranks x threads of the run
        type: integer
        minimum: 0
        default: 0
      strong:
        type: object
        additionalProperties: false
        default: {}
        properties:
          nx:
            description: particles per side of the lattice (the thesis' Fig. 2.5 uses 700)
            type: integer
            minimum: 4
            default: 700
          runs:
            description: (ranks, threads per rank) of each run; must include ranks 1, threads 1 (the baseline T(1))
            type: array
            minItems: 1
            default: [{ranks: 1, threads: 1}]
            items: {$ref: "#/definitions/rank_layout"}
      weak:
        type: object
        additionalProperties: false
        default: {}
        properties:
          nx_per_rank:
            description: n1; a P-rank run has nx = round(n1 sqrt(P)), i.e. about n1^2 particles per rank
            type: number
            minimum: 4
            default: 495
          ranks:
            description: rank counts; must include 1 (the baseline)
            type: array
            minItems: 1
            uniqueItems: true
            default: [1]
            items: {type: integer, minimum: 1}
          threads:
            description: numba threads per rank of every weak-scaling run
            type: integer
            minimum: 1
            default: 1
      extrapolate_ranks:
        description: rank counts the cost model predicts (beyond what this machine can run)
        type: array
        uniqueItems: true
        default: [4, 9, 16, 25, 36, 64]
        items: {type: integer, minimum: 1}
      pingpong:
        description: 2-rank mpi4py ping-pong measuring latency and bandwidth for the cost model
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          sizes:
            description: message sizes in bytes (the smallest gives the latency, the largest the bandwidth)
            type: array
            minItems: 2
            uniqueItems: true
            default: [8, 1024, 65536, 1048576, 8388608]
            items: {type: integer, minimum: 1}
          repeats:
            description: round trips per size (fewer for large messages, at least 5)
            type: integer
            minimum: 5
            default: 500
      network:
        description: latency and bandwidth the model uses when the ping-pong is disabled (measured on the development machine, see benchmarks/README.md)
        type: object
        additionalProperties: false
        default: {}
        properties:
          latency_s: {type: number, exclusiveMinimum: 0, default: 8.0e-7}
          bandwidth_bytes_per_s: {type: number, exclusiveMinimum: 0, default: 1.2e+10}

  decaying:
    description: >-
      chapter 5 decaying turbulence in the no-slip box (scene decaying_box): an ensemble of random initial
      fields (one run per seed) for Figs. 5.1-5.6, and the convergence runs of Figs. 5.7 (several n at one
      h/dp) and 5.8 (several h/dp at fixed h); a run is named s<seed>_hdp<h/dp>_t<t_end>/n<n>
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      method:
        description: >-
          method preset of the ensemble, its figures and the convergence runs (thesis reproduces the thesis:
          zeroth-order walls, anti-clumping with the cubic spline, continuum viscosity mapping)
        type: string
        enum: [thesis, sphmix]
        default: thesis
      compare:
        description: a second ensemble with the other preset, shown beside the first in the comparison table
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          method: {type: string, enum: [thesis, sphmix], default: sphmix}
          seeds:
            description: seeds of its ensemble runs (fewer than the main ensemble keeps the budget)
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 0}
            default: [0, 1, 2, 3]
      params:
        description: decaying_box overrides of every run (n, seed, t_end, h_over_dp, snapshot_times and method are set by the study)
        $ref: "#/definitions/decaying_box_params"
        default: {}
      n: {description: fluid particles per side of the ensemble runs (thesis 300), type: integer, minimum: 8, default: 40}
      t_end: {description: end time of the ensemble runs (thesis >= 60), type: number, exclusiveMinimum: 0, default: 30}
      seeds:
        description: seeds of the random initial fields (C_nm of 5.2.1), one ensemble run each (thesis 12)
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
      snapshot_every:
        description: snapshot spacing in time (vorticity and <k^2>(t) are computed from snapshots; E and L from every diag step)
        type: number
        exclusiveMinimum: 0
        default: 1.0
      snapshot_extra:
        description: extra snapshot times (e.g. the early times of the 0.7 < t < 10 <k^2> fit)
        type: array
        items: {type: number, minimum: 0}
        default: [0.25, 0.5, 0.7, 1.5, 2.5, 3.5]
      figure_times:
        description: times of the vorticity panels of Figs. 5.2 and 5.4 (the nearest snapshots are shown)
        type: array
        minItems: 1
        items: {type: number, minimum: 0}
        default: [0, 2, 5, 10, 20, 30]
      spectrum_times:
        description: times of the kinetic energy spectra E(k) (Hann-windowed, 4.5.5)
        type: array
        minItems: 1
        items: {type: number, minimum: 0}
        default: [1, 5, 20]
      accuracy_time:
        description: >-
          snapshot time whose particle positions the spectrum accuracy test (Figs. 4.4-4.5) uses (thesis t ~ 31):
          the first forced periodic run of chapter 6 that reaches it (as the thesis), else the first chapter-5 run
        type: number
        minimum: 0
        default: 30
      accuracy_tol: {description: relative error defining the accurate wavenumber range, type: number, exclusiveMinimum: 0, default: 0.1}
      spin_up:
        description: spin-up classes from |L~|(t) (analysis.turbulence.classify_spin_up)
        type: object
        additionalProperties: false
        default: {}
        properties:
          strong_level: {type: number, exclusiveMinimum: 0, default: 0.6}
          strong_by: {type: number, exclusiveMinimum: 0, default: 60}
          none_level: {type: number, exclusiveMinimum: 0, default: 0.3}
      energy_level: {description: E/E(0) level whose crossing time is reported (thesis 0.001 at t ~ 60), type: number, exclusiveMinimum: 0, default: 0.001}
      ranks: {description: MPI ranks per run (1 = no launcher), type: integer, minimum: 1, default: 1}
      threads: {description: numba threads per rank, type: integer, minimum: 1, default: 1}
      convergence:
        description: one initial field (seed) at several resolutions (Fig. 5.7) and several h/dp at fixed h (Fig. 5.8)
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          seed: {type: integer, minimum: 0, default: 0}
          t_end: {type: number, exclusiveMinimum: 0, default: 30}
          cfl:
            type: number
            minimum: 0
            default: 0
            description: Courant factor of the convergence runs (0 = the scene's 0.8); the coarse runs need a
              smaller step to keep the energy residual (second order in dt) below 1e-3 of their kinetic energy
          resolutions:
            description: n of the Fig. 5.7 runs, all at h/dp = 1.95
            $ref: "#/definitions/resolutions"
            default: [24, 32, 40, 56]
          h_over_dp:
            description: h/dp of the Fig. 5.8 runs; n = round(2 h_over_dp / h) keeps h fixed
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number, minimum: 0.5}
            default: [1.3, 1.4, 1.5, 1.95]
          h:
            description: the fixed smoothing length of the Fig. 5.8 runs (thesis 0.013 = 1.95 x 2 / 300)
            type: number
            exclusiveMinimum: 0
            default: 0.0975

  forced:
    description: >-
      chapter 6 forced turbulence (scene forced_box): named runs, each with a role (main = the thesis' main
      walled run, shown in Figs. 6.3-6.11; compare = the same with the other method beside it; periodic =
      Section 6.5), summarised one by one (energies, powers, nu_eff, L~, spectra, S2) into Table 6.1 and the figures
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      method:
        description: method preset of every run that does not name its own (thesis reproduces the thesis)
        type: string
        enum: [thesis, sphmix]
        default: thesis
      params:
        description: forced_box keys every run shares (n, t_end, snapshot_times and method are set per run)
        $ref: "#/definitions/forced_box_params"
        default: {}
      runs:
        description: the runs by name (a name is a path component of results/runs/forced/forced_box/NAME/n<n>.nc)
        type: object
        minProperties: 1
        propertyNames: {pattern: '^[a-z][a-z0-9_]*$'}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [role, n, t_end]
          properties:
            role: {type: string, enum: [main, compare, periodic, sweep]}
            sweeps:
              description: >-
                the Section 6.3 sweeps this run is a point of (each sweep is one figure of its runs):
                sound_speed (Figs. 6.13-6.15), resolution (6.16), h_over_dp (6.17-6.19), viscosity (6.20),
                smoothing (density re-initialisation, 6.21-6.25: one energy-budget panel per run), kernel
                (Table 6.1's cubic and modified-cubic rows beside the Wendland one), smoothing_length (constant vs
                variable h, 6.26: mean density instead of spectra)
              type: array
              uniqueItems: true
              items: {type: string, enum: [sound_speed, resolution, h_over_dp, viscosity, smoothing, kernel,
                                           smoothing_length]}
              default: []
            label: {description: the run's name in a sweep figure (default the run name), type: string}
            n: {description: fluid particles per side (thesis 300), type: integer, minimum: 8}
            t_end: {description: "end time (thesis 375 walled, about 210 periodic)", type: number, exclusiveMinimum: 0}
            method: {type: string, enum: [thesis, sphmix]}
            overrides:
              description: forced_box keys of this run only
              $ref: "#/definitions/forced_box_params"
              default: {}
        default:
          main: {role: main, n: 96, t_end: 60}
          main_sphmix: {role: compare, n: 96, t_end: 60, method: sphmix}
          periodic: {role: periodic, n: 96, t_end: 50, overrides: {boundary: periodic}}
      snapshot_every: {description: snapshot spacing in time, type: number, exclusiveMinimum: 0, default: 1.0}
      snapshot_extra:
        description: extra snapshot times (the early spectra of Fig. 6.7 at t = 0.2 and 3.3)
        type: array
        items: {type: number, minimum: 0}
        default: [0.2, 3.3]
      window:
        description: time window of Table 6.1 and nu_eff (thesis 20 < t < 50)
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: 0}
        default: [20, 50]
      cascade_window:
        description: time window of the inverse-cascade fraction r (thesis 10 < t < 30, periodic run)
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: 0}
        default: [10, 30]
      spectrum_times:
        description: times of the kinetic-energy spectra of Fig. 6.7 (the nearest snapshots)
        type: array
        minItems: 1
        items: {type: number, minimum: 0}
        default: [0.2, 3.3, 47.3]
      spectrum_average:
        description: time units around each spectrum time that the averaged spectra use (thesis 6.3 turnover times = 8.0)
        type: number
        minimum: 0
        default: 8.0
      structure_time: {description: time of the structure function S2 (Fig. 6.11; thesis 47.3), type: number, minimum: 0, default: 47.3}
      pressure_time: {description: time of the pressure field of Fig. 6.9 (thesis 37.7), type: number, minimum: 0, default: 37.7}
      tracks:
        description: >-
          the main run's tracks for the pair-dispersion exit times of Fig. 6.12 (thesis: positions every 100 steps,
          0.026 time units, over 22.1 <= t <= 24.3; 100,000 pairs from |x|, |y| <= 0.75; p = 1.2)
        type: object
        additionalProperties: false
        default: {}
        properties:
          start: {type: number, minimum: 0, default: 22.1}
          end: {type: number, minimum: 0, default: 24.3}
          interval: {description: time between frames (converted to steps with the run's fixed dt), type: number, exclusiveMinimum: 0, default: 0.026}
          particles: {description: fluid particles tracked (0 = all), type: integer, minimum: 0, default: 0}
          pairs: {type: integer, minimum: 1, default: 100000}
          region: {description: half-width of the central region the pairs start in, type: number, exclusiveMinimum: 0, default: 0.75}
          p: {description: separation ratio of an exit, type: number, exclusiveMinimum: 1, default: 1.2}
      sweep_min_runs: {description: a sweep figure needs at least this many runs, type: integer, minimum: 1, default: 2}
      spinning:
        description: >-
          Section 6.6, the oscillating box (scene spinning_box; Fig. 6.30): each named run is one simulation at
          results/runs/forced/spinning_box/NAME/n<n>.nc, the first one's fields are the figure
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          method: {description: method preset of the runs that do not name their own, type: string, enum: [thesis, sphmix], default: thesis}
          params:
            description: spinning_box keys every run shares (n, t_end, snapshot_times and method are set per run)
            $ref: "#/definitions/spinning_box_params"
            default: {}
          runs:
            type: object
            propertyNames: {pattern: '^[a-z][a-z0-9_]*$'}
            default: {}
            additionalProperties:
              type: object
              additionalProperties: false
              required: [n, t_end]
              properties:
                n: {type: integer, minimum: 8}
                t_end: {description: end time (one oscillation is 2 pi / f; the thesis ran to ~10 of them), type: number, exclusiveMinimum: 0}
                method: {type: string, enum: [thesis, sphmix]}
                overrides: {description: spinning_box keys of this run, $ref: "#/definitions/spinning_box_params", default: {}}
          snapshot_every: {description: time between snapshots, type: number, exclusiveMinimum: 0, default: 0.5}
          window: {description: the averaging window in oscillation periods t~ = t f / 2 pi (thesis 9 < t~ < 10 for omega_mean), type: array, minItems: 2, maxItems: 2, items: {type: number, minimum: 0}, default: [1, 10]}
          figure_times: {description: t~ of the vorticity panels (Fig. 6.30), type: array, minItems: 1, items: {type: number, minimum: 0}, default: [0.5, 1, 2, 4, 7, 10]}
      figure_times:
        description: times of the vorticity panels (Fig. 6.4; the nearest snapshots)
        type: array
        minItems: 1
        items: {type: number, minimum: 0}
        default: [0.5, 3, 15, 30, 60]
      ranks: {type: integer, minimum: 1, default: 1}
      threads: {type: integer, minimum: 1, default: 1}

  kernels:
    description: >-
      chapter 7 kernels and particle clumping on the forced box of chapter 6: its own runs (simulated and summarised
      by the chapter-6 rules, with forced.params), the chapter-6 runs it reuses by name, the radial particle density
      (7.1.1) of each, the analytic kernel figures and the cost per step of each kernel
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      method: {description: method preset of the chapter's own runs that do not name their own, type: string, enum: [thesis, sphmix], default: thesis}
      runs:
        description: >-
          the chapter's own forced-box runs by name (results/runs/forced/forced_box/NAME/n<n>.nc; a name may not also
          be in forced.runs)
        type: object
        propertyNames: {pattern: '^[a-z][a-z0-9_]*$'}
        default: {}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [n, t_end]
          properties:
            n: {description: fluid particles per side (thesis 300), type: integer, minimum: 8}
            t_end: {type: number, exclusiveMinimum: 0}
            method: {type: string, enum: [thesis, sphmix]}
            overrides: {description: forced_box keys of this run only (the figures name a run by its kernel settings), $ref: "#/definitions/forced_box_params", default: {}}
      use:
        description: >-
          which run (a name of forced.runs or kernels.runs) each figure of the chapter shows (empty: the chapter is
          off)
        type: object
        additionalProperties: false
        default: {}
        properties:
          fig_7_1: {description: "the cubic spline without anti-clumping (Figs. 7.1-7.2)", type: string}
          fig_7_3: {description: the generalised cubic at several q0 (Fig. 7.3), type: array, minItems: 1, items: {type: string, pattern: '^[a-z][a-z0-9_]*$'}}
          fig_7_4: {description: "the tuned cubic, q0 = dp/h (Fig. 7.4)", type: string}
          fig_7_6: {description: the Wendland kernel at h/dp 1.95 (Fig. 7.6), type: string}
          fig_7_7: {description: "cubic, tuned cubic, Wendland: E(t) and spectra (Fig. 7.7)", type: array, minItems: 1, items: {type: string, pattern: '^[a-z][a-z0-9_]*$'}}
          fig_7_9: {description: the cubic at h/dp 1.3 and the Wendland at h/dp 4 (Fig. 7.9), type: array, minItems: 2, maxItems: 2, items: {type: string, pattern: '^[a-z][a-z0-9_]*$'}}
          anticlump: {description: "the cubic without and with anti-clumping (Sec. 7.2, no figure in the thesis)", type: array, minItems: 2, maxItems: 2, items: {type: string, pattern: '^[a-z][a-z0-9_]*$'}}
          tensile: {description: "the tensile-instability control: cubic at h/dp 1.4625 and Wendland at 1.95, equal q_m h/dp (Sec. 7.4)", type: array, minItems: 2, maxItems: 2, items: {type: string, pattern: '^[a-z][a-z0-9_]*$'}}
          beyond: {description: "Wendland C2 beside the higher-order kernels (beyond the thesis, Sec. 7.3)", type: array, minItems: 1, items: {type: string, pattern: '^[a-z][a-z0-9_]*$'}}
      from_time: {description: R_rho pools the snapshots at t >= from_time (a statistically steady flow), type: number, minimum: 0, default: 15}
      pairs: {description: "pairs drawn for R_rho (thesis 90,000)", type: integer, minimum: 1, default: 90000}
      region: {description: "half-width of the central region both particles of a pair lie in (thesis 0.75: 0.25 from the walls)", type: number, exclusiveMinimum: 0, default: 0.75}
      bins: {description: bins of R_rho over 0 <= q < 2, type: integer, minimum: 4, default: 40}
      seed: {description: seed of the pair draw, type: integer, minimum: 0, default: 7}
      bench:
        description: >-
          the cost per step of each kernel: forced_box steps of every run of the table at n, one thread, median of
          interleaved rounds in one process
        type: object
        additionalProperties: false
        default: {}
        properties:
          n: {type: integer, minimum: 8, default: 64}
          steps: {description: steps per round, type: integer, minimum: 1, default: 20}
          rounds: {type: integer, minimum: 1, default: 5}
  same_field:
    description: >-
      chapter 5 beyond the thesis: the spectral reference solver and named SPH runs of decaying_box from one initial
      velocity field file (results/fields/NAME.nc); runs at results/runs/same_field/decaying_box/NAME/n<n>.nc, the
      spectral runs at results/runs/same_field/spectral/FIELD/N<modes>.nc
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      re: {description: Reynolds number of every run (thesis 1500), type: number, exclusiveMinimum: 0, default: 1500}
      fields:
        description: "field name -> `sphmix field` options: kind (thesis | quiet) and n, modes, seed, projection (thesis) or n, degree, seed (quiet)"
        type: object
        propertyNames: {pattern: '^[a-z][a-z0-9_]*$'}
        default: {}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [kind]
          properties:
            kind: {type: string, enum: [thesis, quiet]}
            n: {type: integer, minimum: 4}
            modes: {type: integer, minimum: 1}
            seed: {type: integer, minimum: 0}
            projection: {type: string, enum: [taper, neumann]}
            degree: {type: integer, minimum: 0}
      spectral:
        type: object
        additionalProperties: false
        default: {}
        properties:
          modes: {description: Legendre modes per direction of the reference run, type: integer, minimum: 8, default: 96}
          check_modes: {description: coarser spectral runs (the reference's own convergence in N), type: array, items: {type: integer, minimum: 8}, default: []}
          cfl: {description: "step factor: dt = cfl / (N max|u(0)|)", type: number, exclusiveMinimum: 0, default: 0.5}
          grid: {description: snapshot grid points per side (walls included), type: integer, minimum: 2, default: 129}
      times: {description: times of the errors and snapshots, type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, default: [0.5, 1, 2, 4]}
      highlight: {description: the option whose resolutions the figures draw against the spectral curve, type: string, default: sphmix}
      options:
        description: named SPH variants, each a set of decaying_box keys (method included)
        type: object
        propertyNames: {pattern: '^[a-z][a-z0-9_]*$'}
        default: {}
        additionalProperties: {$ref: "#/definitions/decaying_box_params"}
      runs:
        type: object
        propertyNames: {pattern: '^[a-z][a-z0-9_]*$'}
        default: {}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [field, n, t_end, option]
          properties:
            field: {description: a name of same_field.fields, type: string}
            n: {description: fluid particles per side, type: integer, minimum: 8}
            t_end: {type: number, exclusiveMinimum: 0}
            option: {description: a name of same_field.options, type: string}
            label: {type: string}
  mixer:
    description: >-
      chapter 3, viscous mixing in the twin-cam mixer (scene twin_cam): each named run is one simulation at
      results/runs/mixer/twin_cam/NAME/n<n_across>.nc; its role says which figures it serves; colourings, FTLE,
      ridges and the mixing measure are post-processing of the snapshots
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true}
      method: {description: method preset of the runs that do not name their own, type: string, enum: [thesis, sphmix], default: thesis}
      params:
        description: twin_cam keys every run shares (n_across, t_end, snapshot_times and method are set per run)
        $ref: "#/definitions/twin_cam_params"
        default: {}
      runs:
        type: object
        propertyNames: {pattern: '^[a-z][a-z0-9_]*$'}
        default: {}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [role, n_across, t_end]
          properties:
            role:
              description: >-
                main (co-rotating: Figs. 3.4, 3.5, 3.7, 3.8, 3.10-3.12), counter (Fig. 3.9), resolution (Fig. 3.6,
                beside main), viscosity (the mu check of Sec. 3.5.1: every viscosity run is compared with the
                others at its n_across), long (Fig. 3.12's long curves), compare (the other method beside main),
                transport (simulated only for the Stokes comparison, mixer.reference: no chapter summary)
              type: string
              enum: [main, counter, resolution, viscosity, long, compare, transport]
            n_across: {description: "fluid particles across the width (thesis 160, 240, 400)", type: integer, minimum: 20}
            t_end: {description: end time in s (one revolution is 120 s at 0.5 rpm), type: number, exclusiveMinimum: 0}
            method: {type: string, enum: [thesis, sphmix]}
            label: {description: legend label (default the run's name), type: string}
            overrides: {description: twin_cam keys of this run, $ref: "#/definitions/twin_cam_params", default: {}}
      reference:
        description: >-
          the quasi-static Stokes reference (analysis.stokes, extra `stokes`) beside the SPH transport: every listed
          run's fluid positions after one flow period (20/rpm s) against tracers carried from the same t = 0
          positions by the Stokes flow, the listed pairs against each other, and the main run's blob and rectangle
          carried by it to the figure times (Figs. 3.4-3.5)
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: false}
          runs: {description: names in mixer.runs compared with the reference, type: array, items: {type: string}, default: []}
          pairs: {description: "[a, b] pairs of those (same n_across): a's positions against b's, over b's displacement", type: array, items: {type: array, minItems: 2, maxItems: 2, items: {type: string}}, default: []}
          h: {description: "element size far from the walls (mm; finer near the cams, analysis.stokes.twin_cam_mesh)", type: number, exclusiveMinimum: 0, default: 2.0}
          n_angles: {description: "Stokes solves per period, interpolated linearly in time between them (24: 2.1 % RMS error at mid-interval)", type: integer, minimum: 2, default: 24}
          dt: {description: "the tracers' RK4 step (s)", type: number, exclusiveMinimum: 0, default: 0.5}
          background_every: {description: "every k-th undyed particle is carried too, as the figures' background", type: integer, minimum: 1, default: 8}
          poincare_periods: {description: "iterates of the period map in the Poincare section (from the first manifold time; 0 = no section)", type: integer, minimum: 0, default: 100}
          poincare_spacing: {description: "spacing of the Poincare section's seed lattice in the fluid (mm)", type: number, exclusiveMinimum: 0, default: 6.0}
      snapshot_every: {description: "time between snapshots (s); the FTLE and figure times are added", type: number, exclusiveMinimum: 0, default: 10}
      figure_times: {description: "times of the blob panels (Figs. 3.4-3.6: 0, 120, 160 s)", type: array, minItems: 1, items: {type: number, minimum: 0}, default: [0, 120, 160]}
      ftle:
        type: object
        additionalProperties: false
        default: {}
        properties:
          horizon: {description: "|T| of the FTLE (s; thesis one revolution, 120 s)", type: number, exclusiveMinimum: 0, default: 120}
          times: {description: "t0 of the manifold pictures (Fig. 3.8: forward from t0, backward to t0; t0 >= horizon)", type: array, minItems: 1, items: {type: number, minimum: 0}, default: [120, 133.333, 146.667]}
          radius: {description: "neighbour radius of the least-squares fit in smoothing lengths (thesis: 2h)", type: number, exclusiveMinimum: 0, default: 2.0}
          grid: {description: grid spacing of the ridge extraction in particle spacings, type: number, exclusiveMinimum: 0, default: 0.5}
          ridge_quantile: {description: "least FTLE height of a ridge, as a quantile of the field", type: number, minimum: 0, maximum: 1, default: 0.8}
          growth_horizons: {description: "horizons T (s) of the main run's forward FTLE from t0 = 0 whose histograms and log-stretch sigma T show the FTLE's growth with T (those the snapshots reach)", type: array, items: {type: number, exclusiveMinimum: 0}, default: [10, 20, 40, 80, 120]}
          smooth: {description: "Gaussian smoothing of the gridded FTLE before the ridge search, in particle spacings (joins the fragments the particle noise breaks a ridge into)", type: number, minimum: 0, default: 0.75}
          persistence:
            description: >-
              the other ridge settings a stable/unstable crossing of the main run must survive to count as
              persistent (each list changes one setting at a time; tolerance_dp: how near, in particle spacings, a
              crossing under another setting must lie). The count of all crossings depends on these settings (4-26
              at t0 = 120 s in the default profile), so the chapter's verdicts read the persistent ones
            type: object
            additionalProperties: false
            default: {}
            properties:
              ridge_quantile: {type: array, items: {type: number, minimum: 0, maximum: 1}, default: [0.75, 0.85]}
              smooth: {type: array, items: {type: number, minimum: 0}, default: [0.5, 1.0]}
              grid: {type: array, items: {type: number, exclusiveMinimum: 0}, default: [1.0]}
              tolerance_dp: {type: number, exclusiveMinimum: 0, default: 3.0}
      colourings:
        type: object
        additionalProperties: false
        default: {}
        properties:
          blob_centre: {description: "centre of the round blob (mm; Fig. 3.4's shape is a photograph, not given)", type: array, minItems: 2, maxItems: 2, items: {type: number}, default: [60.0, 42.0]}
          blob_radius: {description: "radius of the round blob (mm)", type: number, exclusiveMinimum: 0, default: 8.0}
          rectangle: {description: "the rectangular blob of Fig. 3.5 [x0, y0, x1, y1] (mm; not given)", type: array, minItems: 4, maxItems: 4, items: {type: number}, default: [53.0, 34.0, 67.0, 50.0]}
          inner_from: {description: "where the inner region's radius comes from: ridges (the median over angular sectors about the cam centres of the distance to the nearest forward-FTLE ridge at t = 0, the thesis' 'between the manifolds and the cam walls'; inner_radius where a run has no FTLE at t = 0) or key (inner_radius)", enum: [ridges, key], default: ridges}
          inner_radius: {description: "radius about each cam centre of the inner region of Fig. 3.11 (mm; 'approximated as a circular area', radius not given): the fallback of inner_from ridges", type: number, exclusiveMinimum: 0, default: 20.0}
      mixing_lengths: {description: "L of the mixing measure (mm; thesis 0.8125 = W/150 to 15 = W/8)", type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, default: [0.8125, 1.625, 3.25, 7.5, 15.0]}
      map_length: {description: "L of the M maps of Figs. 3.10-3.11 (mm; thesis 3.25)", type: number, exclusiveMinimum: 0, default: 3.25}
      map_time: {description: "time of the M maps and the 500 s panels (s)", type: number, minimum: 0, default: 500}
      counter_time: {description: "time of the counter-rotating colouring panel (s; thesis 245)", type: number, minimum: 0, default: 245}
      slope_window: {description: "the slope of mean M is fitted over 0 <= t <= this (s): the early rise whose order in L the thesis compares", type: number, exclusiveMinimum: 0, default: 250}
      plateau_fraction: {description: "a curve of mean M has reached its plateau when it first reaches this fraction of its final value", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.95}
      ceiling_seed: {description: "seed of the random permutation of each colouring whose mean M is the ceiling M_ceil a perfectly mixed state reads at each L; curves are judged on (M - M0) / (M_ceil - M0)", type: integer, minimum: 0, default: 2009}
      min_length_dp: {description: "length scales below this many particle spacings are not resolved by a run: its curves at them are drawn but judged on nothing", type: number, minimum: 0, default: 1.5}
  report:
    type: object
    additionalProperties: false
    default: {}
    properties:
      title:
        type: string
        default: "sphmix: Turbulence and Viscous Mixing using SPH, regenerated"
