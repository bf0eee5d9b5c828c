case1:
  hinf:
    10 mm:
      whole_mm: 2.1767
      settled_mm: 0.094
    20 mm:
      whole_mm: 5.5177
      settled_mm: 0.2009
    30 mm:
      whole_mm: 10.1101
      settled_mm: 0.2493
  designed:
    10 mm:
      whole_mm: 2.1792
      settled_mm: 0.0689
    20 mm:
      whole_mm: 5.52
      settled_mm: 0.2298
    30 mm:
      whole_mm: 10.1118
      settled_mm: 0.2816
  pid:
    10 mm:
      whole_mm: 2.5686
      settled_mm: 0.3707
    20 mm:
      whole_mm: 5.7117
      settled_mm: 0.6376
    30 mm:
      whole_mm: 10.1792
      settled_mm: 1.1604
case2:
  hinf:
    2 kg:
      whole_mm: 3.1467
      settled_mm: 0.1527
    4 kg:
      whole_mm: 3.264
      settled_mm: 0.1761
    8 kg:
      whole_mm: 3.5267
      settled_mm: 0.2133
  designed:
    2 kg:
      whole_mm: 3.1118
      settled_mm: 0.1795
    4 kg:
      whole_mm: 3.2265
      settled_mm: 0.1983
    8 kg:
      whole_mm: 3.4957
      settled_mm: 0.2365
  pid:
    2 kg:
      whole_mm: 3.3095
      settled_mm: 0.4468
    4 kg:
      whole_mm: 3.4335
      settled_mm: 0.463
    8 kg:
      whole_mm: 3.6721
      settled_mm: 0.5122
case3:
  hinf:
    3.0 bar:
      whole_mm: 2.4607
      settled_mm: 0.139
    4.5 bar:
      whole_mm: 2.0384
      settled_mm: 0.1228
    5.5 bar:
      whole_mm: 1.8566
      settled_mm: 0.1539
  designed:
    3.0 bar:
      whole_mm: 2.4609
      settled_mm: 0.1393
    4.5 bar:
      whole_mm: 2.0391
      settled_mm: 0.1264
    5.5 bar:
      whole_mm: 1.8601
      settled_mm: 0.1854
  pid:
    3.0 bar:
      whole_mm: 2.4779
      settled_mm: 0.2475
    4.5 bar:
      whole_mm: 2.0727
      settled_mm: 0.1896
    5.5 bar:
      whole_mm: 1.9014
      settled_mm: 0.1675
