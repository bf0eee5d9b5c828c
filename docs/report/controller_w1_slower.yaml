format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 24.93/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.05428678057694547
- -53.46208622515884
- -49.5871775004496
denominator:
- 1.0
- 4.269851847939457
- 0.0
margins:
  b_max: 0.42268980925596344
  gamma: 2.3681668639279536
  margin_full: 0.061271267562886714
  margin_reduced: 0.06127135276592815
