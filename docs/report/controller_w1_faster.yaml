format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 99.72/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.10878288883942187
- -226.7797307717106
- -377.8719346294337
denominator:
- 1.0
- 8.625037703003901
- 3.552713678800501e-15
margins:
  b_max: 0.4026345418779232
  gamma: 2.4861254956697136
  margin_full: 0.028824326580472365
  margin_reduced: 0.028824365280687533
