format: gaitstats-raw/1
id: BR06
simulated: true
sex: F
age_years: 27
height_m: 1.695
mass_kg: 69.7
group: able-bodied
device_side: right
knee_width_m: 0.112
notes: Simulated knee-brace participant 6 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 17.7
    brace_f0_bottom_N: 23.7
    migration_mm: 5.8
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 20.7
    brace_f0_bottom_N: 27.9
    migration_mm: 13.2
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 20.8
    brace_f0_bottom_N: 28.5
    migration_mm: 10.2
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 20.6
    brace_f0_bottom_N: 28.3
    migration_mm: 8.5
  notes: simulated; walking bout 60 s instead of 7 min
