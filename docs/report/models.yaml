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
  - 0.1288775743122314
  denominator:
  - 1.0
  - 0.31333451159457315
  fit_percent: 73.06876250920159
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.13291013181621525
  denominator:
  - 1.0
  - 0.32033305026927
  fit_percent: 71.93389735414446
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.12202248628717345
  denominator:
  - 1.0
  - 0.3261480708239826
  fit_percent: 58.52252644879117
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13533394609285598
  denominator:
  - 1.0
  - 0.3092289369366807
  fit_percent: 73.02368234455928
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13992913374918708
  denominator:
  - 1.0
  - 0.3155100117032513
  fit_percent: 72.13566973300843
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13012611424423381
  denominator:
  - 1.0
  - 0.3214691954780253
  fit_percent: 59.88615096772295
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14107141167361886
  denominator:
  - 1.0
  - 0.3043120860346678
  fit_percent: 72.91133451228458
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14622237472668373
  denominator:
  - 1.0
  - 0.31015984960181586
  fit_percent: 72.23469130638011
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.1375382292106091
  denominator:
  - 1.0
  - 0.31621064483404715
  fit_percent: 61.088664269989735
