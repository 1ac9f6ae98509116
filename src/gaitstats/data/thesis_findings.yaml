# The findings the dissertation states about figures 3.3, 3.7-3.9, 4.5-4.8 and 5.8 and their
# statistics, each with where it is said (section, line of ../shared/thesis/dissertation.txt),
# the claim in our words, the quantity, and how a run checks it (gaitstats.findings explains
# the check types).  docs/thesis-findings.md is generated from this file.
#
# Conventions of the results tables the checks read: ankle angle dorsiflexion +, so the
# most negative angle is the peak plantarflexion and `scale: -1` turns it into a magnitude;
# ankle moment plantarflexor +, knee moment extensor + (src/gaitstats/conventions.py).
# Subjects are the demo's ids (raw/README.md): AB01 the L-shape-simulator subject of §3.2,
# AMP01 the amputee of §3.3 and ch. 4, AB02 the able-bodied subject of ch. 4, BR01-BR10 the
# brace participants of ch. 5.
findings:

# ------------------------------------------------------------------ figure 3.3 (§3.2, sets A-D)
- id: f3_3.speed
  figure: "3.3"
  section: "3.2.3"
  line: 381
  claim: The simulator subject walked on the treadmill at his preferred 0.7 m/s with every set.
  quantity: walking speed, m/s
  check:
    type: threshold
    equals: 0.7
    value: {table: metrics, study: reference_angle_sets, metric: peak_ankle_power_W_per_kg, field: speed_m_s,
            per: set, label: speed}
- id: f3_3.cycles
  figure: "3.3"
  section: "3.2.4"
  line: 385
  claim: Each averaged curve is the mean of 15-20 consecutive gait cycles.
  quantity: cycles averaged per set
  check:
    type: threshold
    min: 15
    max: 20
    value: {table: curves, study: reference_angle_sets, signal: ankle_angle_deg, field: n_cycles, reduce: max,
            per: set, label: cycles}
- id: f3_3.sd_bounded
  figure: "3.3"
  section: "3.2.4"
  line: 385
  claim: The standard deviation is "well-bounded", showing the results are consistent.
  quantity: SD bands of the curves
  measurable: false
  reason: a visual judgement; the thesis gives no bound to compare the SD with.
- id: f3_3.trend_similar
  figure: "3.3"
  section: "3.2.4"
  line: 385
  claim: Apart from set D, the kinematic and kinetic curves follow similar trends across the sets and resemble healthy data (Winter).
  quantity: shape of the mean curves
  measurable: false
  reason: a visual similarity judgement without a stated measure; the run holds no Winter (2009) curves.
- id: f3_3.a_less_pf_after_hs
  figure: "3.3"
  section: "3.2.4.1"
  line: 394
  claim: Set A plantarflexes less just after heel strike than the other sets (dorsiflexed early-stance reference).
  quantity: lowest ankle angle in 0-15 % (loading response), deg
  check:
    type: compare
    relation: greater
    a: {table: curves, study: reference_angle_sets, signal: ankle_angle_deg, window_pct: [0, 15], reduce: min,
        where: {set: A}, label: set A}
    b: {table: curves, study: reference_angle_sets, signal: ankle_angle_deg, window_pct: [0, 15], reduce: min,
        where: {set: [B, C, D]}, per: set, label: sets B-D}
- id: f3_3.c_foot_slap
  figure: "3.3"
  section: "3.2.4.1"
  line: 396
  claim: Set C shows foot slap, a steep plantarflexion after heel strike (steeper than the multi-angle sets A and B).
  quantity: fastest plantarflexion velocity in 0-15 %, deg/s
  check:
    type: compare
    relation: less
    a: {table: curves, study: reference_angle_sets, signal: ankle_velocity_deg_per_s, window_pct: [0, 15],
        reduce: min, where: {set: C}, label: set C}
    b: {table: curves, study: reference_angle_sets, signal: ankle_velocity_deg_per_s, window_pct: [0, 15],
        reduce: min, where: {set: [A, B]}, per: set, label: sets A-B}
- id: f3_3.cd_less_df
  figure: "3.3"
  section: "3.2.4.1"
  line: 396
  claim: Sets C and D dorsiflex less in mid and terminal stance than sets A and B, whose reference angle steps towards plantarflexion.
  quantity: peak ankle dorsiflexion in mid/terminal stance, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: reference_angle_sets, metric: peak_dorsiflexion_deg, where: {set: [A, B]},
        per: set, label: sets A-B}
    b: {table: metrics, study: reference_angle_sets, metric: peak_dorsiflexion_deg, where: {set: [C, D]},
        per: set, label: sets C-D}
- id: f3_3.swing_angle_spread
  figure: "3.3"
  section: "3.2.4.1"
  line: 396
  claim: The sets' ankle angles differ at the start and end of the cycle because their swing reference angles differ.
  quantity: ankle angle at 0 % and 100 % across sets
  measurable: false
  reason: a causal explanation; the thesis states no size or order of the spread to check.
- id: f3_3.a_most_pf_push_off
  figure: "3.3"
  section: "3.2.4.1"
  line: 396
  claim: Set A plantarflexes most at push-off (its terminal-stance reference angle is the most plantarflexed).
  quantity: peak plantarflexion magnitude, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: reference_angle_sets, metric: peak_plantarflexion_deg, scale: -1,
        where: {set: A}, label: set A}
    b: {table: metrics, study: reference_angle_sets, metric: peak_plantarflexion_deg, scale: -1,
        where: {set: [B, C, D]}, per: set, label: sets B-D}
- id: f3_3.a_early_heel_off
  figure: "3.3"
  section: "3.2.4.1"
  line: 396
  claim: Set A leaves peak dorsiflexion for plantarflexion earlier, at heel-off (about 40 %), than the other sets.
  quantity: time of peak stance dorsiflexion, % of cycle
  check:
    type: compare
    relation: less
    a: {table: curves, study: reference_angle_sets, signal: ankle_angle_deg, window_pct: [20, 63], reduce: argmax,
        where: {set: A}, label: set A}
    b: {table: curves, study: reference_angle_sets, signal: ankle_angle_deg, window_pct: [20, 63], reduce: argmax,
        where: {set: [B, C, D]}, per: set, label: sets B-D}
- id: f3_3.d_no_swing_df
  figure: "3.3"
  section: "3.2.4.1"
  line: 396
  claim: With set D the ankle never dorsiflexes in swing (plantarflexed reference angle throughout).
  quantity: largest ankle angle in swing (63-100 %), deg
  check:
    type: threshold
    max: 0
    value: {table: curves, study: reference_angle_sets, signal: ankle_angle_deg, window_pct: [63, 100], reduce: max,
            where: {set: D}, label: set D}
- id: f3_3.abc_swing_df
  figure: "3.3"
  section: "3.2.2.3"
  line: 367
  claim: With sets A-C the stiffness offset was raised until the ankle dorsiflexed in swing, so they do dorsiflex in swing.
  quantity: largest ankle angle in swing (63-100 %), deg
  check:
    type: threshold
    min: 0
    value: {table: curves, study: reference_angle_sets, signal: ankle_angle_deg, window_pct: [63, 100], reduce: max,
            where: {set: [A, B, C]}, per: set, label: sets A-C}
- id: f3_3.d_stumbles
  figure: "3.3"
  section: "3.2.4.1"
  line: 396
  claim: The foot-drop reference angle of set D caused a few stumbles in swing.
  quantity: stumbles
  measurable: false
  reason: stumbles are observations of the session; no recorded signal marks them.
- id: f3_3.d_no_push_off
  figure: "3.3"
  section: "3.2.4.1"
  line: 398
  claim: Set D lacks a push-off; its push-off plantarflexion is the smallest of the four sets.
  quantity: peak plantarflexion magnitude, deg
  check:
    type: compare
    relation: less
    a: {table: metrics, study: reference_angle_sets, metric: peak_plantarflexion_deg, scale: -1,
        where: {set: D}, label: set D}
    b: {table: metrics, study: reference_angle_sets, metric: peak_plantarflexion_deg, scale: -1,
        where: {set: [A, B, C]}, per: set, label: sets A-C}
