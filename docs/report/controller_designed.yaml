format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.07665279527607193
- -110.57769821621795
- -136.69975905657796
denominator:
- 1.0
- 6.086027002680087
- 8.881784197001252e-16
margins:
  b_max: 0.4111436154279512
  gamma: 2.4346723685787484
  margin_full: 0.04197480455559014
  margin_reduced: 0.04197486344291404
