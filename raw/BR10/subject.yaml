format: gaitstats-raw/1
id: BR10
simulated: true
sex: M
age_years: 30
height_m: 1.7
mass_kg: 85.3
group: able-bodied
device_side: right
knee_width_m: 0.12
notes: Simulated knee-brace participant 10 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 25.1
    brace_f0_bottom_N: 13.4
    migration_mm: 5.4
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 30.1
    brace_f0_bottom_N: 15.8
    migration_mm: 11.9
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 29.8
    brace_f0_bottom_N: 15.5
    migration_mm: 15.3
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 30.2
    brace_f0_bottom_N: 15.5
    migration_mm: 4.7
  notes: simulated; walking bout 60 s instead of 7 min
