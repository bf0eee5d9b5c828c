base: 'the paper''s muscle and our valve, no effect (model: ideal)'
fit:
  rig:
    valve:
      characteristic_exponent: 2.0
      proportional_band: 60227.54637537659
      fill_conductance: 6.497308975402589e-11
      exhaust_conductance: 4.290421444397523e-10
      critical_pressure_ratio: 0.5982
      dead_volume: 4.839e-05
      volume_per_contraction: 0.00165
      polytropic_index: 1.2
      air_temperature: 293.15
    effects:
      friction_force: 7.112871561961757
      friction_per_pressure: 3.2706592242889606e-05
      friction_presliding: 0.00019189595418067754
      friction_elements: 4
      friction_sliding_ratio: 0.3296579067602378
      valve_dead_band: 6496.017631849728
      valve_hysteresis: 0.11531442004613777
      supply_droop: 10239.135197560554
      transport_delay: 0.001
    muscle:
      fc_linear: 0.002431784560624569
      fc_quadratic: -1.2909473593439068e-09
      k_constant: 5711.397652265436
      k_slope: 0.030707514522688068
      b_inflate_constant: 1014.650712214797
      b_inflate_slope: 0.006941818239014106
      b_deflate_constant: 602.7627993355229
      b_deflate_slope: -0.0008066975464440415
  parameters:
  - name: friction_force
    unit: N
    base: 0.0
    value: 7.112871561961757
    sigma: 0.07218892685494148
    low: 6.9269252087770505
    high: 7.298817915146464
    status: free
    reason: ''
  - name: friction_per_pressure
    unit: N/Pa
    base: 0.0
    value: 3.2706592242889606e-05
    sigma: 4.557217866505417e-07
    low: 3.153273071056948e-05
    high: 3.388045377520973e-05
    status: free
    reason: ''
  - name: friction_presliding
    unit: m
    base: 0.0002
    value: 0.00019189595418067754
    sigma: 3.7402040559159914e-06
    low: 0.00018249967051568654
    high: 0.00020177602034491087
    status: free
    reason: ''
  - name: friction_sliding_ratio
    unit: '-'
    base: 1.0
    value: 0.3296579067602378
    sigma: 0.00348069371930961
    low: 0.3208130553315093
    high: 0.3387466117214089
    status: free
    reason: ''
  - name: valve_dead_band
    unit: Pa
    base: 0.0
    value: 6496.017631849728
    sigma: 9.95549068426894
    low: 6470.3739872139795
    high: 6521.661276485476
    status: free
    reason: ''
  - name: valve_hysteresis
    unit: V
    base: 0.0
    value: 0.11531442004613777
    sigma: 0.009071638522566216
    low: 0.09194742770850867
    high: 0.13868141238376688
    status: free
    reason: ''
  - name: supply_droop
    unit: Pa
    base: 0.0
    value: 10239.135197560554
    sigma: 147.67038493030725
    low: 9858.761492790723
    high: 10619.508902330384
    status: free
    reason: ''
  - name: transport_delay
    unit: s
    base: 0.0
    value: 0.001
    sigma: 0.0001343542909176826
    low: 0.0006539262803966993
    high: 0.0013460737196033007
    status: free
    reason: ''
  - name: proportional_band
    unit: Pa
    base: 60220.0
    value: 60227.54637537659
    sigma: 13.888088219761848
    low: 60191.78365281014
    high: 60263.33034623056
    status: free
    reason: ''
  - name: fill_conductance
    unit: m³/(s·Pa)
    base: 6.497e-11
    value: 6.497308975402589e-11
    sigma: 1.9466287844321097e-14
    low: 6.492296726242671e-11
    high: 6.502325094170243e-11
    status: free
    reason: ''
  - name: exhaust_conductance
    unit: m³/(s·Pa)
    base: 4.288e-10
    value: 4.290421444397523e-10
    sigma: 5.0236836678040265e-14
    low: 4.289127624358687e-10
    high: 4.2917156547185895e-10
    status: free
    reason: ''
  - name: characteristic_exponent
    unit: '-'
    base: 2.0
    value: 2.0
    sigma: null
    low: null
    high: null
    status: base
    reason: ''
  - name: dead_volume
    unit: m³
    base: 4.839e-05
    value: 4.839e-05
    sigma: null
    low: null
    high: null
    status: base
    reason: ''
  - name: volume_per_contraction
    unit: m³/m
    base: 0.00165
    value: 0.00165
    sigma: null
    low: null
    high: null
    status: base
    reason: ''
  - name: force_gain
    unit: '-'
    base: 1.0
    value: 1.0007343870882999
    sigma: 0.00017780411387994738
    low: 1.0002764988273407
    high: 1.0011924849529632
    status: free
    reason: ''
  - name: stiffness_gain
    unit: '-'
    base: 1.0
    value: 1.0002447727259958
    sigma: 0.00010356469990274522
    low: 0.9999780433070831
    high: 1.0005115732910534
    status: free
    reason: ''
  - name: damping_gain
    unit: '-'
    base: 1.0
    value: 1.004604665559205
    sigma: 0.003090288485841988
    low: 0.9966760628230471
    high: 1.0125963406853726
    status: free
    reason: ''
  correlation_names:
  - friction_force
  - friction_per_pressure
  - friction_presliding
  - friction_sliding_ratio
  - valve_dead_band
  - valve_hysteresis
  - supply_droop
  - transport_delay
  - proportional_band
  - fill_conductance
  - exhaust_conductance
  - force_gain
  - stiffness_gain
  - damping_gain
  correlation:
  - - 1.0
    - 0.2649001290951531
    - 0.12068465856025785
    - -0.722235792706886
    - -0.19376786337168134
    - 0.0037579951786612287
    - 0.012220920812963281
    - -0.5237974578225579
    - 0.015787330186564173
    - 0.16841869834609238
    - 0.10124517141063977
    - -0.1355706851882569
    - 0.04301582291561646
    - 0.2288291436516919
  - - 0.26490012909515803
    - 1.0000000000000002
    - 0.08220917307716573
    - -0.6408894514402463
    - 0.43630915582626234
    - -0.032032156628551293
    - 0.10496247324854771
    - -0.36929253222124436
    - -0.35492960835318776
    - 0.048667922848812994
    - 0.07928613835008202
    - 0.071421377059473
    - -0.09109533657316668
    - 0.4683161694525639
  - - 0.12068465856026339
    - 0.08220917307716612
    - 1.0000000000000002
    - -0.3137838804790893
    - 0.26773079787053927
    - 0.00605812535239276
    - 0.04707230938069364
    - 0.17775031044060768
    - -0.11531372604622034
    - -0.03316854872536517
    - -0.2400396223601994
    - -0.011789329180751347
    - -0.036694199069636634
    - 0.08694319188669809
  - - -0.7222357927068732
    - -0.6408894514402302
    - -0.31378388047908334
    - 1.0000000000000002
    - -0.46340053742013665
    - -0.017429458365747497
    - -0.15462233436598435
    - 0.4730737303094603
    - 0.3383094532826499
    - -0.19375739966640473
    - 0.03531819548253995
    - 0.13448544383613384
    - 0.11161278663989396
    - -0.6616466020352825
  - - -0.19376786337169136
    - 0.43630915582625646
    - 0.2677307978705384
    - -0.4634005374201306
    - 1.0
    - -0.2666759469324462
    - 0.27733664317059253
    - -0.057086132064467936
    - -0.5508452340663899
    - 0.20056928827097287
    - -0.12972695010154675
    - -0.15332618318799862
    - -0.275824852286663
    - 0.6436596189304843
  - - 0.0037579951786597095
    - -0.03203215662854982
    - 0.006058125352391919
    - -0.01742945836574968
    - -0.2666759469324437
    - 1.0
    - -0.15438470163542864
    - 0.012678096577748599
    - 0.005043720610771739
    - -0.1335688209244461
    - -0.036558295420917666
    - 0.010948513138374466
    - 0.023546655818963078
    - 0.02667341950348912
  - - 0.012220920812971707
    - 0.10496247324854817
    - 0.04707230938069996
    - -0.15462233436597153
    - 0.27733664317060025
    - -0.15438470163543583
    - 0.9999999999999999
    - -0.07071479336119124
    - -0.13451348209512493
    - 0.8283132671121155
    - 0.07435500736499404
    - -0.0949574036149586
    - -0.12652913459080384
    - 0.20071237713702292
  - - -0.5237974578225582
    - -0.3692925322212401
    - 0.17775031044061224
    - 0.47307373030947236
    - -0.05708613206447345
    - 0.012678096577750179
    - -0.07071479336120642
    - 1.0
    - 0.14103840113362112
    - -0.3653716782523111
    - -0.5196053859347441
    - 0.2557237742558985
    - 0.12655779083054255
    - -0.7144811711863226
  - - 0.01578733018657433
    - -0.35492960835317916
    - -0.11531372604621642
    - 0.3383094532826369
    - -0.5508452340663825
    - 0.005043720610768816
    - -0.13451348209510272
    - 0.14103840113361552
    - 1.0000000000000002
    - 0.14619288135477687
    - 0.4412157763361758
    - -0.48548962242296395
    - -0.2407114614593864
    - -0.4263089136754583
  - - 0.1684186983461041
    - 0.04866792284881034
    - -0.03316854872536363
    - -0.19375739966639732
    - 0.20056928827097562
    - -0.13356882092445488
    - 0.8283132671121206
    - -0.3653716782523
    - 0.14619288135476433
    - 1.0
    - 0.45911468911561365
    - -0.5393555475344548
    - -0.3192365960199781
    - 0.3530450120102364
  - - 0.10124517141064443
    - 0.07928613835008494
    - -0.24003962236019788
    - 0.03531819548253148
    - -0.12972695010154825
    - -0.036558295420919096
    - 0.07435500736500225
    - -0.5196053859347376
    - 0.44121577633617304
    - 0.45911468911560915
    - 1.0
    - -0.42325967028488076
    - -0.2230101204527462
    - 0.29918341496977074
  - - -0.13557068518825935
    - 0.07142137705948638
    - -0.011789329180748409
    - 0.1344854438361297
    - -0.15332618318798516
    - 0.010948513138377507
    - -0.09495740361496716
    - 0.2557237742558872
    - -0.48548962242298027
    - -0.539355547534456
    - -0.4232596702848906
    - 1.0
    - 0.7638535658471535
    - -0.23215805676094725
  - - 0.04301582291560521
    - -0.09109533657317397
    - -0.03669419906964079
    - 0.1116127866399138
    - -0.2758248522866724
    - 0.023546655818967987
    - -0.12652913459082335
    - 0.1265577908305498
    - -0.2407114614593892
    - -0.31923659601999355
    - -0.22301012045275806
    - 0.7638535658471668
    - 1.0000000000000002
    - -0.20867935695220743
  - - 0.22882914365169182
    - 0.4683161694525725
    - 0.08694319188669743
    - -0.6616466020353008
    - 0.6436596189304948
    - 0.026673419503488064
    - 0.20071237713701998
    - -0.7144811711863256
    - -0.42630891367547974
    - 0.3530450120102313
    - 0.29918341496977063
    - -0.23215805676095222
    - -0.20867935695218978
    - 1.0
  rms_error_m: 4.834111674866655e-05
  samples: 75591
  rounds: 1
  starts: 1
  evaluations: 3951
  seconds: 58.60373242601054
