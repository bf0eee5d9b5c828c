format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.07379823620661262
- -110.31598365134246
- -142.2537960398338
denominator:
- 1.0
- 6.318347318866168
- 0.0
margins:
  b_max: 0.41195192145512494
  gamma: 2.429895208315084
  margin_full: 0.04370051480646327
  margin_reduced: 0.043700576201342184
