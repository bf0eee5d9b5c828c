format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 24.93/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.05428387981719113
- -53.46186200142992
- -49.590000363461996
denominator:
- 1.0
- 4.270077060392413
- -4.440892098500626e-16
margins:
  b_max: 0.42269126183712546
  gamma: 2.368158725707731
  margin_full: 0.06127477943552578
  margin_reduced: 0.06127486464263133