truth:
  friction_force: 7.6
  friction_per_pressure: 3.2e-05
  friction_presliding: 0.0002
  friction_sliding_ratio: 0.315
  valve_dead_band: 6500.0
  valve_hysteresis: 0.06
  supply_droop: 10000.0
  transport_delay: 0.001
  proportional_band: 60220.0
  fill_conductance: 6.497e-11
  exhaust_conductance: 4.288e-10
  characteristic_exponent: 2.0
  dead_volume: 4.839e-05
  volume_per_contraction: 0.00165
  force_gain: 1.0
  stiffness_gain: 1.0
  damping_gain: 1.0
checks:
- name: bags/identification/prbs_2kg_4p5bar
  load_kg: 2.0
  supply_bar: 4.5
  part: held-out
  samples: 3600
  twin_fit_percent: 99.24416948645725
  linear_fit_percent: 73.06872180064536
  whiteness_p: 0.9594999945142584
  linear_note: ''
- name: bags/identification/prbs_4kg_4p5bar
  load_kg: 4.0
  supply_bar: 4.5
  part: held-out
  samples: 3600
  twin_fit_percent: 99.27503638779673
  linear_fit_percent: 71.9300540504326
  whiteness_p: 0.9806462875782768
  linear_note: ''
- name: bags/identification/prbs_8kg_4p5bar
  load_kg: 8.0
  supply_bar: 4.5
  part: held-out
  samples: 3600
  twin_fit_percent: 99.32483339515052
  linear_fit_percent: 58.52338236570746
  whiteness_p: 0.712842023227947
  linear_note: ''
