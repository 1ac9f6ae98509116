format: gaitstats-raw/1
id: BR01
simulated: true
sex: M
age_years: 28
height_m: 1.702
mass_kg: 59.3
group: able-bodied
device_side: right
knee_width_m: 0.101
notes: Simulated knee-brace participant 1 (thesis table A.4). Made by gaitstats.simulate.brace; not real
  data.
trials:
- id: brace_control
  study: brace
  conditions:
    brace: Control
  files:
    brace_force: brace/brace_control.csv.gz
  measurements:
    brace_f0_top_N: 33.3
    brace_f0_bottom_N: 23.5
    migration_mm: 4.5
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_sa
  study: brace
  conditions:
    brace: SA
  files:
    brace_force: brace/brace_sa.csv.gz
  measurements:
    brace_f0_top_N: 37.3
    brace_f0_bottom_N: 26.6
    migration_mm: 9.5
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_ppc
  study: brace
  conditions:
    brace: PPC
  files:
    brace_force: brace/brace_ppc.csv.gz
  measurements:
    brace_f0_top_N: 37.8
    brace_f0_bottom_N: 26.2
    migration_mm: 11.8
  notes: simulated; walking bout 60 s instead of 7 min
- id: brace_psc
  study: brace
  conditions:
    brace: PSC
  files:
    brace_force: brace/brace_psc.csv.gz
  measurements:
    brace_f0_top_N: 37.6
    brace_f0_bottom_N: 26.7
    migration_mm: 5.5
  notes: simulated; walking bout 60 s instead of 7 min
