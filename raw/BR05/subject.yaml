format: gaitstats-raw/1
id: BR05
simulated: true
sex: M
age_years: 28
height_m: 1.727
mass_kg: 65.2
group: able-bodied
device_side: right
knee_width_m: 0.097
notes: Simulated knee-brace participant 5 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 25.4
    brace_f0_bottom_N: 19.5
    migration_mm: 6.4
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 28.9
    brace_f0_bottom_N: 21.5
    migration_mm: 9.6
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 29.0
    brace_f0_bottom_N: 21.5
    migration_mm: 14.9
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 29.0
    brace_f0_bottom_N: 21.9
    migration_mm: 6.9
  notes: simulated; walking bout 60 s instead of 7 min