- name: bags/identification/prbs_2kg_5bar
  load_kg: 2.0
  supply_bar: 5.0
  part: held-out
  samples: 3600
  twin_fit_percent: 99.27490540781893
  linear_fit_percent: 73.02619460160508
  whiteness_p: 0.9527952252685427
  linear_note: ''
- name: bags/identification/prbs_4kg_5bar
  load_kg: 4.0
  supply_bar: 5.0
  part: held-out
  samples: 3600
  twin_fit_percent: 99.30720873198156
  linear_fit_percent: 72.13625785673202
  whiteness_p: 0.962857680962786
  linear_note: ''
- name: bags/identification/prbs_8kg_5bar
  load_kg: 8.0
  supply_bar: 5.0
  part: held-out
  samples: 3600
  twin_fit_percent: 99.36030788499254
  linear_fit_percent: 59.8886463544172
  whiteness_p: 0.6495614416998378
  linear_note: ''
- name: bags/identification/prbs_2kg_5p5bar
  load_kg: 2.0
  supply_bar: 5.5
  part: held-out
  samples: 3600
  twin_fit_percent: 99.30451478350062
  linear_fit_percent: 72.91244257556629
  whiteness_p: 0.9415019817982376
  linear_note: ''
- name: bags/identification/prbs_4kg_5p5bar
  load_kg: 4.0
  supply_bar: 5.5
  part: held-out
  samples: 3600
  twin_fit_percent: 99.33816875707174
  linear_fit_percent: 72.23283228577432
  whiteness_p: 0.9310674907675734
  linear_note: ''
