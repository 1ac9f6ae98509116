# gaitstats analysis choices. Every key is described, with its unit and bounds, in
# workflow/schemas/config.schema.yaml; a misspelt key stops the run.
raw_dir: raw                      # folder of subject folders (docs/raw-data.md); never written

# Readers: declared sampling rates, and the rename map / scale factors for another lab's columns.
controller_log: {rate_hz: 200.0, rate_tolerance_pct: 1.0, rename: {}, scale: {},
                 states: [0, 1, 2, 3]}   # AMPRO II: stance states 1-3, swing 0 (thesis table 3.1, section 4.2)
treadmill:
  rate_hz: 1000.0
  rate_tolerance_pct: 1.0
  rename: {}
  scale: {}
  offset: {window_s: 0.05, band_N: 20.0, max_offset_N: 100.0, min_quiet_s: 0.2}   # unloaded offset from quiet swing
brace_force: {rate_hz: 90.0, rate_tolerance_pct: 2.0, rename: {}, scale: {}, saturation_min_s: 0.5,
              clip_min_flat_tops: 3, clip_top_excess: 3.0}   # peaks held flat at a pile-up: a clipped sensor
markers: {preset: auto, map: {}}   # C3D marker labels -> roles (heel, toe, pelvis...); auto detects the lab's set

alignment:                        # controller log -> capture clock
  heel_strikes: {match_tolerance_s: 0.06, min_matched: 3, max_residual_rms_s: 0.03}
  sync: {match_tolerance_s: 0.02, max_residual_rms_s: 0.005}

filter:                           # zero-lag Butterworth: -3 dB point of ONE pass, Hz; order of one pass
  kinematics: {cutoff_hz: 20.0, order: 2}    # thesis ch. 4: 20 Hz for angles
  kinetics: {cutoff_hz: 20.0, order: 2}      # thesis ch. 4: 20 Hz for torques and moments
  grf: {cutoff_hz: 20.0, order: 2}           # thesis ch. 4: 20 Hz for ground reaction forces
  brace_force: {cutoff_hz: 10.0, order: 2}   # thesis ch. 5: 10 Hz for strap forces

events:
  toe_off_fraction_of_body_weight: 0.10      # thesis §2.1: toe-off when vertical GRF < 10 % BW
  min_contact_s: 0.20                        # shorter loaded intervals are chatter, not steps
  min_swing_s: 0.10                          # shorter unloaded gaps are chatter, not swings
  heel_strike_threshold_N: 20.0              # heel strike dated at the last sample below this load
  controller_debounce_s: 0.05                # heel-sensor blips shorter than this are ignored
  source: force                              # the thesis's rule on the plates; auto: a C3D's own (Nexus) events
                                             # when they cover the trial (docs/raw-data.md), file: only those

cycles:
  n_points: 101                              # samples per gait cycle, 0-100 % inclusive
  outlier_max_robust_z: 3.5                  # flag a cycle whose duration is this many MADs from the median

lyapunov:
  scale: sd                                  # toe-off axes scaled by the SD of angle / velocity over the analysed cycles
  fit_window: null                           # all pairs; or [a, b]
healthy_reference: null                      # null: bundled Schwartz 2008 table (children's data; see its header)

impedance:                                   # K(t), D(t), theta_ref derived from reference curves (docs/impedance.md)
  reference: schwartz2008_children           # bundled Schwartz 2008 speed groups (CHILDREN); a curves CSV; or null: off
  mass_kg: 70.0                              # body mass the table 3.4 K, D bounds hold for, kg
  theta_ref_bounds_deg: {ankle: [-30.0, 30.0], knee: [0.0, 60.0]}   # table 3.4 widened for the children's ankle
  components: 2                              # PCA basis functions per parameter (ch. 4)
  weight_form: linear                        # weights as functions of the condition value (table 4.2 forms)
  discrete_condition: null                   # null: middle condition by value (Free); sets of table 3.1 fitted to it
  discrete_sets: [A, B, C, D]
  fit:                                       # continuous fits (eq. 3.11-3.20); the defaults are the thesis's method
    K_bounds_Nm_per_rad: [20.0, 250.0]       # table 3.4 (both joints), for a body of mass_kg
    D_bounds_Nms_per_rad: [0.1, 3.0]         # table 3.4
    end_constraints: true                    # eq. 3.16-3.18: theta_ref pinned to the data at 0 % and toe off
    slope_c_rad: 0.0035                      # c of eq. 3.18, rad per 1 % of the cycle
    smoothness: none                         # none (thesis), or a penalty weight >= 0 (gaitstats impedance fit --smoothness gcv picks one)
  uncertainty: {resamples: 20, level: 0.95, undetermined_fraction: 0.5, seed: 0}   # bootstrap bands (docs/impedance.md)
stats:
  alpha: 0.05
  lsd: paired                                # paired (SPSS / emmeans multivariate) or pooled (textbook MSE)
  correction: none                           # p that protects the LSD: none (as the thesis), greenhouse-geisser, huynh-feldt