- id: f3_3.d_df_beyond_50
  figure: "3.3"
  section: "3.2.4.1"
  line: 398
  claim: With set D the subject kept the ankle dorsiflexed past the stiffness peak at 50 % of the cycle.
  quantity: time of peak stance dorsiflexion, % of cycle
  check:
    type: threshold
    min: 50
    value: {table: curves, study: reference_angle_sets, signal: ankle_angle_deg, window_pct: [20, 63], reduce: argmax,
            where: {set: D}, label: set D}
- id: f3_3.d_hip_extension
  figure: "3.3"
  section: "3.2.4.1"
  line: 398
  claim: Set D led to exaggerated hip extension at toe-off.
  quantity: hip angle
  measurable: false
  reason: the hip is not recorded (controller logs of the prosthesis only).
- id: f3_3.ab_higher_torque
  figure: "3.3"
  section: "3.2.4.2"
  line: 402
  claim: Sets A and B give a higher terminal-stance ankle torque than sets C and D.
  quantity: peak plantarflexor moment in stance, N m/kg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: reference_angle_sets, metric: peak_ankle_moment_Nm_per_kg, where: {set: [A, B]},
        per: set, label: sets A-B}
    b: {table: metrics, study: reference_angle_sets, metric: peak_ankle_moment_Nm_per_kg, where: {set: [C, D]},
        per: set, label: sets C-D}
- id: f3_3.ab_higher_power
  figure: "3.3"
  section: "3.2.4.2"
  line: 402
  claim: Accordingly the push-off power is higher with sets A and B than with C and D.
  quantity: peak ankle power, W/kg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: reference_angle_sets, metric: peak_ankle_power_W_per_kg, where: {set: [A, B]},
        per: set, label: sets A-B}
    b: {table: metrics, study: reference_angle_sets, metric: peak_ankle_power_W_per_kg, where: {set: [C, D]},
        per: set, label: sets C-D}
- id: f3_3.a_torque_jump_13
  figure: "3.3"
  section: "3.2.4.2"
  line: 404
  claim: Only set A shows an abrupt torque change at foot-flat (13 %), where its reference angle switches.
  quantity: largest 1-% step of the mean ankle moment in 10-16 %, N m/kg
  check:
    type: compare
    relation: greater
    a: {table: curves, study: reference_angle_sets, signal: ankle_moment_Nm_per_kg, window_pct: [10, 16],
        reduce: max_abs_step, where: {set: A}, label: set A}
    b: {table: curves, study: reference_angle_sets, signal: ankle_moment_Nm_per_kg, window_pct: [10, 16],
        reduce: max_abs_step, where: {set: [B, C, D]}, per: set, label: sets B-D}
- id: f3_3.ab_torque_jump_40
  figure: "3.3"
  section: "3.2.4.2"
  line: 404
  claim: Sets A and B show a similar abrupt torque change at heel-off (40 %), where both switch reference angle.
  quantity: largest 1-% step of the mean ankle moment in 37-43 %, N m/kg
  check:
    type: compare
    relation: greater
    a: {table: curves, study: reference_angle_sets, signal: ankle_moment_Nm_per_kg, window_pct: [37, 43],
        reduce: max_abs_step, where: {set: [A, B]}, per: set, label: sets A-B}
    b: {table: curves, study: reference_angle_sets, signal: ankle_moment_Nm_per_kg, window_pct: [37, 43],
        reduce: max_abs_step, where: {set: [C, D]}, per: set, label: sets C-D}
- id: f3_3.abc_swing_torque
  figure: "3.3"
  section: "3.2.4.2"
  line: 404
  claim: Moving the ankle to the dorsiflexed swing reference produces a torque at the start of swing with sets A-C (set D has no swing reference change).
  quantity: largest |ankle moment| in 63-75 %, N m/kg
  note: the text calls this torque positive; by eq. 3.1 a pull towards a dorsiflexed reference is a dorsiflexor (negative) moment in our convention, and the figure's sign convention is not stated, so the check compares magnitudes
  check:
    type: compare
    relation: greater
    a: {table: curves, study: reference_angle_sets, signal: ankle_moment_Nm_per_kg, window_pct: [63, 75],
        reduce: max_abs, where: {set: [A, B, C]}, per: set, label: sets A-C}
    b: {table: curves, study: reference_angle_sets, signal: ankle_moment_Nm_per_kg, window_pct: [63, 75],
        reduce: max_abs, where: {set: D}, label: set D}
- id: f3_3.a_power_bump_heel_off
  figure: "3.3"
  section: "3.2.4.2"
  line: 404
  claim: Set A's power rises abnormally at heel-off, from the fast early push-off.
  quantity: largest ankle power in 40-50 %, W/kg
  check:
    type: compare
    relation: greater
    a: {table: curves, study: reference_angle_sets, signal: ankle_power_W_per_kg, window_pct: [40, 50], reduce: max,
        where: {set: A}, label: set A}
    b: {table: curves, study: reference_angle_sets, signal: ankle_power_W_per_kg, window_pct: [40, 50], reduce: max,
        where: {set: [B, C, D]}, per: set, label: sets B-D}
- id: f3_3.d_lowest_power
  figure: "3.3"
  section: "3.2.4.2"
  line: 404
  claim: Set D's push-off power is markedly ("significantly", no test given) lower than the other sets'.
  quantity: peak ankle power, W/kg
  check:
    type: compare
    relation: less
    a: {table: metrics, study: reference_angle_sets, metric: peak_ankle_power_W_per_kg, where: {set: D}, label: set D}
    b: {table: metrics, study: reference_angle_sets, metric: peak_ankle_power_W_per_kg, where: {set: [A, B, C]},
        per: set, label: sets A-C}
- id: f3_3.d_delayed_push_off
  figure: "3.3"
  section: "3.2.4.2"
  line: 404
  claim: Set D's push-off is delayed compared with the other sets.
  quantity: time of peak ankle power, % of cycle
  check:
    type: compare
    relation: greater
    a: {table: curves, study: reference_angle_sets, signal: ankle_power_W_per_kg, window_pct: [30, 80],
        reduce: argmax, where: {set: D}, label: set D}
    b: {table: curves, study: reference_angle_sets, signal: ankle_power_W_per_kg, window_pct: [30, 80],
        reduce: argmax, where: {set: [A, B, C]}, per: set, label: sets A-C}
- id: f3_3.concl_incremental
  figure: "3.3"
  section: "3.2.5"
  line: 408
  claim: "Conclusion (i): stepping the stance reference angle towards plantarflexion (sets A, B) gives more mid-stance dorsiflexion and higher push-off torque and power."
  quantity: as the findings named
  check: {type: same_as, ids: [f3_3.cd_less_df, f3_3.ab_higher_torque, f3_3.ab_higher_power]}
- id: f3_3.concl_torque_jumps
  figure: "3.3"
  section: "3.2.5"
  line: 408
  claim: "Conclusion (ii): the torque changes abruptly where the reference angle switches."
  quantity: as the findings named
  check: {type: same_as, ids: [f3_3.a_torque_jump_13, f3_3.ab_torque_jump_40]}
- id: f3_3.concl_premature
  figure: "3.3"
  section: "3.2.5"
  line: 408
  claim: "Conclusion (iii): a strongly plantarflexed terminal-stance reference (set A) raises push-off torque but can start push-off too early."
  quantity: as the findings named
  check: {type: same_as, ids: [f3_3.a_most_pf_push_off, f3_3.a_early_heel_off]}
- id: f3_3.concl_single_angle
  figure: "3.3"
  section: "3.2.5"
  line: 408
  claim: "Conclusion (iv): one stance reference angle (set C) suffices for human-like gait at the cost of less mid-stance dorsiflexion and foot slap."
  quantity: as the findings named
  check: {type: same_as, ids: [f3_3.cd_less_df, f3_3.c_foot_slap]}

