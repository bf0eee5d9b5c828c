format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 24.93/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.05450816027825238
- -53.53584933631786
- -49.32921386963002
denominator:
- 1.0
- 4.253483209144868
- 1.3322676295501878e-15
margins:
  b_max: 0.4222124326337121
  gamma: 2.3708444437694034
  margin_full: 0.060936000108547
  margin_reduced: 0.06093608494127452
