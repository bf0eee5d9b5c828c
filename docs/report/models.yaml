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
  - 0.14341542156338807
  denominator:
  - 1.0
  - 0.3423330860835311
  fit_percent: 74.69851759605774
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.14181040685323787
  denominator:
  - 1.0
  - 0.3480487675958377
  fit_percent: 69.96065238107508
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.12550065377428857
  denominator:
  - 1.0
  - 0.3385157648902314
  fit_percent: 56.94574860337571
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.14973289857654265
  denominator:
  - 1.0
  - 0.33531820949200836
  fit_percent: 74.49201163688697
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.14885911395969292
  denominator:
  - 1.0
  - 0.34024472436805897
  fit_percent: 70.4812009028469
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.1339825757122034
  denominator:
  - 1.0
  - 0.33454760421886237
  fit_percent: 58.43456914261983
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.15585227314344985
  denominator:
  - 1.0
  - 0.329050412300071
  fit_percent: 74.30541281412786
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.15529559947303015
  denominator:
  - 1.0
  - 0.33235329772738537
  fit_percent: 70.8619566977683
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14119611853856584
  denominator:
  - 1.0
  - 0.3288821005447958
  fit_percent: 59.48722872402266