# ------------------------------------------------------- figures 3.7-3.9 (§3.3, continuous vs discrete)
- id: f3_7.speed
  figure: "3.7"
  section: "3.3.3"
  line: 490
  claim: The amputee walked with AMPRO II at 0.67 m/s under both schemes.
  quantity: walking speed, m/s
  check:
    type: threshold
    equals: 0.67
    value: {table: metrics, study: continuous_vs_discrete, metric: peak_ankle_power_W_per_kg, field: speed_m_s,
            per: controller, label: speed}
- id: f3_7.cycles
  figure: "3.7"
  section: "3.3.4"
  line: 498
  claim: The curves are means of 30 gait cycles per scheme.
  quantity: cycles averaged
  check:
    type: threshold
    equals: 30
    value: {table: curves, study: continuous_vs_discrete, signal: ankle_angle_deg, field: n_cycles, reduce: max,
            per: controller, label: cycles}
- id: f3_8.cycles
  figure: "3.8"
  section: "3.3.4"
  line: 498
  claim: The normalised peak bars are also means (and SDs) over 30 gait cycles.
  quantity: cycles per metric
  check:
    type: threshold
    equals: 30
    value: {table: metrics, study: continuous_vs_discrete, metric: peak_ankle_power_W_per_kg, field: n_cycles,
            per: controller, label: cycles}
- id: f3_8.df_higher_continuous
  figure: "3.8"
  section: "3.3.4"
  line: 500
  claim: "(i) The continuous scheme gives higher peak ankle dorsiflexion in mid stance."
  quantity: peak ankle dorsiflexion, deg (fig. 3.8 shows it over healthy)
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: continuous_vs_discrete, metric: peak_dorsiflexion_deg, where: {controller: continuous},
        label: continuous}
    b: {table: metrics, study: continuous_vs_discrete, metric: peak_dorsiflexion_deg, where: {controller: discrete},
        label: discrete}
- id: f3_7.pf_lower_continuous
  figure: "3.7"
  section: "3.3.4"
  line: 500
  claim: "(ii) The continuous scheme gives less peak plantarflexion in terminal stance."
  quantity: peak plantarflexion magnitude, deg
  check:
    type: compare
    relation: less
    a: {table: metrics, study: continuous_vs_discrete, metric: peak_plantarflexion_deg, scale: -1,
        where: {controller: continuous}, label: continuous}
    b: {table: metrics, study: continuous_vs_discrete, metric: peak_plantarflexion_deg, scale: -1,
        where: {controller: discrete}, label: discrete}
- id: f3_7.torque_lower_continuous
  figure: "3.7"
  section: "3.3.4"
  line: 500
  claim: "(iii) The continuous scheme gives a lower peak push-off torque."
  quantity: peak plantarflexor moment, N m/kg
  check:
    type: compare
    relation: less
    a: {table: metrics, study: continuous_vs_discrete, metric: peak_ankle_moment_Nm_per_kg,
        where: {controller: continuous}, label: continuous}
    b: {table: metrics, study: continuous_vs_discrete, metric: peak_ankle_moment_Nm_per_kg,
        where: {controller: discrete}, label: discrete}
- id: f3_8.power_lower_continuous
  figure: "3.8"
  section: "3.3.4"
  line: 500
  claim: "(iii) The continuous scheme gives a lower peak push-off power."
  quantity: peak ankle power, W/kg (fig. 3.8 shows it over healthy)
  check:
    type: compare
    relation: less
    a: {table: metrics, study: continuous_vs_discrete, metric: peak_ankle_power_W_per_kg,
        where: {controller: continuous}, label: continuous}
    b: {table: metrics, study: continuous_vs_discrete, metric: peak_ankle_power_W_per_kg,
        where: {controller: discrete}, label: discrete}
- id: f3_7.knee_flexion_lower_continuous
  figure: "3.7"
  section: "3.3.4"
  line: 500
  claim: "(iv) The continuous scheme gives less knee flexion in initial stance."
  quantity: peak knee flexion in 0-30 %, deg
  check:
    type: compare
    relation: less
    a: {table: metrics, study: continuous_vs_discrete, metric: peak_knee_flexion_stance_deg,
        where: {controller: continuous}, label: continuous}
    b: {table: metrics, study: continuous_vs_discrete, metric: peak_knee_flexion_stance_deg,
        where: {controller: discrete}, label: discrete}
- id: f3_7.knee_flexion_torque_lower_continuous
  figure: "3.7"
  section: "3.3.4"
  line: 500
  claim: "(iv) The continuous scheme gives less knee flexion torque in initial stance."
  quantity: largest knee flexor moment (-knee moment) in 0-15 %, N m/kg
  check:
    type: compare
    relation: less
    a: {table: curves, study: continuous_vs_discrete, signal: knee_moment_Nm_per_kg, window_pct: [0, 15],
        reduce: min, scale: -1, where: {controller: continuous}, label: continuous}
    b: {table: curves, study: continuous_vs_discrete, signal: knee_moment_Nm_per_kg, window_pct: [0, 15],
        reduce: min, scale: -1, where: {controller: discrete}, label: discrete}
- id: f3_8.grf_initial_higher_continuous
  figure: "3.8"
  section: "3.3.4"
  line: 500
  claim: "(v) The continuous scheme gives a higher peak ground reaction force in initial stance."
  quantity: first vertical GRF peak, body weights
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: continuous_vs_discrete, metric: grf_peak1_BW, where: {controller: continuous},
        label: continuous}
    b: {table: metrics, study: continuous_vs_discrete, metric: grf_peak1_BW, where: {controller: discrete},
        label: discrete}
- id: f3_8.grf_push_off_higher_continuous
  figure: "3.8"
  section: "3.3.4"
  line: 500
  claim: "(v) The continuous scheme gives a higher peak ground reaction force at push-off."
  quantity: second vertical GRF peak, body weights
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: continuous_vs_discrete, metric: grf_peak2_BW, where: {controller: continuous},
        label: continuous}
    b: {table: metrics, study: continuous_vs_discrete, metric: grf_peak2_BW, where: {controller: discrete},
        label: discrete}
- id: f3_7.sd_pf_discrete
  figure: "3.7"
  section: "3.3.4"
  line: 500
  claim: The SD of peak plantarflexion is high with the discrete scheme (higher than with the continuous one).
  quantity: SD over cycles of peak plantarflexion, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: continuous_vs_discrete, metric: peak_plantarflexion_deg, field: sd,
        where: {controller: discrete}, label: discrete}
    b: {table: metrics, study: continuous_vs_discrete, metric: peak_plantarflexion_deg, field: sd,
        where: {controller: continuous}, label: continuous}
- id: f3_7.sd_torque_40_discrete
  figure: "3.7"
  section: "3.3.4"
  line: 500
  claim: The SD of ankle torque at 40 % of the cycle is high with the discrete scheme.
  quantity: SD over cycles of the ankle moment at 40 %, N m/kg
  check:
    type: compare
    relation: greater
    a: {table: curves, study: continuous_vs_discrete, signal: ankle_moment_Nm_per_kg, field: sd, window_pct: [40, 40],
        reduce: mean, where: {controller: discrete}, label: discrete}
    b: {table: curves, study: continuous_vs_discrete, signal: ankle_moment_Nm_per_kg, field: sd, window_pct: [40, 40],
        reduce: mean, where: {controller: continuous}, label: continuous}
- id: f3_8.sd_power_discrete
  figure: "3.8"
  section: "3.3.4"
  line: 500
  claim: The SD of push-off power is high with the discrete scheme.
  quantity: SD over cycles of peak ankle power, W/kg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: continuous_vs_discrete, metric: peak_ankle_power_W_per_kg, field: sd,
        where: {controller: discrete}, label: discrete}
    b: {table: metrics, study: continuous_vs_discrete, metric: peak_ankle_power_W_per_kg, field: sd,
        where: {controller: continuous}, label: continuous}
