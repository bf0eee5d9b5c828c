model: realistic
variants:
  slower:
    w1_gain: 24.93
    b_max: 0.42268980925596344
    gamma: 2.3681668639279536
    order: 2
    robust: true
    controller_file: controller_w1_slower.yaml
  paper:
    w1_gain: 49.86
    b_max: 0.41114257235266244
    gamma: 2.4346785453815283
    order: 2
    robust: true
    controller_file: controller_w1_paper.yaml
  faster:
    w1_gain: 99.72
    b_max: 0.40287903084264487
    gamma: 2.484616779151673
    order: 2
    robust: true
    controller_file: controller_w1_faster.yaml
rms_mm:
  case1:
    slower:
      10 mm:
      - 2.2527
      - 0.15592
      20 mm:
      - 5.56796
      - 0.178042
      30 mm:
      - 10.1502
      - 0.240249
    paper:
      10 mm:
      - 2.18061
      - 0.0624079
      20 mm:
      - 5.52353
      - 0.208266
      30 mm:
      - 10.1189
      - 0.243105
    faster:
      10 mm:
      - 2.1605
      - 0.205461
      20 mm:
      - 5.51537
      - 0.484838
      30 mm:
      - 10.0996
      - 0.405763
  case2:
    slower:
      2 kg:
      - 3.22291
      - 0.0934738
      4 kg:
      - 3.33271
      - 0.13079
      8 kg:
      - 3.57464
      - 0.152273
    paper:
      2 kg:
      - 3.13062
      - 0.157544
      4 kg:
      - 3.25385
      - 0.165146
      8 kg:
      - 3.54264
      - 0.211702
    faster:
      2 kg:
      - 3.08207
      - 0.320452
      4 kg:
      - 3.17677
      - 0.379458
      8 kg:
      - 3.49069
      - 0.537939
  case3:
    slower:
      3.0 bar:
      - 2.49217
      - 0.260147
      4.5 bar:
      - 2.06492
      - 0.207893
      5.5 bar:
      - 1.87913
      - 0.194608
    paper:
      3.0 bar:
      - 2.46524
      - 0.152902
      4.5 bar:
      - 2.04185
      - 0.136775
      5.5 bar:
      - 1.86043
      - 0.169137
    faster:
      3.0 bar:
      - 2.45607
      - 0.114578
      4.5 bar:
      - 2.05032
      - 0.301053
      5.5 bar:
      - 1.89278
      - 0.435271
