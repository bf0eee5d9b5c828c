nominal: G2
b_max: 0.41114257235266244
gamma: 2.4346785453815283
margins:
  b_max: 0.41114257235266244
  gamma: 2.4346785453815283
  margin_full: 0.0419724301878388
  margin_reduced: 0.04197248907182966
robust: true
controller_order: 3
reduced_numerator:
- 0.07665690089636129
- -110.57803653967825
- -136.6921073915728
reduced_denominator:
- 1.0
- 6.08570491469109
- 8.881784197001252e-16
checks:
- name: G1
  gap: 0.006085204425341136
  shaped_gap: 0.015271917839249916
  margin: 0.04169247632756779
  inside: true
  worst_shaped_gap: 0.02941818686604611
  worst_margin: 0.04140951639278506
  worst_inside: true
- name: G2
  gap: 0.0
  shaped_gap: 8.312617308714009e-16
  margin: 0.04197248907182966
  inside: true
  worst_shaped_gap: 0.014943097391688151
  worst_margin: 0.04164756957294605
  worst_inside: true
- name: G3
  gap: 0.03528274433649127
  shaped_gap: 0.04284667866788562
  margin: 0.04153936045775446
  inside: true
  worst_shaped_gap: 0.06385051563670384
  worst_margin: 0.04108323854708088
  worst_inside: true
- name: G4
  gap: 0.01923818970619889
  shaped_gap: 0.009696959081651826
  margin: 0.04191924016882145
  inside: true
  worst_shaped_gap: 0.022825111149802003
  worst_margin: 0.04216807765959138
  worst_inside: true
- name: G5
  gap: 0.0241242217306583
  shaped_gap: 0.02590942203507194
  margin: 0.0421890359533026
  inside: true
  worst_shaped_gap: 0.03994143598847556
  worst_margin: 0.04243956651976868
  worst_inside: true
- name: G6
  gap: 0.008674675053410585
  shaped_gap: 0.010520935015819619
  margin: 0.04186820305957604
  inside: true
  worst_shaped_gap: 0.030647179651572546
  worst_margin: 0.041465076189236456
  worst_inside: true
- name: G7
  gap: 0.04076178222178256
  shaped_gap: 0.03045654109106436
  margin: 0.04207830283926878
  inside: true
  worst_shaped_gap: 0.04354041321016196
  worst_margin: 0.042313265624281136
  worst_inside: true
- name: G8
  gap: 0.047228014294106266
  shaped_gap: 0.048004148926290145
  margin: 0.04234162944263146
  inside: true
  worst_shaped_gap: 0.06168396308681454
  worst_margin: 0.04257573995337666
  worst_inside: true
- name: G9
  gap: 0.016955742719061608
  shaped_gap: 0.017257690348222374
  margin: 0.04210595751347278
  inside: true
  worst_shaped_gap: 0.035741281937932044
  worst_margin: 0.04244129481604571
  worst_inside: true
