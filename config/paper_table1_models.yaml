# Table 1 of the paper: first-order models b/(s + a), valve voltage [V] to contraction [cm]
# (see the design brief, section 2, for why the unit is cm).
# pm-muscle gap config/paper_table1_models.yaml; pm-muscle design config/paper_table1_models.yaml
format: pm_muscle_models/1
source: paper Table 1
input_unit: V
output_unit: cm
models:
  - {name: G1, load_kg: 2.0, supply_pressure_bar: 4.5, sample_time_s: 0.0, numerator: [0.1691], denominator: [1.0, 0.3641]}
  - {name: G2, load_kg: 4.0, supply_pressure_bar: 4.5, sample_time_s: 0.0, numerator: [0.1464], denominator: [1.0, 0.3376]}
  - {name: G3, load_kg: 8.0, supply_pressure_bar: 4.5, sample_time_s: 0.0, numerator: [0.1307], denominator: [1.0, 0.3190]}
  - {name: G4, load_kg: 2.0, supply_pressure_bar: 5.0, sample_time_s: 0.0, numerator: [0.1535], denominator: [1.0, 0.3303]}
  - {name: G5, load_kg: 4.0, supply_pressure_bar: 5.0, sample_time_s: 0.0, numerator: [0.1439], denominator: [1.0, 0.3260]}
  - {name: G6, load_kg: 8.0, supply_pressure_bar: 5.0, sample_time_s: 0.0, numerator: [0.1362], denominator: [1.0, 0.3307]}
  - {name: G7, load_kg: 2.0, supply_pressure_bar: 5.5, sample_time_s: 0.0, numerator: [0.1520], denominator: [1.0, 0.3216]}
  - {name: G8, load_kg: 4.0, supply_pressure_bar: 5.5, sample_time_s: 0.0, numerator: [0.1478], denominator: [1.0, 0.3284]}
  - {name: G9, load_kg: 8.0, supply_pressure_bar: 5.5, sample_time_s: 0.0, numerator: [0.1332], denominator: [1.0, 0.3137]}