- name: bags/identification/prbs_8kg_5p5bar
  load_kg: 8.0
  supply_bar: 5.5
  part: held-out
  samples: 3600
  twin_fit_percent: 99.38883746676925
  linear_fit_percent: 61.08618664989842
  whiteness_p: 0.8361329255185639
  linear_note: ''
- name: bags/closed_loop_identification/hinf_2kg4p5bar
  load_kg: 2.0
  supply_bar: 4.5
  part: whole
  samples: 6000
  twin_fit_percent: 98.47646903960351
  linear_fit_percent: -35.25308961600151
  whiteness_p: 0.0
  linear_note: ''
- name: bags/closed_loop_identification/hinf_4kg4p5bar
  load_kg: 4.0
  supply_bar: 4.5
  part: whole
  samples: 6000
  twin_fit_percent: 98.47297685595215
  linear_fit_percent: -54.902146668207784
  whiteness_p: 0.0
  linear_note: ''
- name: bags/closed_loop_identification/hinf_8kg4p5bar
  load_kg: 8.0
  supply_bar: 4.5
  part: whole
  samples: 6000
  twin_fit_percent: 98.66095778545483
  linear_fit_percent: -73.40834049407621
  whiteness_p: 0.0
  linear_note: ''
- name: bags/closed_loop_identification/hinf_2kg5bar
  load_kg: 2.0
  supply_bar: 5.0
  part: whole
  samples: 6000
  twin_fit_percent: 98.29625272204669
  linear_fit_percent: -40.43544161734096
  whiteness_p: 0.0
  linear_note: ''
- name: bags/closed_loop_identification/hinf_4kg5bar
  load_kg: 4.0
  supply_bar: 5.0
  part: whole
  samples: 6000
  twin_fit_percent: 98.31148823141314
  linear_fit_percent: -58.7363087353175
  whiteness_p: 0.0
  linear_note: ''
