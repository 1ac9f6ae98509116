format: gaitstats-raw/1
id: BR07
simulated: true
sex: M
age_years: 32
height_m: 1.7
mass_kg: 71.0
group: able-bodied
device_side: right
knee_width_m: 0.112
notes: Simulated knee-brace participant 7 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 24.0
    brace_f0_bottom_N: 13.7
    migration_mm: 5.0
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 29.4
    brace_f0_bottom_N: 16.7
    migration_mm: 15.4
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 29.4
    brace_f0_bottom_N: 16.7
    migration_mm: 18.7
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 29.7
    brace_f0_bottom_N: 17.0
    migration_mm: 8.4
  notes: simulated; walking bout 60 s instead of 7 min
