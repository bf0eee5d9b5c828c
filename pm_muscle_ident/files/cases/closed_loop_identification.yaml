# Closed-loop identification: the paper's H∞ law at Table 1's nine conditions, each run a
# record that `pm-muscle fit` fits by the direct prediction-error method (the bag holds the
# reference, the command and the measurement).  Not in the paper: its Table 1 comes from
# open-loop PRBS experiments, which on a real rig slam the load; a square wave of 20 ± 5 mm
# with a 20 s period (three periods in N = 6000 samples) stays inside the stroke at every
# condition and excites the loop at its odd harmonics.
format: pm_muscle_case/1
name: closed_loop_identification
title: 'Closed-loop identification: square wave 20 ± 5 mm, period 20 s, at the nine conditions'
samples: 6000
sample_time_s: 0.01
settle_s: 6.0
runs:
  - {label: 2 kg 4.5 bar, load_kg: 2.0, supply_pressure_bar: 4.5,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
  - {label: 4 kg 4.5 bar, load_kg: 4.0, supply_pressure_bar: 4.5,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
  - {label: 8 kg 4.5 bar, load_kg: 8.0, supply_pressure_bar: 4.5,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
  - {label: 2 kg 5 bar, load_kg: 2.0, supply_pressure_bar: 5.0,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
  - {label: 4 kg 5 bar, load_kg: 4.0, supply_pressure_bar: 5.0,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
  - {label: 8 kg 5 bar, load_kg: 8.0, supply_pressure_bar: 5.0,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
  - {label: 2 kg 5.5 bar, load_kg: 2.0, supply_pressure_bar: 5.5,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
  - {label: 4 kg 5.5 bar, load_kg: 4.0, supply_pressure_bar: 5.5,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
  - {label: 8 kg 5.5 bar, load_kg: 8.0, supply_pressure_bar: 5.5,
     reference: {mode: square, offset_m: 0.020, amplitude_m: 0.005, period_s: 20.0, start_s: 0.0}}
