format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.07665690089636129
- -110.57803653967825
- -136.6921073915728
denominator:
- 1.0
- 6.08570491469109
- 0.0
margins:
  b_max: 0.41114257235266244
  gamma: 2.4346785453815283
  margin_full: 0.0419724301878388
  margin_reduced: 0.04197248907182966
