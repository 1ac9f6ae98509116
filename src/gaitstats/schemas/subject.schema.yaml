$schema: "https://json-schema.org/draft/2020-12/schema"
$id: "https://gaitstats.example/schemas/subject.schema.yaml"
title: gaitstats subject.yaml (gaitstats-raw/1)
description: One subject of a gait-lab study and the manifest of its trials. See docs/raw-data.md.
type: object
additionalProperties: false
required: [format, id, sex, height_m, mass_kg, group, trials]
properties:
  format:
    const: gaitstats-raw/1
    description: Version of the raw-data format.
  id:
    type: string
    pattern: "^[A-Za-z0-9]+$"
    description: Subject id; must equal the folder name.
  simulated:
    type: boolean
    default: false
    description: True for data made by `gaitstats simulate`.
  sex:
    enum: [F, M, X]
    description: F (female), M (male) or X (other / not stated).
  age_years:
    type: [number, "null"]
    minimum: 0
    maximum: 120
    description: Age in years.
  height_m:
    type: number
    exclusiveMinimum: 0.5
    maximum: 2.5
    description: Standing height, m.
  mass_kg:
    type: number
    exclusiveMinimum: 10
    maximum: 300
    description: Body mass, kg (with the prosthesis). Used for W/kg and the 10 % body-weight toe-off rule.
  group:
    enum: [able-bodied, transfemoral amputee, transtibial amputee, other]
    description: Subject group.
  device_side:
    enum: [left, right, null]
    description: Side of the prosthesis, L-shape simulator or brace.
  analysed_side:
    enum: [left, right, both, null]
    description: >-
      Which side's gait cycles are analysed. Default: the device side when there is a device, else both
      (every table then has a side column; the statistics average a subject's sides).
  knee_width_m:
    type: [number, "null"]
    exclusiveMinimum: 0.03
    maximum: 0.25
    description: Knee width at the joint line, m (brace studies).
  notes:
    type: [string, "null"]
  settings: {$ref: "#/$defs/settings"}
  trials:
    type: array
    minItems: 1
    items: {$ref: "#/$defs/trial"}
$defs:
  settings:
    type: object
    additionalProperties: false
    description: >-
      This subject's (or, inside a trial, this trial's) values of config settings that differ between labs and
      recordings; they override config/config.yaml for this subject's job only (a trial's over the subject's),
      so changing them re-runs this subject alone. Each section takes the keys of the config section of the same
      name (docs/configuration.md).
    properties:
      analysed_side:
        enum: [left, right, both]
        description: Which side's cycles are analysed (as the subject's analysed_side, for this trial or subject).
      events: {type: object, description: "Keys of config `events`, e.g. {source: auto}."}
      markers: {type: object, description: "Keys of config `markers`: {preset: ..., map: {left_heel: L_FCC, ...}}."}
      model_outputs: {type: object, description: "Keys of config `model_outputs`: {preset: ..., map: {...}}."}
  path:
    type: string
    pattern: "^[^/][^\\\\]*$"
    description: Path relative to the subject folder.
  trial:
    type: object
    additionalProperties: false
    required: [id, study, conditions, files]
    properties:
      id:
        type: string
        pattern: "^[A-Za-z0-9_]+$"
      study:
        type: string
        pattern: "^[a-z0-9_]+$"
        description: A study declared under `studies:` in config/config.yaml.
      conditions:
        type: object
        additionalProperties: {type: [string, number]}
        description: Condition labels of the trial, as the study declares them.
      files:
        type: object
        additionalProperties: false
        minProperties: 1
        properties:
          c3d: {$ref: "#/$defs/path"}
          treadmill: {$ref: "#/$defs/path"}
          controller_log: {$ref: "#/$defs/path"}
          brace_force: {$ref: "#/$defs/path"}
      rate_hz:
        type: object
        additionalProperties: false
        description: >-
          Declared sampling rate of this trial's file of a kind, Hz, overriding the config's `<kind>.rate_hz` for
          this trial (another lab's export at its own rate); the measured rate is checked against it with the
          config's `rate_tolerance_pct`. Keys: the file kinds that have a declared rate.
        properties:
          treadmill: {type: number, exclusiveMinimum: 0, description: "Treadmill export rate, Hz."}
          controller_log: {type: number, exclusiveMinimum: 0, description: "Controller log rate, Hz."}
          brace_force: {type: number, exclusiveMinimum: 0, description: "Brace strap-force log rate, Hz."}
      settings: {$ref: "#/$defs/settings"}
      belt_sides:
        type: object
        description: >-
          Which side's foot walks on each belt, for trials whose files do not say (e.g. {belt1: left, belt2:
          right}); keys are the belt names of the treadmill file.
        propertyNames: {pattern: "^belt[0-9]+$"}
        additionalProperties: {enum: [left, right]}
      measurements:
        type: object
        additionalProperties: false
        properties:
          time_offset_s: {type: [number, "null"], description: "Controller-log time minus C3D time, s."}
          sync_channel: {type: [string, "null"], description: "C3D analog label of the sync pulse."}
          brace_f0_top_N: {type: number, exclusiveMinimum: 0, description: "Fit force, top strap, N."}
          brace_f0_bottom_N: {type: number, exclusiveMinimum: 0, description: "Fit force, bottom strap, N."}
          migration_mm: {type: number, minimum: 0, description: "Brace migration after the trial, mm."}
          n_cycles_expected: {type: integer, minimum: 1}
          belt_speed_m_s: {type: number, minimum: 0, maximum: 5, description: "Treadmill belt speed, m/s."}
      exclude_cycles:
        type: array
        description: >-
          Gait cycles of the trial left out of every metric, curve and statistic, by number (0 = the first
          cycle of the trial's cycle table), each with the reason; the cycle table keeps them with the reason
          in its excluded column.
        items:
          type: object
          additionalProperties: false
          required: [cycle, reason]
          properties:
            cycle: {type: integer, minimum: 0}
            reason: {type: string, minLength: 1}
            side: {enum: [left, right], description: "Whose cycle (needed when both sides are analysed)."}
      exclude:
        type: [string, "null"]
        minLength: 1
        description: >-
          Why the trial is left out of the analysis (e.g. "marker dropout in cycles 3-9"). Its files are
          not read; the studies, statistics and figures go on without it; results/report/excluded.csv
          lists it with the reason.
      notes:
        type: [string, "null"]
