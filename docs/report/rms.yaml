case1:
  hinf:
    10 mm:
      whole_mm: 2.1205
      settled_mm: 0.0505
    20 mm:
      whole_mm: 5.4101
      settled_mm: 0.0514
    30 mm:
      whole_mm: 9.9411
      settled_mm: 0.1165
  designed:
    10 mm:
      whole_mm: 2.1222
      settled_mm: 0.0507
    20 mm:
      whole_mm: 5.413
      settled_mm: 0.0523
    30 mm:
      whole_mm: 9.9429
      settled_mm: 0.1171
  pid:
    10 mm:
      whole_mm: 2.5108
      settled_mm: 0.3724
    20 mm:
      whole_mm: 5.6188
      settled_mm: 0.6359
    30 mm:
      whole_mm: 10.0184
      settled_mm: 1.125
case2:
  hinf:
    2 kg:
      whole_mm: 3.0291
      settled_mm: 0.0542
    4 kg:
      whole_mm: 3.1603
      settled_mm: 0.0545
    8 kg:
      whole_mm: 3.4178
      settled_mm: 0.0568
  designed:
    2 kg:
      whole_mm: 3.0315
      settled_mm: 0.0544
    4 kg:
      whole_mm: 3.1622
      settled_mm: 0.0544
    8 kg:
      whole_mm: 3.4195
      settled_mm: 0.0573
  pid:
    2 kg:
      whole_mm: 3.2086
      settled_mm: 0.4369
    4 kg:
      whole_mm: 3.3318
      settled_mm: 0.454
    8 kg:
      whole_mm: 3.5721
      settled_mm: 0.4956
case3:
  hinf:
    3.0 bar:
      whole_mm: 2.3956
      settled_mm: 0.1004
    4.5 bar:
      whole_mm: 1.9911
      settled_mm: 0.082
    5.5 bar:
      whole_mm: 1.8132
      settled_mm: 0.0765
  designed:
    3.0 bar:
      whole_mm: 2.3963
      settled_mm: 0.1005
    4.5 bar:
      whole_mm: 1.9919
      settled_mm: 0.0821
    5.5 bar:
      whole_mm: 1.8144
      settled_mm: 0.0767
  pid:
    3.0 bar:
      whole_mm: 2.4155
      settled_mm: 0.211
    4.5 bar:
      whole_mm: 2.0304
      settled_mm: 0.1647
    5.5 bar:
      whole_mm: 1.8664
      settled_mm: 0.1476
