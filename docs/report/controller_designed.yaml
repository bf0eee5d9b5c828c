format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.07697263020181401
- -110.6892894356306
- -136.0234480687464
denominator:
- 1.0
- 6.0620128847410735
- -1.7763568394002505e-15
margins:
  b_max: 0.4107998285168249
  gamma: 2.436709877932684
  margin_full: 0.04175605108496285
  margin_reduced: 0.04175610958317639
