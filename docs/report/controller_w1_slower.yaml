format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 24.93/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.05428387981718794
- -53.46186200143011
- -49.59000036346576
denominator:
- 1.0
- 4.270077060392389
- 4.440892098500626e-16
margins:
  b_max: 0.4226912618371244
  gamma: 2.368158725707737
  margin_full: 0.06127477943545112
  margin_reduced: 0.061274864642628206
