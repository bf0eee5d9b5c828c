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
  - 0.13179862933817718
  denominator:
  - 1.0
  - 0.31508696236273265
  fit_percent: 73.48351564068658
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.13419150663261112
  denominator:
  - 1.0
  - 0.32250169698662706
  fit_percent: 71.24003180711732
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.12149325429502932
  denominator:
  - 1.0
  - 0.3240064554855857
  fit_percent: 57.453949046220586
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13824918730148328
  denominator:
  - 1.0
  - 0.3104216632993997
  fit_percent: 73.38273410560284
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.14113030046691566
  denominator:
  - 1.0
  - 0.3167806268241783
  fit_percent: 71.51221604313227
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.1296235938132546
  denominator:
  - 1.0
  - 0.31947144484086976
  fit_percent: 58.84265563261659
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.1439765850206799
  denominator:
  - 1.0
  - 0.3050553201347309
  fit_percent: 73.21817918068314
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.1474174785115511
  denominator:
  - 1.0
  - 0.31072485993298254
  fit_percent: 71.70148714919094
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13697743139584537
  denominator:
  - 1.0
  - 0.3140701713397131
  fit_percent: 60.01127599733018
