format: gaitstats-raw/1
id: BR09
simulated: true
sex: M
age_years: 23
height_m: 1.66
mass_kg: 63.2
group: able-bodied
device_side: right
knee_width_m: 0.098
notes: Simulated knee-brace participant 9 (thesis table A.4). Made by gaitstats.simulate.brace; not real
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
    brace_f0_bottom_N: 25.8
    migration_mm: 6.2
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 28.1
    brace_f0_bottom_N: 29.2
    migration_mm: 18.3
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 27.6
    brace_f0_bottom_N: 29.5
    migration_mm: 17.3
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 27.8
    brace_f0_bottom_N: 28.6
    migration_mm: 7.5
  notes: simulated; walking bout 60 s instead of 7 min
