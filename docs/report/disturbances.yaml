case: case4
ideal:
  hinf:
    2 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010791015625000004
      recovery_s: 0.8299999999999823
      iae: 0.0010841796874999736
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.1499999999999755
      iae: 0.001074121093749974
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0010791015625000004
      recovery_s: 0.8299999999999823
      iae: 0.0015553222656249598
      window_s: 19.989999999999576
    4 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010302734374999997
      recovery_s: 0.8299999999999823
      iae: 0.0010577148437499748
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.0899999999999768
      iae: 0.0010609863281249748
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.0010546874999999983
      recovery_s: 0.8299999999999823
      iae: 0.0015274414062499601
      window_s: 19.989999999999576
    8 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 0.8299999999999823
      iae: 0.0010136718749999757
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012890625000000003
      recovery_s: 1.0699999999999772
      iae: 0.001034912109374975
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 0.8199999999999825
      iae: 0.001475488281249961
      window_s: 19.989999999999576
    2 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010791015625000004
      recovery_s: 1.029999999999978
      iae: 0.001136523437499973
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.0999999999999766
      iae: 0.0011318847656249726
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0010791015625000004
      recovery_s: 0.799999999999983
      iae: 0.0016055175781249584
      window_s: 19.989999999999576
    4 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010302734374999997
      recovery_s: 1.029999999999978
      iae: 0.0011199218749999734
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.0899999999999768
      iae: 0.0011198242187499736
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.0010302734374999997
      recovery_s: 0.799999999999983
      iae: 0.0015855468749999596
      window_s: 19.989999999999576
    8 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 1.029999999999978
      iae: 0.0010665527343749746
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012890625000000003
      recovery_s: 1.0599999999999774
      iae: 0.0010797851562499743
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 0.799999999999983
      iae: 0.0015244628906249601
      window_s: 19.989999999999576
    2 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010546874999999983
      recovery_s: 1.0999999999999766
      iae: 0.0012121093749999717
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.0899999999999768
      iae: 0.0011777832031249725
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0010546874999999983
      recovery_s: 1.499999999999968
      iae: 0.0016654296874999575
      window_s: 19.989999999999576
    4 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010058593749999976
      recovery_s: 1.0999999999999766
      iae: 0.0011928710937499725
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.0699999999999772
      iae: 0.0011544921874999732
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.0010302734374999997
      recovery_s: 1.499999999999968
      iae: 0.0016375488281249579
      window_s: 19.989999999999576
    8 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0009326171874999983
      recovery_s: 1.029999999999978
      iae: 0.0011492187499999734
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0013134765625000024
      recovery_s: 1.029999999999978
      iae: 0.0011438476562499733
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 1.499999999999968
      iae: 0.0015944824218749592
      window_s: 19.989999999999576
  designed:
    2 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010791015625000004
      recovery_s: 0.8299999999999823
      iae: 0.0011319335937499731
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.1499999999999755
      iae: 0.0011386718749999728
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0010791015625000004
      recovery_s: 0.8299999999999823
      iae: 0.0016011230468749582
      window_s: 19.989999999999576
    4 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010302734374999997
      recovery_s: 0.8299999999999823
      iae: 0.0011060058593749733
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.1099999999999763
      iae: 0.0011220214843749735
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.0010302734374999997
      recovery_s: 0.8299999999999823
      iae: 0.0015815917968749588
      window_s: 19.989999999999576
    8 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 0.8299999999999823
      iae: 0.0010577148437499746
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012890625000000003
      recovery_s: 1.0899999999999768
      iae: 0.0010961914062499742
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 0.8199999999999825
      iae: 0.00153149414062496
      window_s: 19.989999999999576
    2 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010791015625000004
      recovery_s: 1.589999999999966
      iae: 0.0012051269531249715
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.1099999999999763
      iae: 0.0012014648437499713
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0010791015625000004
      recovery_s: 1.1199999999999761
      iae: 0.0016776855468749578
      window_s: 19.989999999999576
    4 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010302734374999997
      recovery_s: 1.589999999999966
      iae: 0.0011758789062499722
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.0899999999999768
      iae: 0.0011890624999999723
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.0010302734374999997
      recovery_s: 1.0699999999999772
      iae: 0.0016489746093749584
      window_s: 19.989999999999576
    8 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 1.029999999999978
      iae: 0.0011402832031249732
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012890625000000003
      recovery_s: 1.0699999999999772
      iae: 0.001153662109374973
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 0.799999999999983
      iae: 0.001579638671874959
      window_s: 19.989999999999576
    2 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010546874999999983
      recovery_s: 1.549999999999967
      iae: 0.0012910644531249705
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012646484375000017
      recovery_s: 1.0899999999999768
      iae: 0.0012617187499999701
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0010546874999999983
      recovery_s: 1.5399999999999672
      iae: 0.0017509277343749558
      window_s: 19.989999999999576
    4 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0010058593749999976
      recovery_s: 1.5399999999999672
      iae: 0.0012828613281249705
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0012890625000000003
      recovery_s: 1.0699999999999772
      iae: 0.0012417480468749711
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.0010058593749999976
      recovery_s: 1.5399999999999672
      iae: 0.0017228515624999558
      window_s: 19.989999999999576
    8 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0009326171874999983
      recovery_s: 1.5199999999999676
      iae: 0.0012338378906249713
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0013134765625000024
      recovery_s: 1.779999999999962
      iae: 0.0012443359374999712
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.0009570312500000004
      recovery_s: 1.5099999999999678
      iae: 0.0016873535156249576
      window_s: 19.989999999999576
  pid:
    2 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0007861328124999997
      recovery_s: 0.27999999999999403
      iae: 0.0006849121093749781
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0008984375000000017
      recovery_s: 0.12999999999999723
      iae: 0.0006222167968749876
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0008105468749999983
      recovery_s: 0.24999999999999467
      iae: 0.0010403320312499667
      window_s: 19.989999999999576
    4 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0007617187499999976
      recovery_s: 0.27999999999999403
      iae: 0.0006717773437499783
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0008984375000000017
      recovery_s: 0.11999999999999744
      iae: 0.0006054687499999881
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.0007861328124999997
      recovery_s: 0.24999999999999467
      iae: 0.0010286132812499667
      window_s: 19.989999999999576
    8 kg 4.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0007128906250000004
      recovery_s: 0.24999999999999467
      iae: 0.0006581054687499786
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0009472656250000024
      recovery_s: 0.11999999999999744
      iae: 0.000581396484374988
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.000737304687499999
      recovery_s: 0.24999999999999467
      iae: 0.0010151855468749672
      window_s: 19.989999999999576
    2 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0007617187499999976
      recovery_s: 0.2299999999999951
      iae: 0.0006640136718749783
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0008740234374999996
      recovery_s: 0.12999999999999723
      iae: 0.0006073730468749876
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0007861328124999997
      recovery_s: 0.24999999999999467
      iae: 0.0010194335937499669
      window_s: 19.989999999999576
    4 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.000737304687499999
      recovery_s: 0.20999999999999552
      iae: 0.0006509277343749788
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0008984375000000017
      recovery_s: 0.11999999999999744
      iae: 0.0005918945312499879
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.0007617187499999976
      recovery_s: 0.24999999999999467
      iae: 0.0010123535156249671
      window_s: 19.989999999999576
    8 kg 5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0006884765624999983
      recovery_s: 0.20999999999999552
      iae: 0.000640380859374979
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0009228515625000003
      recovery_s: 0.10999999999999766
      iae: 0.0005739257812499882
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.0007128906250000004
      recovery_s: 0.20999999999999552
      iae: 0.0009975097656249674
      window_s: 19.989999999999576
    2 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.000737304687499999
      recovery_s: 0.20999999999999552
      iae: 0.0006432617187499786
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0008740234374999996
      recovery_s: 0.11999999999999744
      iae: 0.0005947753906249877
      window_s: 9.999999999999787
    - label: load 4 kg
      at_s: 40.0
      peak_deviation: 0.0007617187499999976
      recovery_s: 0.20999999999999552
      iae: 0.0010084960937499672
      window_s: 19.989999999999576
    4 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0007128906250000004
      recovery_s: 0.20999999999999552
      iae: 0.0006379394531249787
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0008984375000000017
      recovery_s: 0.10999999999999766
      iae: 0.0005831542968749879
      window_s: 9.999999999999787
    - label: load 6 kg
      at_s: 40.0
      peak_deviation: 0.000737304687499999
      recovery_s: 0.20999999999999552
      iae: 0.0010020019531249674
      window_s: 19.989999999999576
    8 kg 5.5 bar:
    - label: force 20 N
      at_s: 20.0
      peak_deviation: 0.0006884765624999983
      recovery_s: 0.18999999999999595
      iae: 0.0006253417968749794
      window_s: 9.999999999999787
    - label: force released
      at_s: 30.0
      peak_deviation: 0.0009228515625000003
      recovery_s: 0.10999999999999766
      iae: 0.0005638183593749882
      window_s: 9.999999999999787
    - label: load 10 kg
      at_s: 40.0
      peak_deviation: 0.0006884765624999983
      recovery_s: 0.20999999999999552
      iae: 0.0009859374999999677
      window_s: 19.989999999999576
