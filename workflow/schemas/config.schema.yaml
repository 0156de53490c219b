$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Sweep configuration of the membrane-flutter study (config/*.yaml). Checked first by
  solver.study.scenes.check_config / Sweep (messages naming the bad key or scene), then by this schema
  through snakemake.utils.validate. The Case fields listed under $defs/overrides must match
  solver.case.Case (tests/test_scenes.py checks it); ranges of single values are checked by Case.
type: object
additionalProperties: false
required: [scenes]
properties:
  defaults:
    description: Case overrides shared by every scene (the knob block of the reduced config).
    $ref: "#/$defs/overrides"
  scenes:
    description: One recipe per figure; name -> scene.
    type: object
    minProperties: 1
    propertyNames:
      pattern: "^[A-Za-z0-9_-]+$"
      not: {enum: [outcomes, runs, paper_check, attractors]}
    additionalProperties: {$ref: "#/$defs/scene"}
  cost:
    description: Constants of solver.study.cost.estimate_runtime_minutes / estimate_mem_mb.
    type: object
    additionalProperties: false
    properties:
      seconds_per_interaction: {type: number, minimum: 0}
      seconds_per_point2: {type: number, minimum: 0}
      seconds_per_iteration: {type: number, minimum: 0}
      iterations_per_step: {type: number, minimum: 0}
      iterations_per_decade: {type: number, minimum: 0}
      iterations_per_order: {type: number, minimum: 0}
      refactorizations: {type: number, minimum: 0}
      refactorizations_per_step: {type: number, minimum: 0}
      seconds_per_point3: {type: number, minimum: 0}
      eigen_seconds_per_point: {type: number, minimum: 0}
      newton_seconds_per_start: {type: number, minimum: 0}
      deflected_applications: {type: number, minimum: 0}
      deflected_iterations_per_step: {type: number, minimum: 0}
      deflected_jacobian_seconds: {type: number, minimum: 0}
      steady_states_per_cell: {type: number, minimum: 0}
      adaptive_steps_per_time: {type: array, minItems: 3, maxItems: 3, items: {type: number, minimum: 0}}
      adaptive_step_cost: {type: number, minimum: 0}
      overhead_minutes: {type: number, minimum: 0}
      safety_factor: {type: number, minimum: 0}
      min_runtime_minutes: {type: number, minimum: 0}
      max_runtime_minutes: {type: number, minimum: 0}
      mem_mb_base: {type: number, minimum: 0}
  classify:
    description: Thresholds of solver.study.outcomes (DEFAULTS).
    type: object
    additionalProperties: {type: number, minimum: 0}
  simulator:
    description: "'module:function' that runs one case (default solver:simulate)."
    type: string
    pattern: "^[^:]+:[^:]+$"
  on_error:
    description: "fail: an exception raised by the simulator fails the job; record: store status 'error'."
    enum: [fail, record]
  threads_per_run:
    type: integer
    minimum: 1

$defs:
  log10:
    type: object
    additionalProperties: false
    required: [log10]
    properties:
      log10: {type: number}
  number:
    anyOf:
      - {type: number}
      - {$ref: "#/$defs/log10"}
  positive:
    anyOf:
      - {type: number, exclusiveMinimum: 0}
      - {$ref: "#/$defs/log10"}
  positive_or_null:
    anyOf:
      - {type: "null"}
      - {$ref: "#/$defs/positive"}
  nonnegative:
    anyOf:
      - {type: number, minimum: 0}
      - {$ref: "#/$defs/log10"}
  overrides:
    type: object
    additionalProperties: false
    properties: &case_properties
      bc: {enum: [FFFF, FRFR]}
      ic: {enum: [skewed, symmetric, flat, state]}
      R1: {$ref: "#/$defs/positive_or_null"}
      R3: {$ref: "#/$defs/positive"}
      bending: {$ref: "#/$defs/nonnegative"}
      T0: {$ref: "#/$defs/positive_or_null"}
      T0c: {$ref: "#/$defs/positive_or_null"}
      T0s: {$ref: "#/$defs/positive_or_null"}
      nu: {anyOf: [{type: number, minimum: 0, maximum: 0.5}, {$ref: "#/$defs/log10"}]}
      chi: {$ref: "#/$defs/positive"}
      sigma: {$ref: "#/$defs/nonnegative"}
      eta: {$ref: "#/$defs/positive"}
      skew: {$ref: "#/$defs/nonnegative"}
      mode:
        anyOf:
          - {type: "null"}
          - {type: array, minItems: 2, maxItems: 2, items: {type: integer, minimum: 0}}
      mode_amplitude: {$ref: "#/$defs/nonnegative"}
      asymmetry_seed: {$ref: "#/$defs/number"}
      perturbation_seed: {type: integer, minimum: 0}
      perturbation_amplitude: {$ref: "#/$defs/nonnegative"}
      start_run: {type: string, pattern: "^[0-9a-f]{16}$"}
      start_t:
        anyOf:
          - {$ref: "#/$defs/nonnegative"}
          - {type: "null"}
      n_chord: {type: integer, minimum: 2}
      n_span: {type: integer, minimum: 2}
      dt: {anyOf: [{$ref: "#/$defs/positive"}, {const: adaptive}]}
      step_control: {enum: [fixed, adaptive]}
      rtol: {$ref: "#/$defs/positive"}
      atol: {$ref: "#/$defs/positive"}
      dt_min: {anyOf: [{type: "null"}, {$ref: "#/$defs/positive"}]}
      dt_max: {anyOf: [{type: "null"}, {$ref: "#/$defs/positive"}]}
      t_end: {$ref: "#/$defs/positive"}
      wake_length: {$ref: "#/$defs/positive"}
      wake_coarsening: {$ref: "#/$defs/nonnegative"}
      wake_near: {$ref: "#/$defs/nonnegative"}
      fluid_update: {enum: [per_step, wake_per_step, iterate]}
      panel_scheme: {enum: [cubic_te, cubic, bound_cubic, bilinear, split_te, split_ring]}
      chord_clustering: {type: number, minimum: 0, maximum: 1}
      pressure: {enum: [bernoulli, te_zero]}
      tol: {$ref: "#/$defs/positive"}
      max_iter: {type: integer, minimum: 1}
      predictor_order: {type: integer, minimum: 2, maximum: 8}
      max_halvings: {type: integer, minimum: 0}
      compression_limit: {$ref: "#/$defs/nonnegative"}
      on_compression: {enum: [record, stop]}
      solver: {enum: [broyden, newton]}
      fluid: {enum: [vortex_lattice, none]}
      membrane: {enum: [dynamic, prescribed]}
      strain: {enum: [green_lagrange, linearized]}
      wrinkling: {enum: [none, tension_field]}
      inplane: {type: boolean}
      kinematics: {type: string}
      alpha_deg: {$ref: "#/$defs/number"}
      stop: {enum: [t_end, growth_measured, settled]}
      stop_growth: {$ref: "#/$defs/positive"}
      settle_every: {$ref: "#/$defs/positive"}
      settle_tol: {$ref: "#/$defs/positive"}
      output_every: {type: integer, minimum: 1}
      checkpoint_every: {type: integer, minimum: 1}
  axis:
    description: "a list of values, {log10: [k, ...]} or {log10_range: [start, stop, step]}"
    oneOf:
      - {type: array, minItems: 1, uniqueItems: true}
      - type: object
        additionalProperties: false
        required: [log10]
        properties:
          log10: {type: array, minItems: 1, uniqueItems: true, items: {type: number}}
      - type: object
        additionalProperties: false
        required: [log10_range]
        properties:
          log10_range: {type: array, minItems: 3, maxItems: 3, items: {type: number}}
  scene:
    type: object
    additionalProperties: false
    required: [kind]
    properties:
      kind:
        enum: [phase_mosaic, zasymm_mosaic, stability_map, stability_boundary, zcenter_mosaic, detail,
               ic_comparison, movie, accuracy, paper_check, attractors]
      description: {type: string}
      fixed: {$ref: "#/$defs/overrides"}
      points:
        description: Case overrides per point (in a paper_check scene each with its claim, below)
        type: array
        minItems: 1
        items: {type: object}
      variants:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/overrides"}
      axes:
        type: object
        propertyNames: {$ref: "#/$defs/case_field"}
        additionalProperties: {$ref: "#/$defs/axis"}
      plot:
        description: options of the kind (solver.study.scenes.KINDS)
        type: object
      ensemble:
        description: the starts of every cell of an attractors scene (solver.study.attractors)
        type: object
        additionalProperties: false
        properties:
          ics: {type: array, items: {enum: [skewed, symmetric, flat]}}
          asymmetry_seeds: {type: array, items: {type: number, exclusiveMinimum: 0}}
          seed_ics: {type: array, items: {enum: [skewed, symmetric, flat]}}
          perturbations: {type: integer, minimum: 0}
          perturbation_amplitude: {type: number, exclusiveMinimum: 0}
    if: {properties: {kind: {const: paper_check}}}
    then:
      description: a paper_check scene lists points with claims, and no axes or variants
      required: [points]
      properties:
        points: {items: {$ref: "#/$defs/paper_point"}}
        axes: {not: {}}
        variants: {not: {}}
    else:
      properties:
        points: {items: {$ref: "#/$defs/overrides"}}
  paper_point:
    description: Case overrides plus the paper's claim(s) about that case (solver.study.paper_check)
    type: object
    additionalProperties: false
    required: [claim]
    properties:
      <<: *case_properties
      claim:
        anyOf:
          - {$ref: "#/$defs/claim"}
          - {type: array, minItems: 1, items: {$ref: "#/$defs/claim"}}
  claim:
    type: object
    additionalProperties: false
    required: [id, figure, quote, expect]
    properties:
      id: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
      figure: {type: [string, integer]}
      panel: {type: string}
      quote: {type: string, minLength: 1}
      note: {type: string}
      expect:
        description: quantity -> expected class(es) or window (solver.study.paper_check.QUANTITIES)
        type: object
        minProperties: 1
        propertyNames:
          enum: [stability, instability, long_time, symmetry, sidedness, waves, wave_direction,
                 growth_rate, growth_frequency, frequency, period, z_asymm_late, asymm_growth_rate,
                 z_center_mean, z_center_amp, travelling_index, wave_nodes, wave_speed, amplitude,
                 dz_mean, shape, switch_time]
        additionalProperties:
          anyOf:
            - {type: string}
            - {type: array, minItems: 1, items: {type: string}}
            - {type: object}
  case_field:
    enum: [bc, ic, R1, R3, bending, wrinkling, T0, T0c, T0s, nu, chi, sigma, eta, skew, mode, mode_amplitude, asymmetry_seed,
           perturbation_seed, perturbation_amplitude, start_run, start_t, n_chord,
           n_span, dt, step_control, rtol, atol, dt_min, dt_max, t_end, wake_length, wake_coarsening, wake_near, fluid_update, panel_scheme, chord_clustering, pressure, tol, max_iter, predictor_order, max_halvings, compression_limit, on_compression, solver, fluid, membrane, strain, inplane,
           kinematics, alpha_deg, stop, stop_growth, settle_every, settle_tol, output_every, checkpoint_every]