- id: f3_8.sd_df_discrete
  figure: "3.8"
  section: "3.3.4"
  line: 500
  claim: The SD of peak mid-stance dorsiflexion is high with the discrete scheme.
  quantity: SD over cycles of peak dorsiflexion, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: continuous_vs_discrete, metric: peak_dorsiflexion_deg, field: sd,
        where: {controller: discrete}, label: discrete}
    b: {table: metrics, study: continuous_vs_discrete, metric: peak_dorsiflexion_deg, field: sd,
        where: {controller: continuous}, label: continuous}
- id: f3_8.discrete_push_off_inconsistent
  figure: "3.8"
  section: "3.3.4"
  line: 502
  claim: The discrete scheme's higher push-off is presumably inconsistent, its SD being high.
  quantity: as the findings named
  check: {type: same_as, ids: [f3_8.power_lower_continuous, f3_8.sd_power_discrete]}
- id: f3_7.load_transfer
  figure: "3.7"
  section: "3.3.4"
  line: 502
  claim: Higher dorsiflexion and GRF peaks with the continuous scheme indicate more load carried by the prosthesis.
  quantity: as the findings named
  check: {type: same_as, ids: [f3_8.df_higher_continuous, f3_8.grf_initial_higher_continuous,
                               f3_8.grf_push_off_higher_continuous]}
- id: f3_7.trust
  figure: "3.7"
  section: "3.3.4"
  line: 502
  claim: The amputee possibly trusted the continuous scheme more.
  quantity: trust
  measurable: false
  reason: an interpretation of the subject's behaviour; nothing recorded measures trust.
- id: f3_7.earlier_df_continuous
  figure: "3.7"
  section: "3.3.4"
  line: 502
  claim: The ankle starts dorsiflexing earlier in stance with the continuous scheme, as in healthy walking.
  quantity: first upward crossing of 0 deg ankle angle in 5-63 %, % of cycle
  check:
    type: compare
    relation: less
    a: {table: curves, study: continuous_vs_discrete, signal: ankle_angle_deg, window_pct: [5, 63],
        reduce: first_up_crossing, level: 0, where: {controller: continuous}, label: continuous}
    b: {table: curves, study: continuous_vs_discrete, signal: ankle_angle_deg, window_pct: [5, 63],
        reduce: first_up_crossing, level: 0, where: {controller: discrete}, label: discrete}
- id: f3_9.halves
  figure: "3.9"
  section: "3.3.4"
  line: 514
  claim: Each 30-cycle trial is split into two halves of 15 cycles, the two trajectories of the portrait.
  quantity: toe-off pairs in the Lyapunov fit
  check:
    type: threshold
    equals: 15
    value: {table: lyapunov, study: continuous_vs_discrete, field: n_pairs, per: controller, label: toe-off pairs}
- id: f3_9.clustered_continuous
  figure: "3.9"
  section: "3.3.4"
  line: 523
  claim: The toe-off points cluster visibly (a limit cycle) with the continuous scheme, less so with the discrete one.
  quantity: SD over the 30 analysed cycles of the toe-off ankle angle and velocity
  check:
    type: all
    checks:
    - type: compare
      relation: less
      a: {table: cycles, study: continuous_vs_discrete, field: ankle_angle_rad_at_toe_off, first_cycles: 30,
          aggregate: sd, where: {controller: continuous}, label: continuous angle SD}
      b: {table: cycles, study: continuous_vs_discrete, field: ankle_angle_rad_at_toe_off, first_cycles: 30,
          aggregate: sd, where: {controller: discrete}, label: discrete angle SD}
    - type: compare
      relation: less
      a: {table: cycles, study: continuous_vs_discrete, field: ankle_velocity_rad_s_at_toe_off, first_cycles: 30,
          aggregate: sd, where: {controller: continuous}, label: continuous velocity SD}
      b: {table: cycles, study: continuous_vs_discrete, field: ankle_velocity_rad_s_at_toe_off, first_cycles: 30,
          aggregate: sd, where: {controller: discrete}, label: discrete velocity SD}
- id: f3_9.lyapunov_discrete
  figure: "3.9"
  section: "3.3.4"
  line: 525
  claim: The toe-off Lyapunov exponent (Kantz) of the discrete scheme is -0.0428 per cycle.
  quantity: Lyapunov exponent, 1/cycle
  check: {type: lyapunov_ci, study: continuous_vs_discrete, where: {controller: discrete}, value: -0.0428,
          label: discrete}
- id: f3_9.lyapunov_continuous
  figure: "3.9"
  section: "3.3.4"
  line: 525
  claim: The toe-off Lyapunov exponent of the continuous scheme is -0.1059 per cycle.
  quantity: Lyapunov exponent, 1/cycle
  check: {type: lyapunov_ci, study: continuous_vs_discrete, where: {controller: continuous}, value: -0.1059,
          label: continuous}
- id: f3_9.continuous_converges_faster
  figure: "3.9"
  section: "3.3.4"
  line: 525
  claim: The continuous scheme's exponent is more negative, so it converges faster to its limit cycle.
  quantity: Lyapunov exponent, 1/cycle
  check:
    type: compare
    relation: less
    a: {table: lyapunov, study: continuous_vs_discrete, field: exponent_per_cycle, where: {controller: continuous},
        label: continuous}
    b: {table: lyapunov, study: continuous_vs_discrete, field: exponent_per_cycle, where: {controller: discrete},
        label: discrete}
- id: f3_9.more_robust
  figure: "3.9"
  section: "3.3.4"
  line: 525
  claim: Hence the continuous scheme walks more consistently and is more robust to perturbations.
  quantity: robustness
  measurable: false
  reason: robustness to perturbations was not tested; the measurable part is f3_9.continuous_converges_faster.
- id: f3_9.concl_consistent
  figure: "3.9"
  section: "3.3.5"
  line: 531
  claim: "Conclusion: continuous parameter functions lead to more consistent walking."
  quantity: as the findings named
  check: {type: same_as, ids: [f3_9.continuous_converges_faster, f3_9.clustered_continuous]}

# ----------------------------------------------------------- figures 4.5-4.8 (ch. 4, sloped walking)
- id: f4_5.speeds
  figure: "4.5"
  section: "4.4"
  line: 663
  claim: On level ground the amputee walked with AMPRO II at 0.54 m/s and, to show other speeds, at 0.72 m/s.
  quantity: walking speeds, m/s
  check:
    type: levels
    expected: [0.54, 0.72]
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: speed_m_s,
            where: {subject: AMP01, device: AMPRO II, slope_deg: 0}, label: "amputee, AMPRO II, level"}
- id: f4_5.cycles
  figure: "4.5"
  section: "4.5"
  line: 681
  claim: The results are means of 10 gait cycles.
  quantity: cycles per trial
  check:
    type: threshold
    equals: 10
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: n_cycles, per: speed_m_s,
            where: {subject: AMP01, device: AMPRO II, slope_deg: 0}, label: cycles}
- id: f4_5.df_rises_with_speed
  figure: "4.5"
  section: "4.5.1"
  line: 685
  claim: At the faster speed the ankle dorsiflexes more in terminal stance.
  quantity: peak ankle dorsiflexion, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: slopes, metric: peak_dorsiflexion_deg,
        where: {subject: AMP01, device: AMPRO II, slope_deg: 0, speed_m_s: 0.72}, label: 0.72 m/s}
    b: {table: metrics, study: slopes, metric: peak_dorsiflexion_deg,
        where: {subject: AMP01, device: AMPRO II, slope_deg: 0, speed_m_s: 0.54}, label: 0.54 m/s}
