nominal: G2
b_max: 0.41114361542795014
gamma: 2.4346723685787546
margins:
  b_max: 0.41114361542795014
  gamma: 2.4346723685787546
  margin_full: 0.04197480455555264
  margin_reduced: 0.04197486344291622
robust: true
controller_order: 3
reduced_numerator:
- 0.07665279527607625
- -110.57769821621817
- -136.69975905656008
reduced_denominator:
- 1.0
- 6.086027002680054
- 3.552713678800501e-15
checks:
- name: G1
  gap: 0.006093843979209073
  shaped_gap: 0.01529596172619125
  margin: 0.041694289179166295
  inside: true
  worst_shaped_gap: 0.02943374377812739
  worst_margin: 0.04141146988753545
  worst_inside: true
- name: G2
  gap: 0.0
  shaped_gap: 6.80469039183086e-16
  margin: 0.04197486344291622
  inside: true
  worst_shaped_gap: 0.014927763089838801
  worst_margin: 0.041650268634811034
  worst_inside: true
- name: G3
  gap: 0.03527842857600876
  shaped_gap: 0.04290770060551758
  margin: 0.04154066511396725
  inside: true
  worst_shaped_gap: 0.06390364336664223
  worst_margin: 0.04108424007422275
  worst_inside: true
- name: G4
  gap: 0.019239514155941037
  shaped_gap: 0.009658811968895552
  margin: 0.04192083897791076
  inside: true
  worst_shaped_gap: 0.022797950603165282
  worst_margin: 0.04216989065961857
  worst_inside: true
- name: G5
  gap: 0.024138854753860094
  shaped_gap: 0.025878901412960374
  margin: 0.04219054520010619
  inside: true
  worst_shaped_gap: 0.03989962385602896
  worst_margin: 0.0424410047512034
  worst_inside: true
- name: G6
  gap: 0.008670150712854166
  shaped_gap: 0.010620115577662771
  margin: 0.04186846525456857
  inside: true
  worst_shaped_gap: 0.03074379504332838
  worst_margin: 0.04146522615500539
  worst_inside: true
- name: G7
  gap: 0.04077852569049669
  shaped_gap: 0.030410765246279944
  margin: 0.042079603962604295
  inside: true
  worst_shaped_gap: 0.043493979419707215
  worst_margin: 0.04231458967669178
  worst_inside: true
- name: G8
  gap: 0.047228370400877955
  shaped_gap: 0.04800414587540224
  margin: 0.04234387734697078
  inside: true
  worst_shaped_gap: 0.06167683981964947
  worst_margin: 0.04257801318589294
  worst_inside: true
- name: G9
  gap: 0.01697833351819902
  shaped_gap: 0.017242431442569654
  margin: 0.04210772651740077
  inside: true
  worst_shaped_gap: 0.035722224938660264
  worst_margin: 0.04244306060699817
  worst_inside: true
