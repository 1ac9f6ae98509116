# Simulated by gaitstats 0.1.0 (gaitstats simulate --preset demo --seed 20240601).
format: gaitstats-raw/1
id: AB01
simulated: true
sex: M
age_years: null
height_m: 1.7
mass_kg: 70.0
group: able-bodied
device_side: right
knee_width_m: null
notes: Simulated. Able-bodied subject on an L-shape simulator with AMPRO II (thesis section 3.2).
trials:
- id: set_A
  study: reference_angle_sets
  conditions:
    set: A
    speed_m_s: 0.7
    slope_deg: 0
    device: L-shape simulator
  files:
    controller_log: controller/set_A.csv.gz
  measurements:
    n_cycles_expected: 22
  notes: simulated
- id: set_B
  study: reference_angle_sets
  conditions:
    set: B
    speed_m_s: 0.7
    slope_deg: 0
    device: L-shape simulator
  files:
    controller_log: controller/set_B.csv.gz
  measurements:
    n_cycles_expected: 22
  notes: simulated
- id: set_C
  study: reference_angle_sets
  conditions:
    set: C
    speed_m_s: 0.7
    slope_deg: 0
    device: L-shape simulator
  files:
    controller_log: controller/set_C.csv.gz
  measurements:
    n_cycles_expected: 22
  notes: simulated
- id: set_D
  study: reference_angle_sets
  conditions:
    set: D
    speed_m_s: 0.7
    slope_deg: 0
    device: L-shape simulator
  files:
    controller_log: controller/set_D.csv.gz
  measurements:
    n_cycles_expected: 22
  notes: simulated
