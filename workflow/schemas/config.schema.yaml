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
    kernel: {type: string, enum: [cubic_spline, wendland_c2, generalised_cubic]}
    q0: {type: number, exclusiveMinimum: 0, maximum: 2}
    h_over_dp: {type: number, minimum: 0.5}
    viscosity: {type: string, enum: [monaghan_signal, monaghan_gingold, cleary, morris, none]}
    sound_speed: {type: number, exclusiveMinimum: 0}
    density: {type: string, enum: [continuity, summation]}
    reinit_every: {type: integer, minimum: 0}
    rho0_ratio: {type: number, exclusiveMinimum: 0}
    anticlump: {type: number, minimum: 0}
    anticlump_n: {type: integer, minimum: 1}
    shifting: {type: number, minimum: 0}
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
    diag_every: {type: integer, minimum: 1}
    checkpoint_interval: {type: number, minimum: 0}
    max_steps: {type: integer, minimum: 1}
    allow_stiff: {type: boolean}
    density_bound: {type: number, exclusiveMinimum: 0}
    wall_layers: {type: integer, minimum: 1}
    wall_order: {type: integer, enum: [0, 1]}
    wall_beta_max: {type: number, minimum: 1}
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

  couette_params:
    type: object
    additionalProperties: false
    properties:
      <<: [*common, *channel]
      wall_speed: {type: number}

  poiseuille_params:
    type: object
    additionalProperties: false
    properties:
      <<: [*common, *channel]
      body_force: {type: number}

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

  resolutions:
    description: resolution ladder (particles across the domain), strictly increasing
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 4}

  variant_list:
    description: names of validation.variants to run for this scene (default all)
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string}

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
        default: 0.05
      taylor_green_nx:
        description: resolution at which the decay-rate target applies
        type: integer
        minimum: 4
        default: 50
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
              params: {$ref: "#/definitions/taylor_green_params", default: {}}
          couette:
            type: object
            additionalProperties: false
            required: [resolutions]
            properties:
              resolution_key: {type: string, enum: [ny], default: ny}
              resolutions: {$ref: "#/definitions/resolutions"}
              variants: {$ref: "#/definitions/variant_list"}
              params: {$ref: "#/definitions/couette_params", default: {}}
          poiseuille:
            type: object
            additionalProperties: false
            required: [resolutions]
            properties:
              resolution_key: {type: string, enum: [ny], default: ny}
              resolutions: {$ref: "#/definitions/resolutions"}
              variants: {$ref: "#/definitions/variant_list"}
              params: {$ref: "#/definitions/poiseuille_params", default: {}}
          lid_driven_cavity:
            type: object
            additionalProperties: false
            required: [resolutions]
            properties:
              resolution_key: {type: string, enum: [nx], default: nx}
              resolutions: {$ref: "#/definitions/resolutions"}
              variants: {$ref: "#/definitions/variant_list"}
              params: {$ref: "#/definitions/lid_driven_cavity_params", default: {}}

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

  report:
    type: object
    additionalProperties: false
    default: {}
    properties:
      title:
        type: string
        default: "sphmix: Turbulence and Viscous Mixing using SPH, regenerated"
