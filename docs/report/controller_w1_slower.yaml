format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 24.93/s (pm-muscle reproduce, weights stage)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.05450816030431838
- -53.53584934107878
- -49.32921384240795
denominator:
- 1.0
- 4.2534832071747175
- 1.7763568394002505e-15
margins:
  b_max: 0.42221243260293173
  gamma: 2.3708444439422443
  margin_full: 0.06093600007402484
  margin_reduced: 0.06093608490670872
