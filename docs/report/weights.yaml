model: realistic
variants:
  slower:
    w1_gain: 24.93
    b_max: 0.4222142884457868
    gamma: 2.3708340228957705
    order: 2
    robust: true
    controller_file: controller_w1_slower.yaml
  paper:
    w1_gain: 49.86
    b_max: 0.4108011607383109
    gamma: 2.436701975722163
    order: 2
    robust: true
    controller_file: controller_w1_paper.yaml
  faster:
    w1_gain: 99.72
    b_max: 0.4026354921101076
    gamma: 2.4861196283368368
    order: 2
    robust: true
    controller_file: controller_w1_faster.yaml
rms_mm:
  case1:
    slower:
      10 mm:
      - 2.24607
      - 0.0860659
      20 mm:
      - 5.5611
      - 0.1798
      30 mm:
      - 10.1429
      - 0.28001
    paper:
      10 mm:
      - 2.17928
      - 0.0689051
      20 mm:
      - 5.52012
      - 0.23389
      30 mm:
      - 10.1118
      - 0.28177
    faster:
      10 mm:
      - 2.16209
      - 0.211619
      20 mm:
      - 5.51468
      - 0.550986
      30 mm:
      - 10.093
      - 0.444548
  case2:
    slower:
      2 kg:
      - 3.19441
      - 0.124647
      4 kg:
      - 3.29875
      - 0.135141
      8 kg:
      - 3.54347
      - 0.148811
    paper:
      2 kg:
      - 3.11048
      - 0.179282
      4 kg:
      - 3.2295
      - 0.194118
      8 kg:
      - 3.49399
      - 0.235265
    faster:
      2 kg:
      - 3.16294
      - 0.361445
      4 kg:
      - 3.25069
      - 0.458267
      8 kg:
      - 3.69974
      - 0.59104
  case3:
    slower:
      3.0 bar:
      - 2.48565
      - 0.23772
      4.5 bar:
      - 2.06003
      - 0.187736
      5.5 bar:
      - 1.87518
      - 0.176133
    paper:
      3.0 bar:
      - 2.46086
      - 0.139024
      4.5 bar:
      - 2.03909
      - 0.126692
      5.5 bar:
      - 1.85887
      - 0.169207
    faster:
      3.0 bar:
      - 2.45221
      - 0.108599
      4.5 bar:
      - 2.0521
      - 0.327157
      5.5 bar:
      - 1.91843
      - 0.540973
