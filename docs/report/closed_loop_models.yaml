format: pm_muscle_models/1
source: "pm-muscle reproduce: first-order fits (direct prediction error) of the H\u221E\
  \ law's closed-loop runs in bags/closed_loop_identification"
input_unit: V
output_unit: cm
models:
- name: G1
  load_kg: 2.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.11927402939871919
  denominator:
  - 1.0
  - 0.162187909309703
  fit_percent: 71.18995288990804
  structure: armax
  numerator_std:
  - 0.002407981095376138
  denominator_std:
  - 0.0
  - 0.011308555310288572
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 2.4709185425454164e-129
    cross_correlation_p: 2.2572994363023467e-18
    worst_autocorrelation: 0.18171047897131554
    worst_cross_correlation: 0.24242172289805888
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9983794354420309
    numerator:
    - 0.0011917735764176707
    covariance:
    - - 1.2746927237067442e-08
      - 7.373706321481912e-11
    - - 7.373706321481671e-11
      - 5.788052235201138e-10
  noise:
    c:
    - -0.4215359223256495
    c_std:
    - 0.014002405287152082
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.11681401533513774
  denominator:
  - 1.0
  - 0.1477708843942721
  fit_percent: 69.80363466012132
  structure: armax
  numerator_std:
  - 0.0025794230893751756
  denominator_std:
  - 0.0
  - 0.011863021089436184
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 7.407177166750584e-110
    cross_correlation_p: 3.3662259632207026e-20
    worst_autocorrelation: 0.18423419417870926
    worst_cross_correlation: 0.2326464839624278
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9985233824301764
    numerator:
    - 0.0011672774928062843
    covariance:
    - - 1.4031596368884369e-08
      - 2.3033066943429832e-11
    - - 2.3033066943392173e-11
      - 6.643283015573067e-10
  noise:
    c:
    - -0.39092898378401847
    c_std:
    - 0.014212467353546351
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.11416858010364096
  denominator:
  - 1.0
  - 0.1315255955121835
  fit_percent: 68.1911831329199
  structure: armax
  numerator_std:
  - 0.0027815278665696353
  denominator_std:
  - 0.0
  - 0.012181898737356795
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 1.1430384206609186e-101
    cross_correlation_p: 1.9343610561444947e-15
    worst_autocorrelation: 0.17854869067383114
    worst_cross_correlation: 0.2053985191349004
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9986856086149067
    numerator:
    - 0.0011409353255705651
    covariance:
    - - 1.4800880539216328e-08
      - -2.4357979614294095e-11
    - - -2.4357979614400417e-11
      - 7.726959016105508e-10
  noise:
    c:
    - -0.36774543193767545
    c_std:
    - 0.014359175141102984
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.12582765730066475
  denominator:
  - 1.0
  - 0.16177681281923714
  fit_percent: 72.01425231975671
  structure: armax
  numerator_std:
  - 0.002529997608826611
  denominator_std:
  - 0.0
  - 0.011762934882454718
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 2.3031921858381915e-126
    cross_correlation_p: 5.087396102790065e-12
    worst_autocorrelation: 0.18213142086073691
    worst_cross_correlation: 0.23177630957204043
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9983835397532879
    numerator:
    - 0.001257259321771338
    covariance:
    - - 1.379196702565851e-08
      - 7.454965129509104e-11
    - - 7.454965129512075e-11
      - 6.389549317161675e-10
  noise:
    c:
    - -0.40180504437757514
    c_std:
    - 0.014140785320371023
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.12407955425458822
  denominator:
  - 1.0
  - 0.14863725129942532
  fit_percent: 68.85640600379435
  structure: armax
  numerator_std:
  - 0.002674684858327816
  denominator_std:
  - 0.0
  - 0.012137278365188731
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 1.56600916165983e-120
    cross_correlation_p: 4.678721947372437e-13
    worst_autocorrelation: 0.1810456160009556
    worst_cross_correlation: 0.22325255560146234
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9985147315915248
    numerator:
    - 0.0012398738570640856
    covariance:
    - - 1.4687625083803741e-08
      - 2.697939385275787e-11
    - - 2.697939385284144e-11
      - 7.142923373996624e-10
  noise:
    c:
    - -0.382924716737877
    c_std:
    - 0.014264319652445564
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.12365991555414842
  denominator:
  - 1.0
  - 0.12610799713212792
  fit_percent: 62.34529740590644
  structure: armax
  numerator_std:
  - 0.002902280143060156
  denominator_std:
  - 0.0
  - 0.012511343387117213
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 1.2251018307903295e-104
    cross_correlation_p: 5.594822948760301e-15
    worst_autocorrelation: 0.17858834462673537
    worst_cross_correlation: 0.2007845684224289
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9987397148558771
    numerator:
    - 0.0012358197579896558
    covariance:
    - - 1.5613940774879734e-08
      - -5.861502879557108e-11
    - - -5.861502879554098e-11
      - 8.413280868339938e-10
  noise:
    c:
    - -0.35361466526226
    c_std:
    - 0.01444367764476907
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13167483414942496
  denominator:
  - 1.0
  - 0.15852034258685457
  fit_percent: 73.63703560558379
  structure: armax
  numerator_std:
  - 0.002666631991083263
  denominator_std:
  - 0.0
  - 0.012313629174818274
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 2.2750142906116134e-102
    cross_correlation_p: 5.620350823076381e-19
    worst_autocorrelation: 0.18357917086386338
    worst_cross_correlation: 0.23456759473516986
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9984160523454435
    numerator:
    - 0.0013157052357543454
    covariance:
    - - 1.5114551027214992e-08
      - 5.951869595492033e-11
    - - 5.951869595489415e-11
      - 7.098814617728123e-10
  noise:
    c:
    - -0.38352284437701933
    c_std:
    - 0.014262583149112664
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13264380828619463
  denominator:
  - 1.0
  - 0.14154539627519364
  fit_percent: 74.7612648174783
  structure: armax
  numerator_std:
  - 0.0028034259934252
  denominator_std:
  - 0.0
  - 0.012541650137965536
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 7.714245843275277e-98
    cross_correlation_p: 7.7407687242748e-19
    worst_autocorrelation: 0.1849925094510195
    worst_cross_correlation: 0.25590031170159
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9985855473197296
    numerator:
    - 0.001325499769606867
    covariance:
    - - 1.5684833589805112e-08
      - -1.5975458993097192e-11
    - - -1.597545899317475e-11
      - 7.848225096451155e-10
  noise:
    c:
    - -0.3671227752709548
    c_std:
    - 0.014363621879255741
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13085714739378293
  denominator:
  - 1.0
  - 0.11918870411803141
  fit_percent: 69.43217979239739
  structure: armax
  numerator_std:
  - 0.003038147880429492
  denominator_std:
  - 0.0
  - 0.013105948062076279
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 4.00916425745396e-107
    cross_correlation_p: 6.268096528028231e-16
    worst_autocorrelation: 0.19116544328634172
    worst_cross_correlation: 0.23831638578424097
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9988088229740651
    numerator:
    - 0.0013077919489793643
    covariance:
    - - 1.713569111975653e-08
      - -1.2776429814365138e-10
    - - -1.2776429814366433e-10
      - 9.220947799915702e-10
  noise:
    c:
    - -0.33609497123052456
    c_std:
    - 0.014542932476087176
