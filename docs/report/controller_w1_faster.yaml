format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 99.72/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.10832874917365203
- -226.61465051474826
- -379.6663160350902
denominator:
- 1.0
- 8.659701437299923
- -7.105427357601002e-15
margins:
  b_max: 0.40287977496085703
  gamma: 2.4846121900689977
  margin_full: 0.028967672423367292
  margin_reduced: 0.02896771139699922