spm:                                         # whole-curve statistics, spm1d (optional extra gaitstats[spm]; docs/spm.md)
  enabled: false                             # true: results/stats/<study>/spm_* and a figure per signal (needs spm1d); off until its cost in the demo and the lab benchmark is measured
  min_subjects: 6                            # subjects with every level for a test across subjects; fewer: per subject, on cycles
  nonparametric: auto                        # auto: permutations when n < min_sample, non-normal residuals or no sphericity
  min_sample: 10                             # observations (cycles or subjects) per condition below which auto permutes
  iterations: 1000                           # permutations of a nonparametric test (all of them when fewer exist)
  seed: 0                                    # of the permutations
  studies:                                   # signals tested per study; brace: no gait cycles (strap forces only)
    reference_angle_sets: {signals: [ankle_angle_deg, ankle_moment_Nm_per_kg, ankle_power_W_per_kg]}
    continuous_vs_discrete: {signals: [ankle_angle_deg, ankle_moment_Nm_per_kg, ankle_power_W_per_kg, knee_angle_deg, knee_moment_Nm_per_kg]}
    slopes: {signals: [ankle_angle_deg, ankle_moment_Nm_per_kg, knee_angle_deg, knee_moment_Nm_per_kg], by: [device]}

studies:
  reference_angle_sets:
    title: Ankle reference-angle sets A-D (thesis §3.2)
    within: set
    cycles: {first: 0, count: 20}            # thesis: 15-20 consecutive cycles
    conditions:
      set: {type: string, levels: [A, B, C, D]}
      speed_m_s: {type: number}
      slope_deg: {type: number}
      device: {type: string}
  continuous_vs_discrete:
    title: Continuous vs discrete control parameters (thesis §3.3)
    within: controller
    cycles: {first: 0, count: 30}            # thesis: 30 cycles, split in halves for the Lyapunov exponent
    lyapunov: true
    healthy_speed_group: auto                 # healthy reference at the subject's dimensionless speed (fig. 3.8)
    conditions:
      controller: {type: string, levels: [discrete, continuous]}
      speed_m_s: {type: number}
      slope_deg: {type: number}
      device: {type: string}
  slopes:
    title: Sloped walking with AMPRO II and a microprocessor knee (thesis ch. 4)
    within: slope_deg
    cycles: {first: 0, count: 10}            # thesis ch. 4: 10 cycles
    conditions:
      device: {type: string, levels: [AMPRO II, microprocessor knee]}
      slope_deg: {type: number}
      speed_m_s: {type: number}
  brace:
    title: Knee braces - strap forces and migration (thesis ch. 5)
    within: brace
    baseline: Control
    stats_metrics: [migration_norm, force_top_norm, force_bottom_norm]
    conditions:
      brace: {type: string, levels: [Control, SA, PPC, PSC]}

plausibility:                                # bands [low, high]: unit, sign and plumbing mistakes stop the trial
  joint_angle_rad: {ankle: [-1.95, 1.70], knee: [-1.92, 3.14]}        # Schwartz 2008 peaks +- their span
  joint_velocity_rad_s: [-20.0, 20.0]                                 # 2 x the steepest Schwartz slope at a 0.7-s stride
  joint_moment_Nm_per_kg: {ankle: [-2.65, 4.25], knee: [-3.0, 3.45]}
  joint_power_W_per_kg: {ankle: [-7.7, 12.25], knee: [-9.4, 7.9]}
  ankle_stance: {min_rise_rad: 0.05, min_push_off_W_per_kg: 0.05}   # flipped angle sign: mid-stance AND push-off wrong
  grf_peak_BW: [0.3, 3.55]                                            # largest force of each loaded belt / plate
  plate_body_weight_ratio: [0.85, 1.15]                               # treadmill: mean total force / (mass_kg g)
  strap_force_N: [-10.0, 500.0]
  strap_fit_force_ratio: [0.5, 2.0]                                   # first 2 s of the strap log / brace_f0_*_N
  migration_mm: [1.0, 40.0]                                           # or exactly 0
  migration_baseline_ratio: [0.15, 6.0]                               # constrained brace / Control (eq. 5.1)
  strap_fit_match_tolerance: 0.05                                     # strap columns swapped: each at the other's fit force
  mass_kg: [20.0, 250.0]
  height_m: [1.0, 2.3]
  bmi_kg_per_m2: [16.0, 40.0]
  flat_run_max_s: 5.0                                                 # longest run of one repeated value, s
  velocity_scale: [0.8, 1.25]                                         # logged velocity / d(logged angle)/dt
  angle_scale: [0.6, 1.6]                                             # C3D marker ankle angle / controller angle
  angle_bias_max_rad: 0.35
  n_cycles_tolerance: 2                                               # cycles found vs n_cycles_expected (warning)
