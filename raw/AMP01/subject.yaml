# Simulated by gaitstats 0.1.0 (gaitstats simulate --preset demo --seed 20240601).
format: gaitstats-raw/1
id: AMP01
simulated: true
sex: F
age_years: null
height_m: 1.64
mass_kg: 66.0
group: transfemoral amputee
device_side: right
knee_width_m: null
notes: 'Simulated. Own device: Ottobock X3 knee + Freedom Runaway foot (thesis sections 3.3, 4.4).'
trials:
- id: disc_01
  study: continuous_vs_discrete
  conditions:
    controller: discrete
    speed_m_s: 0.67
    slope_deg: 0
    device: AMPRO II
  files:
    controller_log: controller/disc_01.csv.gz
    c3d: c3d/disc_01.c3d
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 30
  notes: simulated
- id: cont_01
  study: continuous_vs_discrete
  conditions:
    controller: continuous
    speed_m_s: 0.67
    slope_deg: 0
    device: AMPRO II
  files:
    controller_log: controller/cont_01.csv.gz
    c3d: c3d/cont_01.c3d
  measurements:
    time_offset_s: null
    sync_channel: Voltage.Sync
    n_cycles_expected: 30
  notes: simulated
- id: ampro_m05
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: -5.0
    speed_m_s: 0.54
  files:
    controller_log: controller/ampro_m05.csv.gz
    treadmill: treadmill/ampro_m05.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
- id: ampro_p00
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: 0.0
    speed_m_s: 0.54
  files:
    controller_log: controller/ampro_p00.csv.gz
    treadmill: treadmill/ampro_p00.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
- id: ampro_p05
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: 5.0
    speed_m_s: 0.54
  files:
    controller_log: controller/ampro_p05.csv.gz
    treadmill: treadmill/ampro_p05.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
- id: ampro_p00_fast
  study: slopes
  conditions:
    device: AMPRO II
    slope_deg: 0.0
    speed_m_s: 0.72
  files:
    controller_log: controller/ampro_p00_fast.csv.gz
    treadmill: treadmill/ampro_p00_fast.csv.gz
  measurements:
    time_offset_s: null
    sync_channel: null
    n_cycles_expected: 13
  notes: simulated
- id: mpk_m05
  study: slopes
  conditions:
    device: microprocessor knee
    slope_deg: -5.0
    speed_m_s: 0.54
  files:
    c3d: c3d/mpk_m05.c3d
  measurements:
    n_cycles_expected: 13
  notes: simulated
- id: mpk_p00
  study: slopes
  conditions:
    device: microprocessor knee
    slope_deg: 0.0
    speed_m_s: 0.54
  files:
    c3d: c3d/mpk_p00.c3d
  measurements:
    n_cycles_expected: 13
  notes: simulated
- id: mpk_p05
  study: slopes
  conditions:
    device: microprocessor knee
    slope_deg: 5.0
    speed_m_s: 0.54
  files:
    c3d: c3d/mpk_p05.c3d
  measurements:
    n_cycles_expected: 13
  notes: simulated
