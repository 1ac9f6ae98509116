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
      requires:
        type: array
        default: []
        uniqueItems: true
        items:
          enum: [ankle_angle, ankle_moment, ankle_power, knee_angle, knee_moment, knee_power, grf, heel_markers]
        description: >-
          What every trial of the study must give (docs/raw-data.md "What your C3D needs"): a trial without it
          is refused by name at validate and in its subject's job, instead of entering the study without it.
      stats_metrics:
        type: array
        items: {type: string}
        default: []
        description: "Metric columns tested with Shapiro-Wilk, RM-ANOVA and Fisher LSD across subjects."
      healthy_speed_group:
        enum: [auto, VerySlow, Slow, Free, Fast, VeryFast]
        description: >-
          Normalise gait metrics by the healthy reference (thesis fig. 3.8): auto interpolates it at each
          trial's dimensionless speed v/sqrt(g * 0.53 height) (needs a speed_m_s condition); a group name
          uses that group.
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
  controller_log:
    description: "Prosthesis controller logs (200 Hz)."
    type: object
    default: {rate_hz: 200.0}
    additionalProperties: false
    required: [rate_hz]
    properties:
      rate_hz: {$ref: "#/$defs/rate_hz"}
      rate_tolerance_pct: {$ref: "#/$defs/rate_tolerance_pct", default: 1.0}
      rename: {$ref: "#/$defs/rename", default: {}}
      scale: {$ref: "#/$defs/scale", default: {}}
      states:
        type: [array, "null"]
        items: {type: integer}
        minItems: 1
        uniqueItems: true
        default: null
        description: >-
          The states of the controller's finite-state machine, as logged in the state column: AMPRO II
          numbers its stance states 1, 2, 3 and swing 0 (thesis section 3.2, table 3.1: up to three stance
          sections before the stance end at phase 0.63; section 4.2: flat foot, heel off, toe off and swing).
          A state outside this list stops the trial. null: not declared (any integer is accepted).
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
      clip_min_flat_tops:
        type: [integer, "null"]
        minimum: 2
        default: 3
        description: >-
          Separate peaks held flat (two or more consecutive samples) at the log's maximum that mark a clipped
          sensor. A strap force peaks at a new height in each of the 40 leg raises and every stride (thesis
          section 5.4.2), so its maximum is reached once (one sample in every bundled log); 3 leaves room for a
          coarse ADC step hit twice by chance. null: not checked.
      clip_top_excess:
        type: number
        minimum: 1
        default: 3.0
        description: >-
          With clip_min_flat_tops: samples at the maximum / samples at the next lower value that mark a cut
          (a pile-up at the limit). A quantised peak thins out towards its top: at most 2.0 in the 80 bundled
          strap logs rounded to 0.01, 0.5, 1 or 2 N steps; a cut at the 99.9th percentile gives 5 or more.
  c3d:
    description: "C3D files (the reader's settings)."
    type: object
    default: {}
    additionalProperties: false
    properties:
      model_outputs_per_kg:
        enum: [auto, true, false]
        default: auto
        description: >-
          Whether the moment and power model outputs are per kg of body mass. Plug-in Gait, pyCGM2 and
          Nexus write N.mm/kg and W/kg while POINT:MOMENT_UNITS / POWER_UNITS say Nmm / W; auto reads
          them per kg unless a value is too large to be (docs/raw-data.md, gaitstats.io.c3d.model_outputs).
  model_outputs:
    description: "Which C3D model outputs are the joint angles, moments and powers."
    type: object
    default: {}
    additionalProperties: false
    properties:
      use:
        type: boolean
        default: true
        description: >-
          false: leave the file's model outputs unread, as if the C3D had none (the trial then gives events,
          cycles, GRF and spatio-temporal results only; kinematics are reported absent).
      label_suffix:
        type: string
        default: ""
        description: >-
          Suffix of the model's labels: "" for Plug-in Gait (LAnkleAngles, LAnkleMoment, LAnklePower),
          "_CGM_2.4" for pyCGM2's CGM 2.4 outputs (LAnkleAngles_CGM_2.4).
  spatiotemporal:
    description: "Spatio-temporal parameters per cycle (gaitstats.metrics.spatiotemporal)."
    type: object
    default: {}
    additionalProperties: false
    properties:
      stationary_speed_m_s:
        type: number
        exclusiveMinimum: 0
        default: 0.2
        description: >-
          Below this mean travel speed of the heels over the trial the subject walks in place (a treadmill):
          stride length is then the heel's travel relative to the belt (belt speed x stride time added).
      belt_speed_condition:
        type: string
        default: speed_m_s
        description: >-
          The trial condition that holds a treadmill's belt speed in m/s (subject.yaml
          measurements.belt_speed_m_s overrides it).
  markers:
    description: >-
      Which marker labels of a C3D file are the heel, toe, pelvis, knee and ankle landmarks
      (gaitstats.io.c3d.marker_names; docs/raw-data.md "Marker names"). Overridable per subject or trial in
      subject.yaml `settings.markers`.
    type: object
    default: {}
    additionalProperties: false
    properties:
      preset:
        enum: [auto, none, plug_in_gait, cortex, qualisys, bts]
        default: auto
        description: >-
          Built-in label set: auto picks the one whose labels the file has most of (Plug-in Gait / Helen Hayes,
          Cortex, Qualisys IOR/CAST, BTS Davis); none uses the map alone. The ingest report says which was used.
      map:
        type: object
        default: {}
        description: >-
          Role -> the file's label, overriding the preset for that role, e.g. {left_heel: TLNG, right_heel: TLND}.
          Roles: left_/right_ heel, toe, first_metatarsal, fifth_metatarsal, asis, psis, greater_trochanter,
          lateral_knee, lateral_malleolus, and sacrum. Labels match ignoring case, spaces, dots, underscores and a subject
          prefix.
        propertyNames:
          enum: [left_heel, left_toe, left_first_metatarsal, left_fifth_metatarsal, left_asis, left_psis,
                 left_greater_trochanter, left_lateral_knee, left_lateral_malleolus, right_heel, right_toe,
                 right_first_metatarsal, right_fifth_metatarsal, right_asis, right_psis, right_greater_trochanter,
                 right_lateral_knee, right_lateral_malleolus, sacrum]
        additionalProperties: {type: string, minLength: 1}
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
      max_gap_s:
        type: number
        minimum: 0
        default: 0.1
        description: >-
          Gaps (NaN runs) inside a C3D file's model outputs up to this long are filled by linear
          interpolation before filtering, with a warning; a longer gap stays missing and the cycles it
          touches are excluded (kinematics) or lose their kinetics, with the reason in the cycle table.
          The NaN frames Nexus leaves at the ends of a trial are trimmed, s.
  plates:
    type: object
    default: {}
    additionalProperties: false
    description: >-
      Which foot is on which force plate (gaitstats.signals.foot_placement): a C3D file's foot markers against
      FORCE_PLATFORM:CORNERS during each foot's stance. A plate contact is clean when one foot, and only it,
      stands on the plate for its whole stance; cycles without a clean contact lose their kinetics and GRF
      (events from the file or the markers) or are excluded (events from that plate's force).
    properties:
      foot_margin_m: {type: number, minimum: 0, default: 0.01,
                      description: "A sole marker (heel, toe, metatarsal heads) this close to a plate's outline counts as the foot touching the plate, m."}
      match_tolerance_s: {type: number, exclusiveMinimum: 0, default: 0.1,
                          description: "Largest difference between a plate contact's start or end and the foot's heel strike or toe-off, s."}
      cop_max_distance_m: {type: number, exclusiveMinimum: 0, default: 0.1,
                           description: "A clean strike's centre of pressure lies within this of the foot's heel-toe marker line (median over the contact), m."}
      min_belt_contacts: {type: integer, minimum: 2, default: 3,
                          description: "A plate with at least this many contacts, all of one foot, is that foot's treadmill belt."}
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
      source:
        enum: [auto, file, force, controller, markers]
        default: auto
        description: >-
          Where gait events come from: file = the capture file's own events (Nexus Foot Strike / Foot Off,
          LHS/RTO ...; checked by hand, the best there are); force = detected on the GRF (load onset, toe-off
          below toe_off_fraction_of_body_weight), the controller's where a trial has no force data;
          controller = heel sensor and swing state; markers = heel and toe markers against the pelvis (Zeni et
          al. 2008); auto = the file's events when they cover the trial, else force (a treadmill belt per
          foot), else controller, else markers. The events table says which per event.
      file_min_strikes: {type: integer, minimum: 2, default: 3,
                         description: "auto: fewest heel strikes of the device side the file must hold."}
      file_min_span_fraction: {type: number, minimum: 0, maximum: 1, default: 0.5,
                               description: "auto: the file's heel strikes must span this fraction of the trial."}
  cycles:
    type: object
    default: {}
    additionalProperties: false
    properties:
      n_points: {type: integer, minimum: 11, maximum: 1001, default: 101, description: "Samples per cycle, 0-100 % inclusive."}
      outlier_max_robust_z: {type: number, exclusiveMinimum: 0, default: 3.5,
                             description: "Cycle-duration outlier rule: |duration - median| / (1.4826 MAD) above this flags a cycle."}
      stance_pct_band:
        type: array
        items: {type: number, minimum: 0, maximum: 100}
        minItems: 2
        maxItems: 2
        default: [45.0, 75.0]
        description: >-
          Plausible stance (toe-off) in % of the cycle; a cycle outside is excluded with the reason (a toe-off
          dated wrongly, e.g. by a foot on the other belt). Able-bodied walking: about 58-65 %.
  lyapunov:
    type: object
    default: {}
    additionalProperties: false
    properties:
      scale: {enum: [sd, raw], default: sd,
              description: "Scale each toe-off axis by the SD of its continuous signal over the analysed cycles (sd) or use rad and rad/s (raw)."}
      fit_window: {type: [array, "null"], items: {type: integer, minimum: 0}, minItems: 2, maxItems: 2, default: null,
                   description: "Pair indices [a, b] (inclusive) of the ln d_k fit; null: all pairs."}
  plausibility:
    type: object
    default: {}
    additionalProperties: false
    description: >-
      Plausible bands [low, high] of each quantity (docs/raw-data.md, "Plausibility checks"): a value outside
      its band stops the trial with a line naming the file, the column, the value, the band and the likely
      cause (x57.3: degrees; x1000: kN or mm; /2.2: pounds; /9.81: kgf; negative: sign). The bands come from
      Schwartz et al. 2008 (368 children, five speeds: the individual extremes of the ANOVA sheet, else the
      curves' mean +- 1 SD) widened by their own span on each side, so that adult, slow and prosthetic gait fit
      and a unit factor of 2.2 or more does not; they catch unit, sign and plumbing mistakes, not unusual gait.
    properties:
      joint_angle_rad:
        type: object
        default: {}
        additionalProperties: false
        description: "Joint angle, rad (ankle dorsiflexion +, knee flexion +)."
        properties:
          ankle: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [-1.95, 1.70],
                  description: "Ankle angle band, rad (-112 to 97 deg; Schwartz peaks -42 to 28 deg +- 70 deg)."}
          knee: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [-1.92, 3.14],
                 description: "Knee angle band, rad (-110 to 180 deg; Schwartz peaks -14 to 83 deg +- 97 deg)."}
      joint_velocity_rad_s:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [-20.0, 20.0]
        description: >-
          Joint angular velocity band, rad/s: twice the steepest slope of the Schwartz ankle and knee
          mean +- 1 SD curves (3.7 deg per % of the cycle) at a 0.7-s stride (9 rad/s).
      joint_moment_Nm_per_kg:
        type: object
        default: {}
        additionalProperties: false
        description: "Internal joint moment per kg of body mass, N.m/kg (plantarflexor / extensor +)."
        properties:
          ankle: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [-2.65, 4.25],
                  description: "Ankle band, N.m/kg (Schwartz -0.33 to 1.96 +- 2.29)."}
          knee: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [-3.0, 3.45],
                 description: "Knee band, N.m/kg (Schwartz -0.85 to 1.29 +- 2.14)."}
      joint_power_W_per_kg:
        type: object
        default: {}
        additionalProperties: false
        description: "Joint power per kg of body mass, W/kg (generated +)."
        properties:
          ankle: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [-7.7, 12.25],
                  description: "Ankle band, W/kg (Schwartz -1.05 to 5.59 +- 6.64)."}
          knee: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [-9.4, 7.9],
                 description: "Knee band, W/kg (Schwartz -3.64 to 2.11 +- 5.75)."}
      ankle_stance:
        type: object
        default: {}
        additionalProperties: false
        description: >-
          Sign of a controller log's ankle angle judged from the gait phase, on trials where it is the only
          ankle angle (gaitstats.plausibility.ankle_stance_sign_problem): refused only when dorsiflexion falls
          through mid-stance AND push-off absorbs power, each by more than its floor.
        properties:
          min_rise_rad:
            type: number
            minimum: 0
            default: 0.05
            description: >-
              Floor of the mid-stance change (mean angle at 60-80 % minus 10-25 % of stance), rad: 2.9 deg, a fifth
              of the smallest rise of Schwartz et al. 2008 (13.3 deg, free speed) and of the bundled logs (14.8 deg).
          min_push_off_W_per_kg:
            type: number
            minimum: 0
            default: 0.05
            description: >-
              Floor of the mean ankle power over the last 25 % of stance, W/kg: a fifth of the smallest of the
              bundled AMPRO II logs (0.26 W/kg, reference set D); healthy push-off peaks at 1-5 W/kg (Schwartz 2008).
      grf_peak_BW:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [0.3, 3.55]
        description: >-
          Largest vertical force of each belt or plate that is stepped on, body weights (mass_kg x g):
          Schwartz first vertical peaks 0.48 to 2.01 BW, +- their span 1.53 (lower end floored at 0.3).
      plate_body_weight_ratio:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [0.85, 1.15]
        description: >-
          Treadmill (or plates loaded throughout): mean total vertical force / (mass_kg x g). Over whole
          strides it is 1 (no net vertical acceleration); partial strides at the ends and a 10-deg slope
          (cos = 0.985) move it by a few %.
      strap_force_N:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [-10.0, 500.0]
        description: >-
          Brace strap force, N: a strap pulls, so not below the sensor's noise (-10 N); thesis ch. 5 peaks
          stay below 100 N, so 500 N is a fivefold margin (an ADC maximum such as 1023 is outside it).
      strap_fit_force_ratio:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [0.5, 2.0]
        description: >-
          Median strap force of the first 2 s of the log / the fit force measured after donning
          (measurements.brace_f0_top_N / _bottom_N): the same sensor at rest, so near 1 (kgf gives 0.1).
      migration_mm:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [1.0, 40.0]
        description: >-
          Brace migration after the trial, mm (0 is also accepted: no migration). Below 1 mm is below the
          resolution of the measurement (a value in cm). Above 40 mm: four times the 1-cm migration at which
          the thesis refitted the brace (section 5.4.2) and beyond the 29.6 mm a rigid pin-joint brace slides
          over a full knee flexion (figure 5.1); the bundled study's largest is 19.9 mm, so a value in mm
          written ten times too large (tenths of a mm, or cm taken for mm the other way) falls out.
      migration_baseline_ratio:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [0.15, 6.0]
        description: >-
          A constrained brace's migration / the subject's baseline (Control) brace's (thesis eq. 5.1: M + 1).
          Figure 5.8 has every constrained brace's mean M above 0 (ratio > 1); the bundled study spans 0.83 to
          3.7 and the simulator draws M >= -0.8 (ratio >= 0.2). A value in cm (or tenths of a mm) moves the
          ratio by a factor of 10.
      strap_fit_match_tolerance:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.05
        description: >-
          Relative difference accepted between a strap column's first 2 s and its own fit force when
          judging whether the top and bottom columns are swapped (checks.strap_order_problem): the braces
          were fitted to within 1 N (thesis section 5.4.1), 3-5 % of the 20-38 N fit forces; every bundled
          log is within 0.5 %. Swapped: each column more than twice this off its own fit force and within it
          of the other's.
      mass_kg:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [20.0, 250.0]
        description: "Body mass of an adult or adolescent gait-lab subject, kg."
      height_m:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [1.0, 2.3]
        description: "Body height, m."
      bmi_kg_per_m2:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [16.0, 40.0]
        description: >-
          mass_kg / height_m^2, kg/m^2: WHO adult classes from severe thinness (< 16) to class III obesity
          (>= 40), the usual exclusion limits of gait studies; a mass in pounds gives 2.2 times the BMI.
      flat_run_max_s:
        type: number
        exclusiveMinimum: 0
        default: 5.0
        description: >-
          Longest run of one repeated value accepted in a measured signal (angles, velocities, torques,
          belt forces, strap forces), s: a sensor stuck, clipped at a constant or unplugged.
      velocity_scale:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [0.8, 1.25]
        description: >-
          Logged angular velocity / time derivative of the logged angle (least-squares slope): 1 when
          both are in the same unit and sign (deg/s gives 57.3, a flipped sign -1).
      angle_scale:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [0.6, 1.6]
        description: >-
          C3D marker ankle angle / controller ankle angle (least-squares slope at the clock offset):
          marker and encoder angles differ by a few tens of %; degrees give 1/57.3, opposite signs -1.
      angle_bias_max_rad:
        type: number
        exclusiveMinimum: 0
        default: 0.35
        description: "Largest accepted constant difference between the C3D and the controller ankle angle, rad (20 deg)."
      n_cycles_tolerance:
        type: integer
        minimum: 0
        default: 2
        description: "Cycles found may differ from measurements.n_cycles_expected by this many without a warning."
  healthy_reference:
    type: [string, "null"]
    default: null
    description: "CSV of healthy reference values (metric, speed_group, mean, sd); null: the bundled Schwartz 2008 table (children)."
  impedance:
    type: object
    default: {}
    additionalProperties: false
    description: "Impedance functions derived from a reference family of gait curves (issue #20; results/impedance/, docs/impedance.md)."
    properties:
      reference:
        type: [string, "null"]
        default: schwartz2008_children
        description: >-
          Curves the impedance functions are derived from: schwartz2008_children (bundled: the five Schwartz 2008
          speed groups, typically developing children; velocity from an assumed leg length of 0.74 m), the path of
          a curves table of your own (columns condition, condition_value, stance_end_pct, cycle_pct and per joint
          angle, velocity and moment per kg; docs/impedance.md), or null to build no results/impedance/.
      mass_kg:
        type: number
        exclusiveMinimum: 0
        default: 70.0
        description: "Body mass, kg, for which the table 3.4 K and D bounds hold (they are divided by it for per-kg moments); it also scales the per-kg functions drawn over the published ones (N·m/rad)."
      theta_ref_bounds_deg:
        type: object
        default: {}
        additionalProperties: false
        description: "Bounds of theta_ref in the continuous fits, deg (table 3.4: ankle -12..12, knee 0..40; widened because the children's ankle at toe off leaves +-12 deg)."
        properties:
          ankle: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [-30.0, 30.0],
                  description: "Lower and upper ankle theta_ref bound, deg (dorsiflexion +)."}
          knee: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [0.0, 60.0],
                 description: "Lower and upper knee theta_ref bound, deg (flexion +)."}
      components: {type: integer, minimum: 1, maximum: 4, default: 2,
                   description: "PCA basis functions of K and D per joint (chapter 4: 2); at most the number of conditions."}
      weight_form: {enum: [constant, linear, quadratic, cubic], default: linear,
                    description: "Form of each weight function of the condition value (table 4.2 forms)."}
      discrete_condition:
        type: [string, "null"]
        default: null
        description: "Condition fitted with the discrete sets of table 3.1 (figs 3.1, A.1); null: the middle condition by value (Free for Schwartz 2008)."
      discrete_sets:
        type: array
        items: {enum: [A, B, C, D]}
        minItems: 1
        uniqueItems: true
        default: [A, B, C, D]
        description: "Table 3.1 reference-angle sets fitted to the discrete condition (section starts scaled to its toe off)."
      fit:
        type: object
        default: {}
        additionalProperties: false
        description: "Options of the continuous fits (eq. 3.11-3.20); the defaults are the thesis's method (issue #35)."
        properties:
          K_bounds_Nm_per_rad: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [20.0, 250.0],
                                description: "Lower and upper stiffness bound, N·m/rad, for a body of mass_kg (table 3.4, both joints); divided by mass_kg for per-kg moments."}
          D_bounds_Nms_per_rad: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [0.1, 3.0],
                                 description: "Lower and upper damping bound, N·m·s/rad, for a body of mass_kg (table 3.4)."}
          end_constraints: {type: boolean, default: true,
                            description: "Impose eq. 3.16-3.18 (theta_ref equals the data angle at 100 % and at toe off, slope within slope_c_rad); false leaves theta_ref only its bounds."}
          slope_c_rad: {type: number, exclusiveMinimum: 0, default: 0.0035,
                        description: "c of eq. 3.18, rad per 1 % of the gait cycle (thesis: 0.0035)."}
          smoothness:
            oneOf: [{const: none}, {type: number, minimum: 0}]
            default: none
            description: "Smoothness penalty of the continuous fits: none (the thesis) or its dimensionless weight (docs/impedance.md; gaitstats impedance fit --smoothness gcv chooses one by generalised cross-validation)."
      uncertainty:
        type: object
        default: {}
        additionalProperties: false
        description: "Bootstrap bands of the continuous fits (residual block bootstrap of each condition's mean curve; docs/impedance.md). Cost about 0.05-0.2 s per resample and condition."
        properties:
          resamples: {type: integer, minimum: 0, default: 20, description: "Bootstrap resamples per joint and condition (0: no bands, only sensitivity and active constraints)."}
          level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.95, description: "Confidence level of the bands."}
          undetermined_fraction: {type: number, exclusiveMinimum: 0, default: 0.5,
                                  description: "A band wider than this share of its bound range is flagged 'not determined by the data'."}
          seed: {type: integer, minimum: 0, default: 0, description: "Seed of the bootstrap's random numbers."}
  stats:
    type: object
    default: {}
    additionalProperties: false
    properties:
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05, description: "Significance level."}
      lsd: {enum: [paired, pooled], default: paired, description: "Fisher LSD definition (see README)."}
      correction: {enum: [none, greenhouse-geisser, huynh-feldt], default: none,
                   description: "Sphericity correction whose p protects the LSD post-hoc; all are reported."}
  spm:
    type: object
    default: {}
    additionalProperties: false
    description: "Statistical parametric mapping of the gait-cycle curves with spm1d (issue #33; results/stats/<study>/spm_*.csv)."
    properties:
      enabled: {type: boolean, default: false,
                description: "Run the SPM step; needs spm1d (pip install 'gaitstats[spm]'). false: none of its files, no spm1d."}
      min_subjects: {type: integer, minimum: 2, default: 6,
                     description: "Fewest subjects with every level for a test across subjects (paired t / RM-ANOVA); fewer: each subject and side tested on its own cycles."}
      nonparametric: {enum: [auto, never, always], default: auto,
                      description: "auto: permutation test when a condition has fewer than min_sample observations, the residuals fail spm1d's normality test, or (RM-ANOVA) Mauchly's test rejects at the node of largest F."}
      min_sample: {type: integer, minimum: 2, default: 10, description: "Observations per condition below which auto uses permutations."}
      iterations: {type: integer, minimum: 20, default: 1000, description: "Permutations per nonparametric test (all of them when fewer exist)."}
      seed: {type: integer, minimum: 0, default: 0, description: "Seed of the permutations (the same seed gives the same tables)."}
      studies:
        type: object
        default: {}
        description: "Study name -> the curve signals it tests (columns of results/curves/<study>.csv) and the conditions tested separately (by)."
        additionalProperties:
          type: object
          additionalProperties: false
          required: [signals]
          properties:
            signals: {type: array, items: {type: string}, minItems: 1, uniqueItems: true}
            by: {type: array, items: {type: string}, default: [], description: "Conditions whose levels are tested separately (e.g. device)."}
  studies:
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[a-z0-9_]+$"}
    additionalProperties: {$ref: "#/$defs/study"}
