format: pm_muscle_models/1
source: 'pm-muscle reproduce: first-order fits of bags/identification'
input_unit: V
output_unit: cm
models:
- name: G1
  load_kg: 2.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.13172823072048567
  denominator:
  - 1.0
  - 0.31501792227001973
  fit_percent: 73.48359920287693
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.13436898785319024
  denominator:
  - 1.0
  - 0.32291290861028343
  fit_percent: 71.30322048101236
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.12139543279828331
  denominator:
  - 1.0
  - 0.3239260879892596
  fit_percent: 57.464991649931285
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13793810813533422
  denominator:
  - 1.0
  - 0.30986325846727514
  fit_percent: 73.34746039813366
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.14112150246725969
  denominator:
  - 1.0
  - 0.3169309391902796
  fit_percent: 71.56066703728578
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.12958526452636954
  denominator:
  - 1.0
  - 0.31939205424617806
  fit_percent: 58.89651591181904
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.1440701211498846
  denominator:
  - 1.0
  - 0.3054030354583846
  fit_percent: 73.25414631174229
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14728491037484426
  denominator:
  - 1.0
  - 0.3105367913833536
  fit_percent: 71.70373851016782
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13682235758120945
  denominator:
  - 1.0
  - 0.31385171832936404
  fit_percent: 60.01193149568456
