format: gaitstats-raw/1
id: BR02
simulated: true
sex: F
age_years: 28
height_m: 1.64
mass_kg: 51.0
group: able-bodied
device_side: right
knee_width_m: 0.093
notes: Simulated knee-brace participant 2 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 31.7
    brace_f0_bottom_N: 20.8
    migration_mm: 7.7
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 37.0
    brace_f0_bottom_N: 23.9
    migration_mm: 5.7
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 36.6
    brace_f0_bottom_N: 24.1
    migration_mm: 19.9
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 37.1
    brace_f0_bottom_N: 23.8
    migration_mm: 10.4
  notes: simulated; walking bout 60 s instead of 7 min
