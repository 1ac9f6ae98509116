# Simulated by gaitstats 0.1.0 (gaitstats simulate --preset demo --seed 20240601).
format: gaitstats-raw/1
id: AB02
simulated: true
sex: F
age_years: null
height_m: 1.64
mass_kg: 50.0
group: able-bodied
device_side: left
knee_width_m: null
notes: Simulated. Able-bodied subject with AMPRO II on an L-shape simulator (thesis section 4.4).
trials:
- id: slope_m10
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: -10.0
    speed_m_s: 0.62
  files:
    controller_log: controller/slope_m10.csv.gz
    treadmill: treadmill/slope_m10.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
- id: slope_m05
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: -5.0
    speed_m_s: 0.62
  files:
    controller_log: controller/slope_m05.csv.gz
    treadmill: treadmill/slope_m05.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
- id: slope_p00
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: 0.0
    speed_m_s: 0.62
  files:
    controller_log: controller/slope_p00.csv.gz
    treadmill: treadmill/slope_p00.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
- id: slope_p05
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: 5.0
    speed_m_s: 0.62
  files:
    controller_log: controller/slope_p05.csv.gz
    treadmill: treadmill/slope_p05.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
- id: slope_p10
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: 10.0
    speed_m_s: 0.62
  files:
    controller_log: controller/slope_p10.csv.gz
    treadmill: treadmill/slope_p10.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
