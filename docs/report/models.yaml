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
  - 0.1317986294654589
  denominator:
  - 1.0
  - 0.3150869627657346
  fit_percent: 73.48351567575185
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.13419150682392045
  denominator:
  - 1.0
  - 0.3225016976444985
  fit_percent: 71.24003185886198
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.12149325410746087
  denominator:
  - 1.0
  - 0.32400645451473037
  fit_percent: 57.45394897213368
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13824918743925296
  denominator:
  - 1.0
  - 0.31042166370786217
  fit_percent: 73.38273413719311
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.14113030061869097
  denominator:
  - 1.0
  - 0.3167806273068088
  fit_percent: 71.51221607767074
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.12962359398514003
  denominator:
  - 1.0
  - 0.31947144565141994
  fit_percent: 58.84265569143695
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14397658520330264
  denominator:
  - 1.0
  - 0.3050553206465595
  fit_percent: 73.21817921536709
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14741748351903874
  denominator:
  - 1.0
  - 0.3107248742175528
  fit_percent: 71.7014880896592
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13697742774242128
  denominator:
  - 1.0
  - 0.3140701563129194
  fit_percent: 60.01127492569034
