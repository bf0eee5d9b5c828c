format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.0769726302388096
- -110.68928944280823
- -136.02344799640667
denominator:
- 1.0
- 6.062012881909716
- -2.6645352591003757e-15
margins:
  b_max: 0.4107998284947289
  gamma: 2.436709878063749
  margin_full: 0.04175605106207717
  margin_reduced: 0.041756109560304365