- id: f4_5.pf_rises_with_speed
  figure: "4.5"
  section: "4.5.1"
  line: 685
  claim: At the faster speed the ankle plantarflexes more at toe-off.
  quantity: peak plantarflexion magnitude, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: slopes, metric: peak_plantarflexion_deg, scale: -1,
        where: {subject: AMP01, device: AMPRO II, slope_deg: 0, speed_m_s: 0.72}, label: 0.72 m/s}
    b: {table: metrics, study: slopes, metric: peak_plantarflexion_deg, scale: -1,
        where: {subject: AMP01, device: AMPRO II, slope_deg: 0, speed_m_s: 0.54}, label: 0.54 m/s}
- id: f4_5.push_off_rises_with_speed
  figure: "4.5"
  section: "4.5.1"
  line: 699
  claim: The push-off assistance changes with speed as able-bodied studies document, i.e. it is larger at the faster speed (§2.1 lists push-off torque rising with speed).
  quantity: peak ankle moment and peak ankle power
  check:
    type: all
    checks:
    - type: compare
      relation: greater
      a: {table: metrics, study: slopes, metric: peak_ankle_moment_Nm_per_kg,
          where: {subject: AMP01, device: AMPRO II, slope_deg: 0, speed_m_s: 0.72}, label: moment 0.72 m/s}
      b: {table: metrics, study: slopes, metric: peak_ankle_moment_Nm_per_kg,
          where: {subject: AMP01, device: AMPRO II, slope_deg: 0, speed_m_s: 0.54}, label: moment 0.54 m/s}
    - type: compare
      relation: greater
      a: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg,
          where: {subject: AMP01, device: AMPRO II, slope_deg: 0, speed_m_s: 0.72}, label: power 0.72 m/s}
      b: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg,
          where: {subject: AMP01, device: AMPRO II, slope_deg: 0, speed_m_s: 0.54}, label: power 0.54 m/s}
- id: f4_6.slopes
  figure: "4.6"
  section: "4.4"
  line: 663
  claim: The amputee walked only at -5, 0 and +5 deg, with both AMPRO II and her microprocessor knee.
  quantity: slope angles, deg
  check:
    type: all
    checks:
    - type: levels
      expected: [-5, 0, 5]
      value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: slope_deg,
              where: {subject: AMP01, device: AMPRO II}, label: AMPRO II}
    - type: levels
      expected: [-5, 0, 5]
      value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: slope_deg,
              where: {subject: AMP01, device: microprocessor knee}, label: microprocessor knee}
- id: f4_6.speed
  figure: "4.6"
  section: "4.4"
  line: 663
  claim: On the slopes the amputee walked at 0.54 m/s with both devices.
  quantity: walking speed, m/s
  check:
    type: threshold
    equals: 0.54
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: speed_m_s, per: trial,
            where: {subject: AMP01, slope_deg: [-5, 5]}, label: speed}
- id: f4_6.cycles
  figure: "4.6"
  section: "4.5"
  line: 681
  claim: The amputee's slope results are means of 10 gait cycles.
  quantity: cycles per trial
  check:
    type: threshold
    equals: 10
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: n_cycles, per: trial,
            where: {subject: AMP01, speed_m_s: 0.54}, label: cycles}
- id: f4_6.ankle_moment_rises_ampro
  figure: "4.6"
  section: "4.5.1"
  line: 692
  claim: With AMPRO II the ankle push-off moment rises from downslope to upslope.
  quantity: peak plantarflexor moment, N m/kg
  check:
    type: monotonic
    order: [-5, 0, 5]
    value: {table: metrics, study: slopes, metric: peak_ankle_moment_Nm_per_kg, per: slope_deg,
            where: {subject: AMP01, device: AMPRO II, speed_m_s: 0.54}, label: AMPRO II}
- id: f4_6.ankle_moment_rises_mpk
  figure: "4.6"
  section: "4.5.1"
  line: 692
  claim: With the microprocessor knee the ankle push-off moment also rises from downslope to upslope.
  quantity: peak plantarflexor moment, N m/kg
  check:
    type: monotonic
    order: [-5, 0, 5]
    value: {table: metrics, study: slopes, metric: peak_ankle_moment_Nm_per_kg, per: slope_deg,
            where: {subject: AMP01, device: microprocessor knee}, label: microprocessor knee}
- id: f4_6.knee_extension_rises_ampro
  figure: "4.6"
  section: "4.5.1"
  line: 692
  claim: With AMPRO II the knee extension moment between 40 and 60 % of the cycle rises from downslope to upslope.
  quantity: peak knee extensor moment in 40-60 % (the 'amount' the text names, read off the curve), N m/kg
  check:
    type: monotonic
    order: [-5, 0, 5]
    value: {table: curves, study: slopes, signal: knee_moment_Nm_per_kg, window_pct: [40, 60], reduce: max,
            per: slope_deg, where: {subject: AMP01, device: AMPRO II, speed_m_s: 0.54}, label: AMPRO II}
- id: f4_6.knee_extension_rises_mpk
  figure: "4.6"
  section: "4.5.1"
  line: 692
  claim: With the microprocessor knee the knee extension moment between 40 and 60 % also rises from downslope to upslope.
  quantity: peak knee extensor moment in 40-60 % (the 'amount' the text names, read off the curve), N m/kg
  check:
    type: monotonic
    order: [-5, 0, 5]
    value: {table: curves, study: slopes, signal: knee_moment_Nm_per_kg, window_pct: [40, 60], reduce: max,
            per: slope_deg, where: {subject: AMP01, device: microprocessor knee}, label: microprocessor knee}
- id: f4_6.upslope_df_ampro
  figure: "4.6"
  section: "4.5.1"
  line: 692
  claim: With AMPRO II the ankle is more dorsiflexed at the start and end of the cycle when walking upslope.
  quantity: mean ankle angle in 0-5 % and in 95-100 %, deg
  check:
    type: all
    checks:
    - type: compare
      relation: greater
      a: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [0, 5], reduce: mean,
          where: {subject: AMP01, device: AMPRO II, speed_m_s: 0.54, slope_deg: 5}, label: start +5 deg}
      b: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [0, 5], reduce: mean, per: slope_deg,
          where: {subject: AMP01, device: AMPRO II, speed_m_s: 0.54, slope_deg: [-5, 0]}, label: start -5/0 deg}
    - type: compare
      relation: greater
      a: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [95, 100], reduce: mean,
          where: {subject: AMP01, device: AMPRO II, speed_m_s: 0.54, slope_deg: 5}, label: end +5 deg}
      b: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [95, 100], reduce: mean, per: slope_deg,
          where: {subject: AMP01, device: AMPRO II, speed_m_s: 0.54, slope_deg: [-5, 0]}, label: end -5/0 deg}
- id: f4_6.upslope_df_mpk
  figure: "4.6"
  section: "4.5.1"
  line: 692
  claim: With the microprocessor knee the ankle is also more dorsiflexed at the start and end of the cycle upslope.
  quantity: mean ankle angle in 0-5 % and in 95-100 %, deg
  check:
    type: all
    checks:
    - type: compare
      relation: greater
      a: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [0, 5], reduce: mean,
          where: {subject: AMP01, device: microprocessor knee, slope_deg: 5}, label: start +5 deg}
      b: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [0, 5], reduce: mean, per: slope_deg,
          where: {subject: AMP01, device: microprocessor knee, slope_deg: [-5, 0]}, label: start -5/0 deg}
    - type: compare
      relation: greater
      a: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [95, 100], reduce: mean,
          where: {subject: AMP01, device: microprocessor knee, slope_deg: 5}, label: end +5 deg}
      b: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [95, 100], reduce: mean, per: slope_deg,
          where: {subject: AMP01, device: microprocessor knee, slope_deg: [-5, 0]}, label: end -5/0 deg}
