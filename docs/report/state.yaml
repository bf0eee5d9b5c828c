format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 20.89
    done: true
    finished: '2026-12-15T02:53:02+00:00'
  fits:
    wall_s: 5.1
    done: true
    finished: '2026-12-15T02:53:08+00:00'
  gaps:
    wall_s: 0.03
    done: true
    finished: '2026-12-15T02:53:08+00:00'
  design:
    wall_s: 1.86
    done: true
    finished: '2026-12-15T02:53:09+00:00'
  experiments:
    wall_s: 50.03
    done: true
    finished: '2026-12-15T02:53:59+00:00'
  sweep:
    wall_s: 49.36
    done: true
    finished: '2026-12-15T02:54:49+00:00'
  ideal:
    wall_s: 3.22
    done: true
    finished: '2026-12-15T02:54:52+00:00'
  weights:
    wall_s: 11.04
    done: true
    finished: '2026-12-15T02:55:03+00:00'
  report:
    wall_s: 18.16
    done: true
    finished: '2026-12-15T02:55:21+00:00'
