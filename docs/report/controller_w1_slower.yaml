format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 24.93/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.05452273948435524
- -53.53556229392447
- -49.316242957167255
denominator:
- 1.0
- 4.252342037492561
- 1.3322676295501878e-15
margins:
  b_max: 0.4222142884457868
  gamma: 2.3708340228957705
  margin_full: 0.06092022067457921
  margin_reduced: 0.06092030548766172
