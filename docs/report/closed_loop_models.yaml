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
  - 0.11882382162716018
  denominator:
  - 1.0
  - 0.16377711389592634
  fit_percent: 71.71304450446503
  structure: armax
  numerator_std:
  - 0.0024100573294147626
  denominator_std:
  - 0.0
  - 0.011350489082648086
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 8.867220482910698e-127
    cross_correlation_p: 8.17057383186559e-17
    worst_autocorrelation: 0.18110454762848535
    worst_cross_correlation: 0.24382551098640165
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9983635692763282
    numerator:
    - 0.0011872657161265344
    covariance:
    - - 1.2841229288906015e-08
      - 8.092840699260277e-11
    - - 8.09284069925851e-11
      - 5.7978650981504e-10
- name: G2
  load_kg: 4.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.11829853922416664
  denominator:
  - 1.0
  - 0.14863097920727297
  fit_percent: 68.99509445311047
  structure: armax
  numerator_std:
  - 0.0025697625624654732
  denominator_std:
  - 0.0
  - 0.011719119152245746
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 6.518226229324193e-112
    cross_correlation_p: 1.0800447811706977e-14
    worst_autocorrelation: 0.18447299501975215
    worst_cross_correlation: 0.22851459904523677
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9985147942192909
    numerator:
    - 0.0011821066862525037
    covariance:
    - - 1.3693010699770013e-08
      - 2.707765845904894e-11
    - - 2.7077658459011133e-11
      - 6.593504580314399e-10
- name: G3
  load_kg: 8.0
  supply_pressure_bar: 4.5
  sample_time_s: 0.0
  numerator:
  - 0.11629748488173307
  denominator:
  - 1.0
  - 0.12652746672164925
  fit_percent: 69.79548896056902
  structure: armax
  numerator_std:
  - 0.0027988375228453098
  denominator_std:
  - 0.0
  - 0.01211928381753867
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 2.7361152974817754e-100
    cross_correlation_p: 5.932449173189e-14
    worst_autocorrelation: 0.1885490382609583
    worst_cross_correlation: 0.21736071318686095
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9987355254552814
    numerator:
    - 0.0011622394177167373
    covariance:
    - - 1.4650583053394875e-08
      - -5.341692183931576e-11
    - - -5.341692183932953e-11
      - 7.824159180439171e-10
- name: G4
  load_kg: 2.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.12603445292109794
  denominator:
  - 1.0
  - 0.1606630018489442
  fit_percent: 73.4209778878886
  structure: armax
  numerator_std:
  - 0.002534927969239434
  denominator_std:
  - 0.0
  - 0.011766557397281455
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 2.9697666886909657e-123
    cross_correlation_p: 2.1933087150230195e-16
    worst_autocorrelation: 0.1838638409540828
    worst_cross_correlation: 0.24080053844146587
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9983946599206079
    numerator:
    - 0.0012593326175289541
    covariance:
    - - 1.3800770510862797e-08
      - 6.880877913111153e-11
    - - 6.88087791310864e-11
      - 6.414622942686031e-10
- name: G5
  load_kg: 4.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.12688386362935547
  denominator:
  - 1.0
  - 0.1421965942134919
  fit_percent: 68.01280549163491
  structure: armax
  numerator_std:
  - 0.0026585250585227493
  denominator_std:
  - 0.0
  - 0.011915614274484176
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 2.448568372247476e-117
    cross_correlation_p: 3.129765546052263e-13
    worst_autocorrelation: 0.18129568021302697
    worst_cross_correlation: 0.22376018313444665
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9985790445724062
    numerator:
    - 0.0012679369410740552
    covariance:
    - - 1.4157865041667667e-08
      - -1.0646062623113153e-12
    - - -1.0646062623113153e-12
      - 7.057670187290277e-10
- name: G6
  load_kg: 8.0
  supply_pressure_bar: 5.0
  sample_time_s: 0.0
  numerator:
  - 0.12459738136967953
  denominator:
  - 1.0
  - 0.12223418340919574
  fit_percent: 60.06124630844836
  structure: armax
  numerator_std:
  - 0.0028973713446642274
  denominator_std:
  - 0.0
  - 0.01241772569078049
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 3.9916603867175335e-108
    cross_correlation_p: 4.86375474934763e-11
    worst_autocorrelation: 0.18589745571724764
    worst_cross_correlation: 0.19475989020328077
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9987784049213932
    numerator:
    - 0.001245212620915979
    covariance:
    - - 1.5382340173754672e-08
      - -8.53808489778164e-11
    - - -8.538084897783793e-11
      - 8.385511261584062e-10
- name: G7
  load_kg: 2.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.1308635403359276
  denominator:
  - 1.0
  - 0.16188174004871553
  fit_percent: 75.4784943833165
  structure: armax
  numerator_std:
  - 0.002664871311551437
  denominator_std:
  - 0.0
  - 0.012366473136981398
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 8.076673058749797e-93
    cross_correlation_p: 4.0007061233230895e-17
    worst_autocorrelation: 0.18317715559273137
    worst_cross_correlation: 0.2440094850389511
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9983824921776496
    numerator:
    - 0.0013075767538088426
    covariance:
    - - 1.5243532812669615e-08
      - 7.675323816493904e-11
    - - 7.675323816494717e-11
      - 7.088983565278023e-10
- name: G8
  load_kg: 4.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.13378355780571585
  denominator:
  - 1.0
  - 0.13925437002784222
  fit_percent: 68.80419200347929
  structure: armax
  numerator_std:
  - 0.0027977103973200754
  denominator_std:
  - 0.0
  - 0.012497788168835424
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 5.372345948189547e-101
    cross_correlation_p: 9.453235012057988e-16
    worst_autocorrelation: 0.18686750192051577
    worst_cross_correlation: 0.22356764827293776
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.9986084254387918
    numerator:
    - 0.0013369045130371
    covariance:
    - - 1.557602984133813e-08
      - -2.0875214385509663e-11
    - - -2.087521438560341e-11
      - 7.816502266854703e-10
- name: G9
  load_kg: 8.0
  supply_pressure_bar: 5.5
  sample_time_s: 0.0
  numerator:
  - 0.1315312170328275
  denominator:
  - 1.0
  - 0.11954988760070465
  fit_percent: 69.16375166259724
  structure: armax
  numerator_std:
  - 0.0030329538817028103
  denominator_std:
  - 0.0
  - 0.01303850810384541
  delay_samples: 1
  delay_s: 0.0
  residuals:
    whiteness_passed: false
    cross_correlation_passed: false
    whiteness_p: 6.505292717154636e-107
    cross_correlation_p: 2.689992092679875e-15
    worst_autocorrelation: 0.1927440236467923
    worst_cross_correlation: 0.23575849603863042
  closed_loop: true
  estimate:
    sample_time_s: 0.01
    denominator:
    - -0.998805215448088
    numerator:
    - 0.0013145262564352525
    covariance:
    - - 1.6959670307047748e-08
      - -1.1914837426873116e-10
    - - -1.1914837426872477e-10
      - 9.189314134384837e-10
