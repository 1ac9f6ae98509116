format: gaitstats-raw/1
id: BR04
simulated: true
sex: M
age_years: 26
height_m: 1.778
mass_kg: 85.3
group: able-bodied
device_side: right
knee_width_m: 0.102
notes: Simulated knee-brace participant 4 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 16.5
    brace_f0_bottom_N: 20.3
    migration_mm: 6.8
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 22.7
    brace_f0_bottom_N: 27.9
    migration_mm: 13.0
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 22.8
    brace_f0_bottom_N: 27.7
    migration_mm: 8.2
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 22.7
    brace_f0_bottom_N: 27.9
    migration_mm: 9.5
  notes: simulated; walking bout 60 s instead of 7 min
