format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 99.72/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.10833455789947401
- -226.61515114910915
- -379.6453205870132
denominator:
- 1.0
- 8.659241643252516
- 0.0
margins:
  b_max: 0.40287903084264487
  gamma: 2.484616779151673
  margin_full: 0.028966053931079778
  margin_reduced: 0.02896609290231474
