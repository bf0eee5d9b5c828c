format: pm_muscle_models/1
source: 'pm-muscle reproduce: first-order fits of bags/identification'
input_unit: V
output_unit: cm
models:
- name: G1
  load_kg: 2.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.1288775743122314
  denominator:
  - 1.0
  - 0.31333451159457315
  fit_percent: 73.0687625092014
  structure: armax
  numerator_std:
  - 0.0011943617569363091
  denominator_std:
  - 0.0
  - 0.008252452547282439
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 7.335161741368902e-257
    cross_correlation_p: 5.691486754248249e-131
    worst_autocorrelation: 0.20963295036709315
    worst_cross_correlation: 0.30603793911121757
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9968715586867563
    numerator:
    - 0.0012867587607161262
    covariance:
    - - 6.767752726996561e-09
      - 3.2180332840524434e-10
    - - 3.2180332840524413e-10
      - 1.417858629120964e-10
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.1329101318162138
  denominator:
  - 1.0
  - 0.3203330502692589
  fit_percent: 71.9338973541441
  structure: armax
  numerator_std:
  - 0.0012993812627999123
  denominator_std:
  - 0.0
  - 0.00891281336376487
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 6.493965013052469e-221
    cross_correlation_p: 2.5790440350036564e-118
    worst_autocorrelation: 0.1926611976416427
    worst_cross_correlation: 0.3083303094840575
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9968017946864434
    numerator:
    - 0.0013269748140032009
    covariance:
    - - 7.893093497703849e-09
      - 3.8478528831358354e-10
    - - 3.8478528831358426e-10
      - 1.6778386979188874e-10
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.12202248628717183
  denominator:
  - 1.0
  - 0.3261480708239826
  fit_percent: 58.522526448790515
  structure: armax
  numerator_std:
  - 0.0016859875213562786
  denominator_std:
  - 0.0
  - 0.012791668723161202
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 0.0
    cross_correlation_p: 7.783530920200953e-91
    worst_autocorrelation: 0.22860604994930855
    worst_cross_correlation: 0.3255784958509236
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9967438321424757
    numerator:
    - 0.0012182371544914442
    covariance:
    - - 1.625629310171147e-08
      - 7.22330965737348e-10
    - - 7.223309657373492e-10
      - 2.824416305128142e-10
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.135333946092856
  denominator:
  - 1.0
  - 0.3092289369366807
  fit_percent: 73.02368234455938
  structure: armax
  numerator_std:
  - 0.001236122279193593
  denominator_std:
  - 0.0
  - 0.00808902014148762
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 9.277025206959036e-255
    cross_correlation_p: 1.781675771895745e-130
    worst_autocorrelation: 0.20649912527178113
    worst_cross_correlation: 0.29201408943303875
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9969124868330035
    numerator:
    - 0.001351249157477295
    covariance:
    - - 6.502882475044205e-09
      - 3.2356937881779955e-10
    - - 3.2356937881779903e-10
      - 1.518868441847519e-10
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.1399291337491866
  denominator:
  - 1.0
  - 0.3155100117032513
  fit_percent: 72.135669733008
  structure: armax
  numerator_std:
  - 0.0013344336800249948
  denominator_std:
  - 0.0
  - 0.00863582970635323
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 1.99220473793807e-225
    cross_correlation_p: 1.2215446417038629e-119
    worst_autocorrelation: 0.19706962839575018
    worst_cross_correlation: 0.29641143211151644
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9968498719808117
    numerator:
    - 0.00139708620510797
    covariance:
    - - 7.4108437083635206e-09
      - 3.791850487657324e-10
    - - 3.791850487657332e-10
      - 1.7697574032908488e-10
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13012611424423629
  denominator:
  - 1.0
  - 0.3214691954780365
  fit_percent: 59.88615096772364
  structure: armax
  numerator_std:
  - 0.0017118955755557224
  denominator_std:
  - 0.0
  - 0.012099750551493075
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 0.0
    cross_correlation_p: 1.2956194477464635e-96
    worst_autocorrelation: 0.22059266566068964
    worst_cross_correlation: 0.3294661755806224
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9967904696349467
    numerator:
    - 0.0012991718050378803
    covariance:
    - - 1.4546569559580587e-08
      - 6.881374192281345e-10
    - - 6.881374192281341e-10
      - 2.9121573925072584e-10
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14107141167361903
  denominator:
  - 1.0
  - 0.3043120860346678
  fit_percent: 72.91133451228504
  structure: armax
  numerator_std:
  - 0.0012717111058906095
  denominator_std:
  - 0.0
  - 0.007924607842724415
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 4.1581988326993164e-265
    cross_correlation_p: 3.5717269218577412e-130
    worst_autocorrelation: 0.21033645096389478
    worst_cross_correlation: 0.2779227060789204
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9969615047386634
    numerator:
    - 0.0014085698056419721
    covariance:
    - - 6.241835783747026e-09
      - 3.2286778028545985e-10
    - - 3.228677802854596e-10
      - 1.607745894190088e-10
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14622237472668323
  denominator:
  - 1.0
  - 0.31015984960180476
  fit_percent: 72.2346913063802
  structure: armax
  numerator_std:
  - 0.0013656929756936179
  denominator_std:
  - 0.0
  - 0.008390189360217036
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 1.1072903476148914e-240
    cross_correlation_p: 1.661332780312855e-120
    worst_autocorrelation: 0.20057187747240524
    worst_cross_correlation: 0.2823561513859541
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9969032064915994
    numerator:
    - 0.0014599584743733502
    covariance:
    - - 6.995995332339418e-09
      - 3.730964033979238e-10
    - - 3.7309640339792413e-10
      - 1.8538442896732748e-10
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13753822921060965
  denominator:
  - 1.0
  - 0.31621064483404715
  fit_percent: 61.088664269990225
  structure: armax
  numerator_std:
  - 0.0017331576236230845
  denominator_std:
  - 0.0
  - 0.0115045563226669
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 0.0
    cross_correlation_p: 2.8686585044990526e-99
    worst_autocorrelation: 0.21501372859293533
    worst_cross_correlation: 0.3276445790206228
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9968428877448112
    numerator:
    - 0.0013732100297435177
    covariance:
    - - 1.3152041738482407e-08
      - 6.56082684942129e-10
    - - 6.560826849421297e-10
      - 2.985258904309076e-10
