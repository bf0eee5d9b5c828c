case1:
  hinf:
    10 mm:
      whole_mm: 2.1798
      settled_mm: 0.1242
    20 mm:
      whole_mm: 5.5214
      settled_mm: 0.1878
    30 mm:
      whole_mm: 10.1169
      settled_mm: 0.2351
  designed:
    10 mm:
      whole_mm: 2.1805
      settled_mm: 0.0627
    20 mm:
      whole_mm: 5.5232
      settled_mm: 0.2084
    30 mm:
      whole_mm: 10.1183
      settled_mm: 0.2446
  pid:
    10 mm:
      whole_mm: 2.5767
      settled_mm: 0.3744
    20 mm:
      whole_mm: 5.7168
      settled_mm: 0.6383
    30 mm:
      whole_mm: 10.1857
      settled_mm: 1.1616
case2:
  hinf:
    2 kg:
      whole_mm: 3.1184
      settled_mm: 0.1544
    4 kg:
      whole_mm: 3.2275
      settled_mm: 0.1822
    8 kg:
      whole_mm: 3.496
      settled_mm: 0.1848
  designed:
    2 kg:
      whole_mm: 3.1299
      settled_mm: 0.157
    4 kg:
      whole_mm: 3.2543
      settled_mm: 0.165
    8 kg:
      whole_mm: 3.5478
      settled_mm: 0.2061
  pid:
    2 kg:
      whole_mm: 3.3333
      settled_mm: 0.4494
    4 kg:
      whole_mm: 3.4423
      settled_mm: 0.4646
    8 kg:
      whole_mm: 3.6562
      settled_mm: 0.5073
case3:
  hinf:
    3.0 bar:
      whole_mm: 2.4648
      settled_mm: 0.1526
    4.5 bar:
      whole_mm: 2.0412
      settled_mm: 0.1354
    5.5 bar:
      whole_mm: 1.8585
      settled_mm: 0.154
  designed:
    3.0 bar:
      whole_mm: 2.4651
      settled_mm: 0.1529
    4.5 bar:
      whole_mm: 2.0417
      settled_mm: 0.1366
    5.5 bar:
      whole_mm: 1.8599
      settled_mm: 0.1638
  pid:
    3.0 bar:
      whole_mm: 2.4828
      settled_mm: 0.2645
    4.5 bar:
      whole_mm: 2.0757
      settled_mm: 0.2016
    5.5 bar:
      whole_mm: 1.9035
      settled_mm: 0.1776
