case1:
  hinf:
    10 mm:
      whole_mm: 2.18
      settled_mm: 0.1248
    20 mm:
      whole_mm: 5.5216
      settled_mm: 0.1863
    30 mm:
      whole_mm: 10.1175
      settled_mm: 0.2363
  designed:
    10 mm:
      whole_mm: 2.1806
      settled_mm: 0.0624
    20 mm:
      whole_mm: 5.5235
      settled_mm: 0.2083
    30 mm:
      whole_mm: 10.1189
      settled_mm: 0.2431
  pid:
    10 mm:
      whole_mm: 2.577
      settled_mm: 0.3743
    20 mm:
      whole_mm: 5.717
      settled_mm: 0.6384
    30 mm:
      whole_mm: 10.186
      settled_mm: 1.1616
case2:
  hinf:
    2 kg:
      whole_mm: 3.1176
      settled_mm: 0.1546
    4 kg:
      whole_mm: 3.233
      settled_mm: 0.1695
    8 kg:
      whole_mm: 3.4857
      settled_mm: 0.2013
  designed:
    2 kg:
      whole_mm: 3.1306
      settled_mm: 0.1575
    4 kg:
      whole_mm: 3.2539
      settled_mm: 0.1651
    8 kg:
      whole_mm: 3.5426
      settled_mm: 0.2117
  pid:
    2 kg:
      whole_mm: 3.325
      settled_mm: 0.4474
    4 kg:
      whole_mm: 3.4433
      settled_mm: 0.4651
    8 kg:
      whole_mm: 3.6609
      settled_mm: 0.5085
case3:
  hinf:
    3.0 bar:
      whole_mm: 2.4649
      settled_mm: 0.1526
    4.5 bar:
      whole_mm: 2.0413
      settled_mm: 0.1349
    5.5 bar:
      whole_mm: 1.8584
      settled_mm: 0.1516
  designed:
    3.0 bar:
      whole_mm: 2.4652
      settled_mm: 0.1529
    4.5 bar:
      whole_mm: 2.0419
      settled_mm: 0.1368
    5.5 bar:
      whole_mm: 1.8604
      settled_mm: 0.1691
  pid:
    3.0 bar:
      whole_mm: 2.4829
      settled_mm: 0.2645
    4.5 bar:
      whole_mm: 2.0758
      settled_mm: 0.2017
    5.5 bar:
      whole_mm: 1.9036
      settled_mm: 0.1775
