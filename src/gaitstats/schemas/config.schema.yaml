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
        default: {}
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
  controller_log: {$ref: "#/$defs/reader", default: {rate_hz: 200.0}, description: "Prosthesis controller logs (200 Hz)."}
  treadmill:
    description: "Treadmill GRF CSV exports (and the unloaded-offset search used for C3D plates too)."
    type: object
    default: {rate_hz: 1000.0}
    additionalProperties: false
    required: [rate_hz]
    properties:
      rate_hz: {$ref: "#/$defs/rate_hz"}
      rate_tolerance_pct: {$ref: "#/$defs/rate_tolerance_pct", default: 1.0}
      rename: {$ref: "#/$defs/rename", default: {}}
      scale: {$ref: "#/$defs/scale", default: {}}
      offset:
        type: object
        default: {}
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
    default: {rate_hz: 90.0}
    additionalProperties: false
    required: [rate_hz]
    properties:
      rate_hz: {$ref: "#/$defs/rate_hz"}
      rate_tolerance_pct: {type: number, minimum: 0, maximum: 50, default: 2.0,
                           description: "Largest accepted difference between measured and declared rate, % (the loggers drift more than the controller)."}
      rename: {$ref: "#/$defs/rename", default: {}}
      scale: {$ref: "#/$defs/scale", default: {}}
      saturation_min_s: {type: number, exclusiveMinimum: 0, default: 0.5,
                         description: "Time at the sensor maximum that counts as saturation, s."}
  alignment:
    type: object
    default: {}
    additionalProperties: false
    description: "Controller-log to capture clock alignment."
    properties:
      heel_strikes:
        type: object
        default: {}
        additionalProperties: false
        properties:
          match_tolerance_s: {type: number, exclusiveMinimum: 0, default: 0.06, description: "Events match when this close, s."}
          min_matched: {type: integer, minimum: 1, default: 3, description: "Fewest matched heel strikes."}
          max_residual_rms_s: {type: number, exclusiveMinimum: 0, default: 0.03, description: "Largest accepted RMS residual, s."}
      sync:
        type: object
        default: {}
        additionalProperties: false
        properties:
          match_tolerance_s: {type: number, exclusiveMinimum: 0, default: 0.02, description: "Pulses match when this close, s."}
          max_residual_rms_s: {type: number, exclusiveMinimum: 0, default: 0.005, description: "Largest accepted RMS residual, s."}
      file_events:
        type: object
        default: {}
        additionalProperties: false
        description: "C3D-only trials: which plate carries the device foot, from the file's own Foot Strike events."
        properties:
          match_tolerance_s: {type: number, exclusiveMinimum: 0, default: 0.05, description: "A file event matches a plate's load onset this close, s."}
          min_matched: {type: integer, minimum: 1, default: 2, description: "Fewest matched events the plate needs."}
      joint_angle:
        type: object
        default: {}
        additionalProperties: false
        description: "Refinement of a heel-strike offset by matching the logged and the marker ankle angle (no sync pulse)."
        properties:
          search_s: {type: number, exclusiveMinimum: 0, default: 0.02, description: "Shifts tried either side of the heel-strike offset, s."}
          fit_scale: {type: boolean, default: true, description: "Fit a scale factor between the two angles as well as a bias."}
          min_samples: {type: integer, minimum: 10, default: 100, description: "Fewest overlapping samples."}
          min_r_squared: {type: number, minimum: 0, maximum: 1, default: 0.5, description: "Least R^2 of the angle match."}
  filter:
    type: object
    default: {}
    additionalProperties: false
    properties:
      kinematics: {$ref: "#/$defs/lowpass", default: {cutoff_hz: 20.0}, description: "Joint angles and velocities (thesis ch. 4: 20 Hz)."}
      kinetics: {$ref: "#/$defs/lowpass", default: {cutoff_hz: 20.0}, description: "Joint torques and moments (thesis ch. 4: 20 Hz)."}
      grf: {$ref: "#/$defs/lowpass", default: {cutoff_hz: 20.0}, description: "Ground reaction forces (thesis ch. 4: 20 Hz)."}
      brace_force: {$ref: "#/$defs/lowpass", default: {cutoff_hz: 10.0}, description: "Brace strap forces (thesis ch. 5: 10 Hz)."}
  events:
    type: object
    default: {}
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
    default: {}
    additionalProperties: false
    properties:
      n_points: {type: integer, minimum: 11, maximum: 1001, default: 101, description: "Samples per cycle, 0-100 % inclusive."}
      outlier_max_robust_z: {type: number, exclusiveMinimum: 0, default: 3.5,
                             description: "Cycle-duration outlier rule: |duration - median| / (1.4826 MAD) above this flags a cycle."}
  lyapunov:
    type: object
    default: {}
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
    default: {}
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