- id: f4_6.mpk_downslope_knee_flexed
  figure: "4.6"
  section: "4.5.1"
  line: 692
  claim: Downslope, the microprocessor knee is heavily flexed in stance, more than on level ground or upslope.
  quantity: peak knee flexion in 0-30 %, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: slopes, metric: peak_knee_flexion_stance_deg,
        where: {subject: AMP01, device: microprocessor knee, slope_deg: -5}, label: -5 deg}
    b: {table: metrics, study: slopes, metric: peak_knee_flexion_stance_deg, per: slope_deg,
        where: {subject: AMP01, device: microprocessor knee, slope_deg: [0, 5]}, label: 0/+5 deg}
- id: f4_6.mpk_downslope_flexion_moment
  figure: "4.6"
  section: "4.5.1"
  line: 692
  claim: That downslope knee flexion comes with a high knee flexion moment.
  quantity: largest knee flexor moment (-knee moment) in stance (0-60 %), N m/kg
  check:
    type: compare
    relation: greater
    a: {table: curves, study: slopes, signal: knee_moment_Nm_per_kg, window_pct: [0, 60], reduce: min, scale: -1,
        where: {subject: AMP01, device: microprocessor knee, slope_deg: -5}, label: -5 deg}
    b: {table: curves, study: slopes, signal: knee_moment_Nm_per_kg, window_pct: [0, 60], reduce: min, scale: -1,
        per: slope_deg, where: {subject: AMP01, device: microprocessor knee, slope_deg: [0, 5]}, label: 0/+5 deg}
- id: f4_6.ampro_monotonic_trends
  figure: "4.6"
  section: "4.5.1"
  line: 701
  claim: With AMPRO II the amputee's sloped-walking kinematics and kinetics follow the monotonic trends of healthy walking.
  quantity: as the findings named
  check: {type: same_as, ids: [f4_6.ankle_moment_rises_ampro, f4_6.knee_extension_rises_ampro,
                               f4_8.power_rises_ampro, f4_6.upslope_df_ampro]}
- id: f4_6.mpk_gradual_flexion
  figure: "4.6"
  section: "4.5.1"
  line: 701
  claim: With the microprocessor knee the knee flexes gradually from heel strike to about 70 % of the cycle (passive yielding, panel M3).
  quantity: knee angle over 0-70 %; largest fall below an earlier value (< 1 deg) and peak time (60-80 %)
  check:
    type: all
    checks:
    - type: threshold
      max: 1.0
      value: {table: curves, study: slopes, signal: knee_angle_deg, window_pct: [0, 70], reduce: max_drop,
              per: slope_deg, where: {subject: AMP01, device: microprocessor knee}, label: "largest fall (deg)"}
    - type: threshold
      min: 60
      max: 80
      value: {table: curves, study: slopes, signal: knee_angle_deg, window_pct: [0, 85], reduce: argmax,
              per: slope_deg, where: {subject: AMP01, device: microprocessor knee}, label: "peak flexion at (%)"}
- id: f4_6.terrain_adaptation
  figure: "4.6"
  section: "4.5.1"
  line: 701
  claim: The upslope dorsiflexion at the start and end of the cycle shows terrain adaptation.
  quantity: as the findings named
  check: {type: same_as, ids: [f4_6.upslope_df_ampro, f4_6.upslope_df_mpk]}
- id: f4_7.slopes
  figure: "4.7"
  section: "4.4"
  line: 663
  claim: The able-bodied subject walked with the prosthesis at -10, -5, 0, +5 and +10 deg.
  quantity: slope angles, deg
  check:
    type: levels
    expected: [-10, -5, 0, 5, 10]
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: slope_deg,
            where: {subject: AB02}, label: able-bodied}
- id: f4_7.speed
  figure: "4.7"
  section: "4.4"
  line: 663
  claim: The able-bodied subject walked at 0.62 m/s on every slope.
  quantity: walking speed, m/s
  check:
    type: threshold
    equals: 0.62
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: speed_m_s, per: slope_deg,
            where: {subject: AB02}, label: speed}
- id: f4_7.cycles
  figure: "4.7"
  section: "4.5"
  line: 681
  claim: The able-bodied results are means of 10 gait cycles.
  quantity: cycles per trial
  check:
    type: threshold
    equals: 10
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: n_cycles, per: slope_deg,
            where: {subject: AB02}, label: cycles}
- id: f4_7.upslope_df_rises
  figure: "4.7"
  section: "4.5.2"
  line: 705
  claim: "Kinematics (i): upslope the ankle is more dorsiflexed at the start and end of the cycle, the more so the steeper the slope."
  quantity: mean ankle angle in 0-5 % and in 95-100 %, deg
  check:
    type: all
    checks:
    - type: monotonic
      order: [0, 5, 10]
      value: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [0, 5], reduce: mean,
              per: slope_deg, where: {subject: AB02}, label: start of cycle}
    - type: monotonic
      order: [0, 5, 10]
      value: {table: curves, study: slopes, signal: ankle_angle_deg, window_pct: [95, 100], reduce: mean,
              per: slope_deg, where: {subject: AB02}, label: end of cycle}
- id: f4_7.downslope_less_pf
  figure: "4.7"
  section: "4.5.2"
  line: 705
  claim: "Kinematics (ii): downslope the ankle plantarflexes less at toe-off than on level ground."
  quantity: peak plantarflexion magnitude, deg
  check:
    type: compare
    relation: less
    a: {table: metrics, study: slopes, metric: peak_plantarflexion_deg, scale: -1, per: slope_deg,
        where: {subject: AB02, slope_deg: [-10, -5]}, label: downslope}
    b: {table: metrics, study: slopes, metric: peak_plantarflexion_deg, scale: -1,
        where: {subject: AB02, slope_deg: 0}, label: level}
- id: f4_7.sloped_more_knee_flexion
  figure: "4.7"
  section: "4.5.2"
  line: 705
  claim: "Kinematics (iii): the knee flexes more in initial stance on every slope than on level ground."
  quantity: peak knee flexion in 0-30 %, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: slopes, metric: peak_knee_flexion_stance_deg, per: slope_deg,
        where: {subject: AB02, slope_deg: [-10, -5, 5, 10]}, label: sloped}
    b: {table: metrics, study: slopes, metric: peak_knee_flexion_stance_deg,
        where: {subject: AB02, slope_deg: 0}, label: level}
- id: f4_7.ankle_torque_monotonic
  figure: "4.7"
  section: "4.5.2"
  line: 705
  claim: "Kinetics (i): the peak ankle torque rises monotonically from -10 to +10 deg."
  quantity: peak plantarflexor moment, N m/kg
  check:
    type: monotonic
    order: [-10, -5, 0, 5, 10]
    value: {table: metrics, study: slopes, metric: peak_ankle_moment_Nm_per_kg, per: slope_deg,
            where: {subject: AB02}, label: able-bodied}
- id: f4_7.upslope_knee_extension
  figure: "4.7"
  section: "4.5.2"
  line: 705
  claim: "Kinetics (ii): the knee extension torque is higher upslope (than level and downslope)."
  quantity: peak knee extensor moment in stance (0-60 %), N m/kg
  check:
    type: compare
    relation: greater
    a: {table: curves, study: slopes, signal: knee_moment_Nm_per_kg, window_pct: [0, 60], reduce: max,
        per: slope_deg, where: {subject: AB02, slope_deg: [5, 10]}, label: upslope}
    b: {table: curves, study: slopes, signal: knee_moment_Nm_per_kg, window_pct: [0, 60], reduce: max,
        per: slope_deg, where: {subject: AB02, slope_deg: [-10, -5, 0]}, label: level/downslope}
- id: f4_7.upslope_more_pf
  figure: "4.7"
  section: "4.5.2"
  line: 707
  claim: Upslope the ankle plantarflexes more at toe-off (than on level ground), with the higher push-off torque and power.
  quantity: peak plantarflexion magnitude, deg
  check:
    type: compare
    relation: greater
    a: {table: metrics, study: slopes, metric: peak_plantarflexion_deg, scale: -1, per: slope_deg,
        where: {subject: AB02, slope_deg: [5, 10]}, label: upslope}
    b: {table: metrics, study: slopes, metric: peak_plantarflexion_deg, scale: -1,
        where: {subject: AB02, slope_deg: 0}, label: level}