peaks:
- law: hinf
  model: G1
  ms: 1.3769880786252906
  mt: 1.3416190876488938
- law: hinf
  model: G2
  ms: 1.3796284857521086
  mt: 1.3358842088964105
- law: hinf
  model: G3
  ms: 1.3647881170224125
  mt: 1.3356770850578041
- law: hinf
  model: G4
  ms: 1.3860673210757168
  mt: 1.342114337675068
- law: hinf
  model: G5
  ms: 1.389784887538029
  mt: 1.336960338183627
- law: hinf
  model: G6
  ms: 1.3759005850602641
  mt: 1.3359539157730518
- law: hinf
  model: G7
  ms: 1.3946501534273108
  mt: 1.343510914017516
- law: hinf
  model: G8
  ms: 1.399307802498212
  mt: 1.3387876261230112
- law: hinf
  model: G9
  ms: 1.3865941807211997
  mt: 1.3371434892202487
- law: designed
  model: G1
  ms: 1.3895679424930776
  mt: 1.3283512658877064
- law: designed
  model: G2
  ms: 1.3931571239654754
  mt: 1.323350389955919
- law: designed
  model: G3
  ms: 1.3758877829981842
  mt: 1.32170404733461
- law: designed
  model: G4
  ms: 1.400046684294268
  mt: 1.3297453496657006
- law: designed
  model: G5
  ms: 1.4047578021683542
  mt: 1.3254257288368847
- law: designed
  model: G6
  ms: 1.3888343985316993
  mt: 1.3230346232889627
- law: designed
  model: G7
  ms: 1.409806250631038
  mt: 1.3319693172884675
- law: designed
  model: G8
  ms: 1.415508024693212
  mt: 1.328192593283454
- law: designed
  model: G9
  ms: 1.4010785188502335
  mt: 1.325243450491645
- law: pid
  model: G1
  ms: 1.0
  mt: 1.0001442968567849
- law: pid
  model: G2
  ms: 1.0
  mt: 0.9999999999999992
- law: pid
  model: G3
  ms: 1.0
  mt: 0.9999999999999991
- law: pid
  model: G4
  ms: 1.0
  mt: 1.0004457176226143
- law: pid
  model: G5
  ms: 1.0
  mt: 1.0001014020058705
- law: pid
  model: G6
  ms: 1.0
  mt: 0.9999999999999989
- law: pid
  model: G7
  ms: 1.0
  mt: 1.0009219052854872
- law: pid
  model: G8
  ms: 1.0
  mt: 1.0004512833685142
- law: pid
  model: G9
  ms: 1.0
  mt: 1.0000663986692946
