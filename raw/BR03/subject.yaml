format: gaitstats-raw/1
id: BR03
simulated: true
sex: M
age_years: 27
height_m: 1.803
mass_kg: 74.7
group: able-bodied
device_side: right
knee_width_m: 0.104
notes: Simulated knee-brace participant 3 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 18.9
    brace_f0_bottom_N: 16.3
    migration_mm: 8.3
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 26.5
    brace_f0_bottom_N: 22.6
    migration_mm: 10.0
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 26.8
    brace_f0_bottom_N: 23.1
    migration_mm: 6.9
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 26.3
    brace_f0_bottom_N: 23.4
    migration_mm: 7.5
  notes: simulated; walking bout 60 s instead of 7 min
