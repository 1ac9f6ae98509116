format: gaitstats-raw/1
id: BR08
simulated: true
sex: F
age_years: 30
height_m: 1.727
mass_kg: 79.9
group: able-bodied
device_side: right
knee_width_m: 0.113
notes: Simulated knee-brace participant 8 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 25.0
    brace_f0_bottom_N: 18.0
    migration_mm: 4.1
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 30.6
    brace_f0_bottom_N: 21.9
    migration_mm: 4.2
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 30.0
    brace_f0_bottom_N: 22.2
    migration_mm: 5.4
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 29.8
    brace_f0_bottom_N: 21.9
    migration_mm: 5.4
  notes: simulated; walking bout 60 s instead of 7 min
