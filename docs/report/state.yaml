format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 13.22
    done: true
    finished: '2026-12-15T09:31:02+00:00'
  fits:
    wall_s: 4.91
    done: true
    finished: '2026-12-15T09:31:07+00:00'
  gaps:
    wall_s: 0.02
    done: true
    finished: '2026-12-15T09:31:07+00:00'
  design:
    wall_s: 1.39
    done: true
    finished: '2026-12-15T09:31:09+00:00'
  experiments:
    wall_s: 45.4
    done: true
    finished: '2026-12-15T09:31:54+00:00'
  sweep:
    wall_s: 33.38
    done: true
    finished: '2026-12-15T09:32:28+00:00'
  ideal:
    wall_s: 2.27
    done: true
    finished: '2026-12-15T09:32:30+00:00'
  weights:
    wall_s: 7.25
    done: true
    finished: '2026-12-15T09:32:37+00:00'
  report:
    wall_s: 12.01
    done: true
    finished: '2026-12-15T09:32:49+00:00'
