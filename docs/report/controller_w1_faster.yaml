format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 99.72/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.10878288883942584
- -226.77973077171043
- -377.8719346294841
denominator:
- 1.0
- 8.625037703003883
- -7.105427357601002e-15
margins:
  b_max: 0.40263454187792336
  gamma: 2.4861254956697127
  margin_full: 0.02882432658044305
  margin_reduced: 0.02882436528068568
