format: pm_muscle_controller/1
name: ncfsyn on G1, W1 = 49.86/s (pm-muscle reproduce)
feedback: positive
input_unit: cm
output_unit: V
sample_time_s: 0.0
numerator:
- 0.07379823620245479
- -110.31598364808848
- -142.253796051138
denominator:
- 1.0
- 6.318347319182899
- -8.881784197001252e-16
margins:
  b_max: 0.41195192146519277
  gamma: 2.4298952082556986
  margin_full: 0.04370051481033333
  margin_reduced: 0.04370057620516743