- id: f4_7.concl_push_off_rises
  figure: "4.7"
  section: "4.6"
  line: 733
  claim: "Conclusion: push-off assistance from ankle and knee rises from downslope to upslope angles."
  quantity: as the findings named
  check: {type: same_as, ids: [f4_8.power_rises_able_bodied, f4_8.power_rises_ampro, f4_7.ankle_torque_monotonic,
                               f4_6.ankle_moment_rises_ampro, f4_6.knee_extension_rises_ampro, f4_7.upslope_knee_extension]}
- id: f4_7.concl_terrain_adaptation
  figure: "4.7"
  section: "4.6"
  line: 735
  claim: "Conclusion: the ankle angle at the start and end of the cycle follows the slope angle (terrain adaptation)."
  quantity: as the findings named
  check: {type: same_as, ids: [f4_7.upslope_df_rises, f4_6.upslope_df_ampro]}
- id: f4_8.cycles
  figure: "4.8"
  section: "4.5"
  line: 681
  claim: The peak push-off powers are means of 10 gait cycles.
  quantity: cycles per trial
  check:
    type: threshold
    equals: 10
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, field: n_cycles, per: trial,
            label: cycles}
- id: f4_8.power_rises_ampro
  figure: "4.8"
  section: "4.5.1"
  line: 692
  claim: With AMPRO II the amputee's peak push-off power rises from downslope to upslope.
  quantity: peak ankle power, W/kg
  check:
    type: monotonic
    order: [-5, 0, 5]
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, per: slope_deg,
            where: {subject: AMP01, device: AMPRO II, speed_m_s: 0.54}, label: AMPRO II}
- id: f4_8.power_rises_mpk
  figure: "4.8"
  section: "4.5.1"
  line: 692
  claim: With the microprocessor knee the peak push-off power also rises from downslope to upslope.
  quantity: peak ankle power, W/kg
  check:
    type: monotonic
    order: [-5, 0, 5]
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, per: slope_deg,
            where: {subject: AMP01, device: microprocessor knee}, label: microprocessor knee}
- id: f4_8.power_rises_able_bodied
  figure: "4.8"
  section: "4.5.2"
  line: 705
  claim: The able-bodied subject's peak push-off power rises monotonically from -10 to +10 deg.
  quantity: peak ankle power, W/kg
  check:
    type: monotonic
    order: [-10, -5, 0, 5, 10]
    value: {table: metrics, study: slopes, metric: peak_ankle_power_W_per_kg, per: slope_deg,
            where: {subject: AB02}, label: able-bodied}
- id: f4_8.sd_large
  figure: "4.8"
  section: "4.7"
  line: 747
  claim: The SDs of peak push-off power in fig. 4.8 are large and would shrink with toe-off-aware phase estimation.
  quantity: SD of peak ankle power
  measurable: false
  reason: no reference SD is given to call one large, and the improvement is a prediction.

# -------------------------------------------------------------------- figure 5.8 (ch. 5, knee braces)
- id: f5_8.participants
  figure: "5.8"
  section: "5.4.2"
  line: 837
  claim: Ten participants completed the experiment (n = 10 in every test).
  quantity: subjects in the RM-ANOVA of each metric
  check:
    type: all
    checks:
    - type: threshold
      equals: 10
      value: {table: anova, study: brace, metric: migration_norm, field: n_subjects, label: migration}
    - type: threshold
      equals: 10
      value: {table: anova, study: brace, metric: force_top_norm, field: n_subjects, label: top strap}
    - type: threshold
      equals: 10
      value: {table: anova, study: brace, metric: force_bottom_norm, field: n_subjects, label: bottom strap}
- id: f5_8.fit_within_1N
  figure: "5.8"
  section: "5.4.1"
  line: 817
  claim: The three constraining braces were fitted to within 1 N of each other at each strap.
  quantity: per participant, range of the fitted strap forces of SA, PPC and PSC, N
  check:
    type: all
    checks:
    - type: threshold
      max: 1.0
      value: {table: metrics, study: brace, field: f0_top_N, aggregate: range, per: subject,
              where: {brace: [SA, PPC, PSC]}, label: top fit range}
    - type: threshold
      max: 1.0
      value: {table: metrics, study: brace, field: f0_bottom_N, aggregate: range, per: subject,
              where: {brace: [SA, PPC, PSC]}, label: bottom fit range}
- id: f5_8.control_forces_lowest
  figure: "5.8"
  section: "5.4.1"
  line: 819
  claim: Without a constraining mechanism the Control brace always measured lower forces than the other three braces.
  quantity: per participant, peak strap force of Control vs the smallest of SA, PPC, PSC, N
  check:
    type: all
    checks:
    - type: compare
      relation: less
      paired: true
      a: {table: metrics, study: brace, field: peak_top_N, per: subject, where: {brace: Control},
          label: Control top}
      b: {table: metrics, study: brace, field: peak_top_N, aggregate: min, per: subject,
          where: {brace: [SA, PPC, PSC]}, label: lowest constrained top}
    - type: compare
      relation: less
      paired: true
      a: {table: metrics, study: brace, field: peak_bottom_N, per: subject, where: {brace: Control},
          label: Control bottom}
      b: {table: metrics, study: brace, field: peak_bottom_N, aggregate: min, per: subject,
          where: {brace: [SA, PPC, PSC]}, label: lowest constrained bottom}
- id: f5_8.control_migration_under_1cm
  figure: "5.8"
  section: "5.4.2"
  line: 837
  claim: The Control brace was refitted until it migrated no more than 1 cm in five minutes of walking.
  quantity: Control-brace migration per participant, mm
  check:
    type: threshold
    max: 10
    value: {table: metrics, study: brace, field: migration_mm, per: subject, where: {brace: Control},
            label: Control migration}
- id: f5_8.speed
  figure: "5.8"
  section: "5.4.2"
  line: 844
  claim: Each trial had 7 minutes of walking at 1.23 m/s between two sets of 20 leg raises.
  quantity: walking speed, m/s; protocol
  measurable: false
  reason: the brace results tables carry no walking speed or leg-raise count (the brace manifests record only the brace).
- id: f5_8.shapiro_migration_sa
  figure: "5.8"
  section: "5.5"
  line: 864
  claim: Shapiro-Wilk does not reject normality of SA migration (p = 0.325).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: migration_norm, label: SA, p: 0.325}
- id: f5_8.shapiro_migration_ppc
  figure: "5.8"
  section: "5.5"
  line: 864
  claim: Shapiro-Wilk does not reject normality of PPC migration (p = 0.109).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: migration_norm, label: PPC, p: 0.109}
- id: f5_8.shapiro_migration_psc
  figure: "5.8"
  section: "5.5"
  line: 864
  claim: Shapiro-Wilk does not reject normality of PSC migration (p = 0.176).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: migration_norm, label: PSC, p: 0.176}
- id: f5_8.shapiro_top_sa
  figure: "5.8"
  section: "5.5"
  line: 864
  claim: Shapiro-Wilk does not reject normality of the SA top-strap force (p = 0.055).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: force_top_norm, label: SA, p: 0.055}
- id: f5_8.shapiro_top_ppc
  figure: "5.8"
  section: "5.5"
  line: 864
  claim: Shapiro-Wilk does not reject normality of the PPC top-strap force (p = 0.205).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: force_top_norm, label: PPC, p: 0.205}
- id: f5_8.shapiro_top_psc
  figure: "5.8"
  section: "5.5"
  line: 864
  claim: Shapiro-Wilk does not reject normality of the PSC top-strap force (p = 0.262).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: force_top_norm, label: PSC, p: 0.262}
