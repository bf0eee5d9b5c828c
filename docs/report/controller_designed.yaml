format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.07699320587410878
- -110.68885668161286
- -135.98751632443842
denominator:
- 1.0
- 6.060387918445491
- 0.0
margins:
  b_max: 0.4108011607383109
  gamma: 2.436701975722163
  margin_full: 0.04174512419628137
  margin_reduced: 0.04174518268058671
