$schema: "https://json-schema.org/draft/2020-12/schema"
title: gaitstats config/config.yaml
type: object
additionalProperties: false
required: [raw_dir, studies]
$defs:
  rate_hz: {type: number, exclusiveMinimum: 0, description: "Declared sampling rate of the file kind, Hz."}
  rate_tolerance_pct: {type: number, minimum: 0, maximum: 50, default: 1.0,
                       description: "Largest accepted difference between measured and declared rate, %."}
  rename: {type: object, additionalProperties: {type: string}, default: {},
           description: "Map from a lab's column name to the gaitstats column name (docs/raw-data.md §5)."}
  scale: {type: object, additionalProperties: {type: number}, default: {},
          description: "Factor applied to a gaitstats column after renaming, to reach SI units."}
  reader:
    type: object
    additionalProperties: false
    properties:
      rate_hz: {type: number, exclusiveMinimum: 0, description: "Declared sampling rate of the file kind, Hz."}
      rate_tolerance_pct: {type: number, minimum: 0, maximum: 50, default: 1.0,
                           description: "Largest accepted difference between measured and declared rate, %."}
      rename: {type: object, additionalProperties: {type: string}, default: {},
               description: "Map from a lab's column name to the gaitstats column name (docs/raw-data.md §5)."}
      scale: {type: object, additionalProperties: {type: number}, default: {},
              description: "Factor applied to a gaitstats column after renaming, to reach SI units."}
    required: [rate_hz]
  lowpass:
    type: object
    additionalProperties: false
    required: [cutoff_hz]
    properties:
      cutoff_hz: {type: number, exclusiveMinimum: 0,
                  description: "-3 dB frequency of one Butterworth pass, Hz; must be below Nyquist."}
      order: {type: integer, minimum: 1, maximum: 8, default: 2, description: "Order of one pass."}
  study:
    type: object
    additionalProperties: false
    required: [title, within, conditions]
    properties:
      title: {type: string}
      within: {type: string, description: "Condition label used as the within-subject factor of the statistics."}
      baseline: {type: string, description: "Level of `within` that other levels are normalised to (not tested)."}
      cycles:
        type: object
        additionalProperties: false
        description: "Which cycles of each trial the metrics use: `count` consecutive usable cycles from index `first`."
        properties:
          first: {type: integer, minimum: 0, default: 0}
          count: {type: [integer, "null"], minimum: 1, default: null, description: "null: all usable cycles."}
      lyapunov: {type: boolean, default: false, description: "Estimate the toe-off Lyapunov exponent of each trial (thesis §3.3.4)."}
      stats_metrics:
        type: array
        items: {type: string}
        default: []
        description: "Metric columns tested with Shapiro-Wilk, RM-ANOVA and Fisher LSD across subjects."
      healthy_speed_group:
        enum: [VerySlow, Slow, Free, Fast, VeryFast]
        description: "Speed group of the healthy reference used to normalise gait metrics (thesis fig. 3.8)."
      conditions:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          required: [type]
          properties:
            type: {enum: [string, number]}
            levels: {type: array, minItems: 1}