- name: bags/closed_loop_identification/hinf_8kg5bar
  load_kg: 8.0
  supply_bar: 5.0
  part: whole
  samples: 6000
  twin_fit_percent: 98.62081753701311
  linear_fit_percent: -72.51864731499043
  whiteness_p: 0.0
  linear_note: ''
- name: bags/closed_loop_identification/hinf_2kg5p5bar
  load_kg: 2.0
  supply_bar: 5.5
  part: whole
  samples: 6000
  twin_fit_percent: 98.4000002213059
  linear_fit_percent: -45.462875812865875
  whiteness_p: 0.0
  linear_note: ''
- name: bags/closed_loop_identification/hinf_4kg5p5bar
  load_kg: 4.0
  supply_bar: 5.5
  part: whole
  samples: 6000
  twin_fit_percent: 98.46712141202325
  linear_fit_percent: -60.21083498405942
  whiteness_p: 0.0
  linear_note: ''
- name: bags/closed_loop_identification/hinf_8kg5p5bar
  load_kg: 8.0
  supply_bar: 5.5
  part: whole
  samples: 6000
  twin_fit_percent: 98.49368190703477
  linear_fit_percent: -72.76770175125822
  whiteness_p: 0.0
  linear_note: ''
twin_map:
  hinf:
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
  - - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
  - - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - unstable
    - unstable
    - unstable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - stable
    - unstable
    - unstable
    - unstable
    - unstable
  designed:
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
  - - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
  - - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - unstable
    - unstable
    - unstable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - unstable
    - unstable
    - unstable
    - unstable
    - unstable
  - - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - unstable
    - unstable
    - unstable
    - unstable
    - unstable
  pid:
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - out of reach
    - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - out of reach
    - out of reach
    - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
    - stable
  - - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - out of reach
    - stable
    - stable
    - stable
    - stable
    - stable
conditions:
- - 2.0
  - 4.5
- - 4.0
  - 4.5
- - 8.0
  - 4.5
- - 2.0
  - 5.0
- - 4.0
  - 5.0
- - 8.0
  - 5.0
- - 2.0
  - 5.5
- - 4.0
  - 5.5
- - 8.0
  - 5.5
rig_hunting_m:
  hinf:
  - 0.0007485279838612899
  - 0.00075225239047794
  - 0.0007683437693578633
  - 0.00078284077288358
  - 0.0008331989062031198
  - 0.0008653534518439088
  - 0.000742529995124936
  - 0.0007974563324141155
  - 0.0009141883640287132
  designed:
  - 0.0007497291419557017
  - 0.0008271604710538387
  - 0.000744592702505719
  - 0.0007188634561217343
  - 0.0007811338583015442
  - 0.0008727003433718662
  - 0.0008886366098512233
  - 0.0008948688731089983
  - 0.0009689064796032411
  pid:
  - 0.0004780883524573877
  - 0.00048698022642960047
  - 0.000680980629602479
  - 0.0004520645118713078
  - 0.0005053669541640708
  - 0.00048148013819077073
  - 0.0004560737632327838
  - 0.0004841906175259564
  - 0.0005569376823370935
twin_hunting_m:
  hinf:
  - 0.0007729510796647791
  - 0.0008030309549012238
  - 0.0007957636920792113
  - 0.0007992414108420644
  - 0.0007985521019677928
  - 0.000950638600845561
  - 0.0008687060444334885
  - 0.0009729024332909321
  - 0.0010126456700213435
  designed:
  - 0.0008084640936114294
  - 0.000810187203034874
  - 0.0008220832227997035
  - 0.0008092438277525899
  - 0.0008446125855391395
  - 0.0008958427717339242
  - 0.000982423535174689
  - 0.0010794612507413238
  - 0.0011615594231428918
  pid:
  - 0.00045437640279336056
  - 0.00045527908209396645
  - 0.0005710379963423211
  - 0.00045903229762448566
  - 0.0004623685597374694
  - 0.0005509134454792543
  - 0.00045998370793529433
  - 0.0004607115968823239
  - 0.00047310286954577174
rig_status:
  hinf:
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  designed:
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  pid:
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
twin_status:
  hinf:
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  designed:
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  pid:
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
  - stable
