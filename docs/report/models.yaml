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
  - 0.12886999469676153
  denominator:
  - 1.0
  - 0.3133234102450244
  fit_percent: 73.06872180064536
  structure: armax
  numerator_std:
  - 0.0011949963053523827
  denominator_std:
  - 0.0
  - 0.008257274664311129
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 4.409469775695704e-255
    cross_correlation_p: 1.0936684802523117e-129
    worst_autocorrelation: 0.20894503113043356
    worst_cross_correlation: 0.30531125278561977
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9968716693529587
    numerator:
    - 0.0012866831545675537
    covariance:
    - - 6.775665680775119e-09
      - 3.2214937611756157e-10
    - - 3.221493761175613e-10
      - 1.419365958991444e-10
  noise:
    c:
    - -0.28819060568253435
    c_std:
    - 0.010452782871533808
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.1328958667143545
  denominator:
  - 1.0
  - 0.3203039631859592
  fit_percent: 71.9300540504326
  structure: armax
  numerator_std:
  - 0.0013005574908359606
  denominator_std:
  - 0.0
  - 0.008921537143323987
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 4.527904004273811e-220
    cross_correlation_p: 9.466464778580036e-118
    worst_autocorrelation: 0.19119100816045684
    worst_cross_correlation: 0.3078422426051899
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9968020846270539
    numerator:
    - 0.0013268325840854341
    covariance:
    - - 7.908557034579707e-09
      - 3.8547944050477904e-10
    - - 3.854794405047793e-10
      - 1.6808787852525321e-10
  noise:
    c:
    - -0.22449598702924572
    c_std:
    - 0.010636928220360699
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.1220200146178838
  denominator:
  - 1.0
  - 0.3261515700024284
  fit_percent: 58.52338236570746
  structure: armax
  numerator_std:
  - 0.0016851320765339506
  denominator_std:
  - 0.0
  - 0.01278599523959837
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 0.0
    cross_correlation_p: 9.053853471300256e-91
    worst_autocorrelation: 0.22818478454992716
    worst_cross_correlation: 0.3256037260163949
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.996743797264631
    numerator:
    - 0.00121821245675916
    covariance:
    - - 1.6241874868986255e-08
      - 7.216325393747882e-10
    - - 7.216325393747885e-10
      - 2.821550553285691e-10
  noise:
    c:
    - -0.04348167148321185
    c_std:
    - 0.010905090340664052
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13532964522775076
  denominator:
  - 1.0
  - 0.3092251504101465
  fit_percent: 73.02619460160508
  structure: armax
  numerator_std:
  - 0.0012351662783362976
  denominator_std:
  - 0.0
  - 0.00808316039687021
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 4.640085440992643e-255
    cross_correlation_p: 3.409164557904508e-129
    worst_autocorrelation: 0.20847902109421496
    worst_cross_correlation: 0.2918245160175099
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.99691252458136
    numerator:
    - 0.0013512062408240562
    covariance:
    - - 6.493464909217849e-09
      - 3.230804634530602e-10
    - - 3.2308046345306006e-10
      - 1.5165200457341875e-10
  noise:
    c:
    - -0.2723474370196927
    c_std:
    - 0.010503125297231809
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13992436546803627
  denominator:
  - 1.0
  - 0.31551670240901436
  fit_percent: 72.13625785673202
  structure: armax
  numerator_std:
  - 0.0013349638560546594
  denominator_std:
  - 0.0
  - 0.008639887588866139
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 3.1381665596311953e-224
    cross_correlation_p: 5.197915448809244e-119
    worst_autocorrelation: 0.19575134256014803
    worst_cross_correlation: 0.2959583307541493
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.996849805284522
    numerator:
    - 0.001397038550728146
    covariance:
    - - 7.417808901853629e-09
      - 3.7950348761064265e-10
    - - 3.7950348761064296e-10
      - 1.7711637667931167e-10
  noise:
    c:
    - -0.21295434622583834
    c_std:
    - 0.010664942108280773
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.13013759247174705
  denominator:
  - 1.0
  - 0.3215071424204056
  fit_percent: 59.8886463544172
  structure: armax
  numerator_std:
  - 0.0017120518872341115
  denominator_std:
  - 0.0
  - 0.012101498522490234
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 0.0
    cross_correlation_p: 6.722019732983459e-97
    worst_autocorrelation: 0.22058951483679873
    worst_cross_correlation: 0.3299491468644078
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9967900913835134
    numerator:
    - 0.0012992861566280798
    covariance:
    - - 1.4550761713557562e-08
      - 6.882865485894102e-10
    - - 6.882865485894109e-10
      - 2.9126870067363047e-10
  noise:
    c:
    - -0.038153264204524806
    c_std:
    - 0.010907286712513375
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.14106949575149802
  denominator:
  - 1.0
  - 0.3043259838980407
  fit_percent: 72.91244257556629
  structure: armax
  numerator_std:
  - 0.001271788772892917
  denominator_std:
  - 0.0
  - 0.007925470345825797
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 2.321148218824578e-266
    cross_correlation_p: 1.3446945135512404e-129
    worst_autocorrelation: 0.20902300412495164
    worst_cross_correlation: 0.2783458683484463
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9969613661823252
    numerator:
    - 0.0014085505777135497
    covariance:
    - - 6.243192827490182e-09
      - 3.229282660019357e-10
    - - 3.229282660019363e-10
      - 1.607941817768795e-10
  noise:
    c:
    - -0.2566445872255702
    c_std:
    - 0.01055021034440497
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.1462089521333322
  denominator:
  - 1.0
  - 0.31013636896891317
  fit_percent: 72.23283228577432
  structure: armax
  numerator_std:
  - 0.0013655176225218432
  denominator_std:
  - 0.0
  - 0.008389485420003498
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 6.64158345713728e-241
    cross_correlation_p: 1.771007297688948e-120
    worst_autocorrelation: 0.19949549338096287
    worst_cross_correlation: 0.2823891456489648
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.996903440570809
    numerator:
    - 0.0014598246276817045
    covariance:
    - - 6.994824732879858e-09
      - 3.7300887246750926e-10
    - - 3.7300887246750967e-10
      - 1.853369078230136e-10
  noise:
    c:
    - -0.20313736693710657
    c_std:
    - 0.01068778286780733
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13752824878614922
  denominator:
  - 1.0
  - 0.3162122900345295
  fit_percent: 61.08618664989842
  structure: armax
  numerator_std:
  - 0.001733245504599277
  denominator_std:
  - 0.0
  - 0.011505800747494964
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 0.0
    cross_correlation_p: 9.277946513145036e-100
    worst_autocorrelation: 0.2151295204405454
    worst_cross_correlation: 0.32805365898627886
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9968428713447474
    numerator:
    - 0.0013731103718392882
    covariance:
    - - 1.3154886719572173e-08
      - 6.561965679050982e-10
    - - 6.56196567905098e-10
      - 2.985561607595717e-10
  noise:
    c:
    - -0.03370813158101705
    c_std:
    - 0.010908885933095372
