model: realistic
variants:
  slower:
    w1_gain: 24.93
    b_max: 0.42221243263371216
    gamma: 2.370844443769403
    order: 2
    robust: true
    controller_file: controller_w1_slower.yaml
  paper:
    w1_gain: 49.86
    b_max: 0.41079982851682517
    gamma: 2.436709877932682
    order: 2
    robust: true
    controller_file: controller_w1_paper.yaml
  faster:
    w1_gain: 99.72
    b_max: 0.4026345418779232
    gamma: 2.4861254956697136
    order: 2
    robust: true
    controller_file: controller_w1_faster.yaml
rms_mm:
  case1:
    slower:
      10 mm:
      - 2.24605
      - 0.0859224
      20 mm:
      - 5.56107
      - 0.179539
      30 mm:
      - 10.1429
      - 0.279932
    paper:
      10 mm:
      - 2.17925
      - 0.0688531
      20 mm:
      - 5.52002
      - 0.229817
      30 mm:
      - 10.1118
      - 0.281565
    faster:
      10 mm:
      - 2.16195
      - 0.209846
      20 mm:
      - 5.51459
      - 0.5499
      30 mm:
      - 10.0931
      - 0.445941
  case2:
    slower:
      2 kg:
      - 3.19433
      - 0.124612
      4 kg:
      - 3.29764
      - 0.126226
      8 kg:
      - 3.54262
      - 0.148403
    paper:
      2 kg:
      - 3.1118
      - 0.179505
      4 kg:
      - 3.22652
      - 0.198286
      8 kg:
      - 3.4957
      - 0.236516
    faster:
      2 kg:
      - 3.16362
      - 0.36079
      4 kg:
      - 3.25097
      - 0.456054
      8 kg:
      - 3.69965
      - 0.590131
  case3:
    slower:
      3.0 bar:
      - 2.48565
      - 0.23769
      4.5 bar:
      - 2.06008
      - 0.188255
      5.5 bar:
      - 1.87515
      - 0.175596
    paper:
      3.0 bar:
      - 2.46089
      - 0.139305
      4.5 bar:
      - 2.03915
      - 0.126422
      5.5 bar:
      - 1.86013
      - 0.185386
    faster:
      3.0 bar:
      - 2.45225
      - 0.109716
      4.5 bar:
      - 2.05206
      - 0.32711
      5.5 bar:
      - 1.91698
      - 0.535368
