format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 24.93/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.054508160278255356
- -53.53584933631791
- -49.32921386962806
denominator:
- 1.0
- 4.253483209144871
- -8.881784197001252e-16
margins:
  b_max: 0.42221243263371216
  gamma: 2.370844443769403
  margin_full: 0.0609360001085736
  margin_reduced: 0.06093608494127578
