format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 99.72/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.10832874917364477
- -226.614650514749
- -379.6663160350413
denominator:
- 1.0
- 8.65970143729988
- -7.105427357601002e-15
margins:
  b_max: 0.4028797749608559
  gamma: 2.4846121900690044
  margin_full: 0.028967672423348245
  margin_reduced: 0.028967711397000672
