format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.07697263020180853
- -110.68928943563046
- -136.02344806874206
denominator:
- 1.0
- 6.06201288474108
- 1.7763568394002505e-15
margins:
  b_max: 0.41079982851682517
  gamma: 2.436709877932682
  margin_full: 0.041756051084960756
  margin_reduced: 0.04175610958317706
