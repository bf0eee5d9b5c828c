format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 99.72/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.10881195953934905
- -226.77909076726633
- -377.7717911992323
denominator:
- 1.0
- 8.62272762191893
- -3.552713678800501e-15
margins:
  b_max: 0.4026354921101076
  gamma: 2.4861196283368368
  margin_full: 0.028816733059188044
  margin_reduced: 0.028816771749844306
