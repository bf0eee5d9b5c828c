format: pm_muscle_controller/1
name: ncfsyn on G2, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.07665279527607625
- -110.57769821621817
- -136.69975905656008
denominator:
- 1.0
- 6.086027002680054
- 3.552713678800501e-15
margins:
  b_max: 0.41114361542795014
  gamma: 2.4346723685787546
  margin_full: 0.04197480455555264
  margin_reduced: 0.04197486344291622
