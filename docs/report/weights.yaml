model: realistic
variants:
  slower:
    w1_gain: 24.93
    b_max: 0.4226912618371244
    gamma: 2.368158725707737
    order: 2
    robust: true
    controller_file: controller_w1_slower.yaml
  paper:
    w1_gain: 49.86
    b_max: 0.41114361542795014
    gamma: 2.4346723685787546
    order: 2
    robust: true
    controller_file: controller_w1_paper.yaml
  faster:
    w1_gain: 99.72
    b_max: 0.4028797749608559
    gamma: 2.4846121900690044
    order: 2
    robust: true
    controller_file: controller_w1_faster.yaml
rms_mm:
  case1:
    slower:
      10 mm:
      - 2.25257
      - 0.156289
      20 mm:
      - 5.56769
      - 0.177704
      30 mm:
      - 10.1499
      - 0.241491
    paper:
      10 mm:
      - 2.18046
      - 0.0626545
      20 mm:
      - 5.5232
      - 0.208419
      30 mm:
      - 10.1183
      - 0.244569
    faster:
      10 mm:
      - 2.15923
      - 0.187736
      20 mm:
      - 5.51485
      - 0.478476
      30 mm:
      - 10.0989
      - 0.404506
  case2:
    slower:
      2 kg:
      - 3.2136
      - 0.0988076
      4 kg:
      - 3.33056
      - 0.123166
      8 kg:
      - 3.57541
      - 0.147419
    paper:
      2 kg:
      - 3.12987
      - 0.156996
      4 kg:
      - 3.25429
      - 0.165036
      8 kg:
      - 3.54784
      - 0.206055
    faster:
      2 kg:
      - 3.08353
      - 0.320766
      4 kg:
      - 3.17632
      - 0.378719
      8 kg:
      - 3.50397
      - 0.537786
  case3:
    slower:
      3.0 bar:
      - 2.49211
      - 0.2603
      4.5 bar:
      - 2.06477
      - 0.207687
      5.5 bar:
      - 1.87904
      - 0.194836
    paper:
      3.0 bar:
      - 2.46513
      - 0.152857
      4.5 bar:
      - 2.04173
      - 0.136594
      5.5 bar:
      - 1.85994
      - 0.163806
    faster:
      3.0 bar:
      - 2.45595
      - 0.114711
      4.5 bar:
      - 2.05003
      - 0.299949
      5.5 bar:
      - 1.89326
      - 0.438015
