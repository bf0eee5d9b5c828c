format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 9.94
    done: true
    finished: '2026-12-21T00:35:27+00:00'
  fits:
    wall_s: 3.29
    done: true
    finished: '2026-12-21T00:35:31+00:00'
  gaps:
    wall_s: 0.04
    done: true
    finished: '2026-12-21T00:35:31+00:00'
  design:
    wall_s: 1.73
    done: true
    finished: '2026-12-21T00:35:32+00:00'
  experiments:
    wall_s: 26.44
    done: true
    finished: '2026-12-21T00:35:59+00:00'
  disturbances:
    wall_s: 22.67
    done: true
    finished: '2026-12-21T00:36:22+00:00'
  closed_loop_identification:
    wall_s: 9.34
    done: true
    finished: '2026-12-21T00:36:31+00:00'
  sweep:
    wall_s: 26.34
    done: true
    finished: '2026-12-21T00:36:57+00:00'
  twin:
    wall_s: 94.16
    done: true
    finished: '2026-12-21T00:38:31+00:00'
  ideal:
    wall_s: 1.65
    done: true
    finished: '2026-12-21T00:38:33+00:00'
  weights:
    wall_s: 4.43
    done: true
    finished: '2026-12-21T00:38:37+00:00'
  report:
    wall_s: 24.23
    done: true
    finished: '2026-12-21T00:41:42+00:00'
