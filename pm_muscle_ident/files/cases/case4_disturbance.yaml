# Case 4, beyond the paper: its claim of robust performance "for external disturbances",
# measured.  At Table 1's nine conditions the reference is held at 20 mm (a step at the start,
# settled long before the first disturbance); at 20 s a force of 20 N pulls the load down for
# 10 s (a pulse: a limb that pulls, then lets go), and at 40 s the load grows by 2 kg (a load
# picked up).  N = 6000 samples, 60 s a run.  The settling window serves the RMS columns; the
# disturbance table measures each response from its recorded time.
format: pm_muscle_case/1
name: case4
title: 'Case 4: 20 mm held against a 20 N pull for 10 s, then a 2 kg load step, at the nine conditions'
samples: 6000
sample_time_s: 0.01
settle_s: 6.0
runs:
  - {label: 2 kg 4.5 bar, load_kg: 2.0, supply_pressure_bar: 4.5,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 4.0}]}
  - {label: 4 kg 4.5 bar, load_kg: 4.0, supply_pressure_bar: 4.5,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 6.0}]}
  - {label: 8 kg 4.5 bar, load_kg: 8.0, supply_pressure_bar: 4.5,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 10.0}]}
  - {label: 2 kg 5 bar, load_kg: 2.0, supply_pressure_bar: 5.0,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 4.0}]}
  - {label: 4 kg 5 bar, load_kg: 4.0, supply_pressure_bar: 5.0,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 6.0}]}
  - {label: 8 kg 5 bar, load_kg: 8.0, supply_pressure_bar: 5.0,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 10.0}]}
  - {label: 2 kg 5.5 bar, load_kg: 2.0, supply_pressure_bar: 5.5,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 4.0}]}
  - {label: 4 kg 5.5 bar, load_kg: 4.0, supply_pressure_bar: 5.5,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 6.0}]}
  - {label: 8 kg 5.5 bar, load_kg: 8.0, supply_pressure_bar: 5.5,
     reference: {mode: step, offset_m: 0.0, amplitude_m: 0.020, period_s: 1.0, start_s: 0.0},
     disturbances: [{at_s: 20.0, force_n: 20.0, duration_s: 10.0}, {at_s: 40.0, load_kg: 10.0}]}