- id: f5_8.shapiro_bottom_sa
  figure: "5.8"
  section: "5.5"
  line: 864
  claim: Shapiro-Wilk does not reject normality of the SA bottom-strap force (p = 0.135).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: force_bottom_norm, label: SA, p: 0.135}
- id: f5_8.shapiro_bottom_ppc
  figure: "5.8"
  section: "5.5"
  line: 866
  claim: Shapiro-Wilk does not reject normality of the PPC bottom-strap force (p = 0.188).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: force_bottom_norm, label: PPC, p: 0.188}
- id: f5_8.shapiro_bottom_psc
  figure: "5.8"
  section: "5.5"
  line: 866
  claim: Shapiro-Wilk does not reject normality of the PSC bottom-strap force (p = 0.331).
  quantity: Shapiro-Wilk p
  check: {type: p_value, source: shapiro, study: brace, metric: force_bottom_norm, label: PSC, p: 0.331}
- id: f5_8.anova_migration
  figure: "5.8"
  section: "5.5"
  line: 866
  claim: The mechanism significantly affects device migration (RM-ANOVA p = 0.0043).
  quantity: RM-ANOVA p
  check: {type: p_value, source: anova, study: brace, metric: migration_norm, p: 0.0043}
- id: f5_8.anova_top
  figure: "5.8"
  section: "5.5"
  line: 866
  claim: The mechanism significantly affects the top-strap force (RM-ANOVA p = 0.007).
  quantity: RM-ANOVA p
  check: {type: p_value, source: anova, study: brace, metric: force_top_norm, p: 0.007}
- id: f5_8.anova_bottom
  figure: "5.8"
  section: "5.5"
  line: 866
  claim: The mechanism significantly affects the bottom-strap force (RM-ANOVA p = 0.0029).
  quantity: RM-ANOVA p
  check: {type: p_value, source: anova, study: brace, metric: force_bottom_norm, p: 0.0029}
- id: f5_8.migration_sa_gt_psc
  figure: "5.8"
  section: "5.5"
  line: 866
  claim: SA migrates significantly more than PSC (Fisher LSD p = 0.022).
  quantity: LSD p and sign of SA - PSC
  check: {type: p_value, source: posthoc, study: brace, metric: migration_norm, contrast: [SA, PSC], p: 0.022,
          direction: greater}
- id: f5_8.migration_ppc_gt_psc
  figure: "5.8"
  section: "5.5"
  line: 866
  claim: PPC migrates significantly more than PSC (Fisher LSD p = 0.007).
  quantity: LSD p and sign of PPC - PSC
  check: {type: p_value, source: posthoc, study: brace, metric: migration_norm, contrast: [PPC, PSC], p: 0.007,
          direction: greater}
- id: f5_8.migration_sa_vs_ppc
  figure: "5.8"
  section: "5.5"
  line: 873
  claim: SA migrates less than PPC, but not significantly.
  quantity: LSD class and sign of SA - PPC
  check: {type: p_value, source: posthoc, study: brace, metric: migration_norm, contrast: [SA, PPC], class: n.s.,
          direction: less}
- id: f5_8.top_ppc_gt_sa
  figure: "5.8"
  section: "5.5"
  line: 873
  claim: The top-strap force of PPC is significantly greater than that of SA (p = 0.004).
  quantity: LSD p and sign of PPC - SA
  check: {type: p_value, source: posthoc, study: brace, metric: force_top_norm, contrast: [PPC, SA], p: 0.004,
          direction: greater}
- id: f5_8.bottom_ppc_gt_sa
  figure: "5.8"
  section: "5.5"
  line: 873
  claim: The bottom-strap force of PPC is significantly greater than that of SA (p = 0.016).
  quantity: LSD p and sign of PPC - SA
  check: {type: p_value, source: posthoc, study: brace, metric: force_bottom_norm, contrast: [PPC, SA], p: 0.016,
          direction: greater}
- id: f5_8.bottom_ppc_gt_psc
  figure: "5.8"
  section: "5.5"
  line: 873
  claim: The bottom-strap force of PPC is significantly greater than that of PSC (p = 0.005).
  quantity: LSD p and sign of PPC - PSC
  note: the printed 0.005 sits on the ** / * boundary (rounded from 0.0045-0.0055), so either class is accepted
  check: {type: p_value, source: posthoc, study: brace, metric: force_bottom_norm, contrast: [PPC, PSC], p: 0.005,
          class: ["**", "*"], direction: greater}
- id: f5_8.top_psc_lt_ppc
  figure: "5.8"
  section: "5.5"
  line: 875
  claim: PSC has a lower top-strap force than PPC, a difference that is not significant (only the bottom one is).
  quantity: LSD class and sign of PSC - PPC
  check: {type: p_value, source: posthoc, study: brace, metric: force_top_norm, contrast: [PSC, PPC], class: n.s.,
          direction: less}
- id: f5_8.bottom_psc_lt_ppc
  figure: "5.8"
  section: "5.5"
  line: 875
  claim: PSC has a significantly lower bottom-strap force than PPC.
  quantity: as the finding named
  check: {type: same_as, ids: [f5_8.bottom_ppc_gt_psc]}
- id: f5_8.top_psc_vs_sa_ns
  figure: "5.8"
  section: "5.5"
  line: 875
  claim: The top-strap forces of PSC and SA do not differ significantly.
  quantity: LSD class of PSC vs SA
  check: {type: p_value, source: posthoc, study: brace, metric: force_top_norm, contrast: [PSC, SA], class: n.s.}
- id: f5_8.bottom_psc_vs_sa_ns
  figure: "5.8"
  section: "5.5"
  line: 875
  claim: The bottom-strap forces of PSC and SA do not differ significantly.
  quantity: LSD class of PSC vs SA
  check: {type: p_value, source: posthoc, study: brace, metric: force_bottom_norm, contrast: [PSC, SA], class: n.s.}
- id: f5_8.psc_force_overestimate
  figure: "5.8"
  section: "5.5"
  line: 875
  claim: The PSC force readings are probably overestimates, the mechanism shearing against the sleeve.
  quantity: true strap force
  measurable: false
  reason: a conjecture about sensor error; the true force is not recorded.
- id: f5_8.force_migration_correlated
  figure: "5.8"
  section: "5.4.2"
  line: 860
  claim: Interaction forces are hypothesised to correlate positively with device migration (restated at line 877).
  quantity: correlation of strap force and migration
  measurable: false
  reason: a working hypothesis; the thesis reports no correlation to compare with.
- id: f5_8.psc_least_migration
  figure: "5.8"
  section: "5.6"
  line: 881
  claim: PSC migrates least of the three constraining mechanisms.
  quantity: mean normalised migration over participants
  check:
    type: compare
    relation: less
    a: {table: metrics, study: brace, field: migration_norm, aggregate: mean, where: {brace: PSC}, label: PSC}
    b: {table: metrics, study: brace, field: migration_norm, aggregate: mean, per: brace,
        where: {brace: [SA, PPC]}, label: SA/PPC}
- id: f5_8.concl_forces
  figure: "5.8"
  section: "5.6"
  line: 881
  claim: "Conclusion: PSC forces do not differ significantly from SA, and are significantly lower than PPC at the bottom strap."
  quantity: as the findings named
  check: {type: same_as, ids: [f5_8.top_psc_vs_sa_ns, f5_8.bottom_psc_vs_sa_ns, f5_8.bottom_ppc_gt_psc]}
- id: f5_8.summary_reduces_forces
  figure: "5.8"
  section: "6"
  line: 908
  claim: "Summary: the self-aligning design significantly reduces both device migration and interaction forces."
  quantity: migration and strap forces
  measurable: false
  reason: goes beyond §5.5, which finds PSC forces not significantly different from SA (line 875); its parts are checked as f5_8.migration_sa_gt_psc, f5_8.migration_ppc_gt_psc, f5_8.top_psc_vs_sa_ns, f5_8.bottom_psc_vs_sa_ns and f5_8.bottom_ppc_gt_psc.
