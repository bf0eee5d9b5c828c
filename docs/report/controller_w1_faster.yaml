format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 99.72/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.10878288889184369
- -226.77973078232552
- -377.87193443392727
denominator:
- 1.0
- 8.62503769894353
- 0.0
margins:
  b_max: 0.4026345418621629
  gamma: 2.486125495767028
  margin_full: 0.028824326565077468
  margin_reduced: 0.028824365265371753