properties:
  raw_dir: {type: string, default: raw, description: "Folder holding one folder per subject; read-only."}
  controller_log: {$ref: "#/$defs/reader", description: "Prosthesis controller logs (200 Hz)."}
  treadmill:
    description: "Treadmill GRF CSV exports (and the unloaded-offset search used for C3D plates too)."
    type: object
    additionalProperties: false
    required: [rate_hz]
    properties:
      rate_hz: {$ref: "#/$defs/rate_hz"}
      rate_tolerance_pct: {$ref: "#/$defs/rate_tolerance_pct"}
      rename: {$ref: "#/$defs/rename"}
      scale: {$ref: "#/$defs/scale"}
      offset:
        type: object
        additionalProperties: false
        description: "Unloaded-offset search per belt (quiet swing periods)."
        properties:
          window_s: {type: number, exclusiveMinimum: 0, default: 0.05, description: "Window of the quiet-level search, s."}
          band_N: {type: number, exclusiveMinimum: 0, default: 20.0, description: "Half-width of the quiet band above the unloaded level, N."}
          max_offset_N: {type: number, exclusiveMinimum: 0, default: 100.0, description: "Largest believable unloaded offset, N (also the sign check)."}
          min_quiet_s: {type: number, exclusiveMinimum: 0, default: 0.2, description: "Least total quiet time needed, s."}
  brace_force:
    description: "Brace strap-force logs (90 Hz)."
    type: object
    additionalProperties: false
    required: [rate_hz]
    properties:
      rate_hz: {$ref: "#/$defs/rate_hz"}
      rate_tolerance_pct: {$ref: "#/$defs/rate_tolerance_pct"}
      rename: {$ref: "#/$defs/rename"}
      scale: {$ref: "#/$defs/scale"}
      saturation_min_s: {type: number, exclusiveMinimum: 0, default: 0.5,
                         description: "Time at the sensor maximum that counts as saturation, s."}
  alignment:
    type: object
    additionalProperties: false
    description: "Controller-log to capture clock alignment."
    properties:
      heel_strikes:
        type: object
        additionalProperties: false
        properties:
          match_tolerance_s: {type: number, exclusiveMinimum: 0, default: 0.06, description: "Events match when this close, s."}
          min_matched: {type: integer, minimum: 1, default: 3, description: "Fewest matched heel strikes."}
          max_residual_rms_s: {type: number, exclusiveMinimum: 0, default: 0.03, description: "Largest accepted RMS residual, s."}
      sync:
        type: object
        additionalProperties: false
        properties:
          match_tolerance_s: {type: number, exclusiveMinimum: 0, default: 0.02, description: "Pulses match when this close, s."}
          max_residual_rms_s: {type: number, exclusiveMinimum: 0, default: 0.005, description: "Largest accepted RMS residual, s."}
  filter:
    type: object
    additionalProperties: false
    properties:
      kinematics: {$ref: "#/$defs/lowpass"}
      kinetics: {$ref: "#/$defs/lowpass"}
      grf: {$ref: "#/$defs/lowpass"}
      brace_force: {$ref: "#/$defs/lowpass"}
  events:
    type: object
    additionalProperties: false
    properties:
      toe_off_fraction_of_body_weight: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.1,
                                        description: "Toe-off when the vertical GRF falls below this fraction of body weight (thesis §2.1)."}
      min_contact_s: {type: number, minimum: 0, default: 0.2, description: "Shortest accepted contact, s."}
      min_swing_s: {type: number, minimum: 0, default: 0.1, description: "Shortest accepted swing, s."}
      heel_strike_threshold_N: {type: number, exclusiveMinimum: 0, default: 20.0,
                                description: "Heel strike = the last sample at or below this load before a contact, N."}
      controller_debounce_s: {type: number, minimum: 0, default: 0.05,
                              description: "Shortest heel-sensor contact or gap that counts, s."}
  cycles:
    type: object
    additionalProperties: false
    properties:
      n_points: {type: integer, minimum: 11, maximum: 1001, default: 101, description: "Samples per cycle, 0-100 % inclusive."}
      outlier_max_robust_z: {type: number, exclusiveMinimum: 0, default: 3.5,
                             description: "Cycle-duration outlier rule: |duration - median| / (1.4826 MAD) above this flags a cycle."}
  lyapunov:
    type: object
    additionalProperties: false
    properties:
      scale: {enum: [sd, raw], default: sd,
              description: "Scale each toe-off axis by the SD of its continuous signal over the analysed cycles (sd) or use rad and rad/s (raw)."}
      fit_window: {type: [array, "null"], items: {type: integer, minimum: 0}, minItems: 2, maxItems: 2, default: null,
                   description: "Pair indices [a, b] (inclusive) of the ln d_k fit; null: all pairs."}
  healthy_reference:
    type: [string, "null"]
    default: null
    description: "CSV of healthy reference values (metric, speed_group, mean, sd); null: the bundled Schwartz 2008 table (children)."
  stats:
    type: object
    additionalProperties: false
    properties:
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05, description: "Significance level."}
      lsd: {enum: [paired, pooled], default: paired, description: "Fisher LSD definition (see README)."}
      correction: {enum: [none, greenhouse-geisser, huynh-feldt], default: none,
                   description: "Sphericity correction whose p protects the LSD post-hoc; all are reported."}
  studies:
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[a-z0-9_]+$"}
    additionalProperties: {$ref: "#/$defs/study"}
