format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 7.33
    done: true
    finished: '2026-12-21T10:48:28+00:00'
  fits:
    wall_s: 1.53
    done: true
    finished: '2026-12-21T10:48:30+00:00'
  gaps:
    wall_s: 0.02
    done: true
    finished: '2026-12-21T10:48:30+00:00'
  design:
    wall_s: 1.59
    done: true
    finished: '2026-12-21T10:48:31+00:00'
  experiments:
    wall_s: 20.89
    done: true
    finished: '2026-12-21T10:48:52+00:00'
  disturbances:
    wall_s: 18.87
    done: true
    finished: '2026-12-21T10:49:11+00:00'
  closed_loop_identification:
    wall_s: 7.58
    done: true
    finished: '2026-12-21T10:49:19+00:00'
  sweep:
    wall_s: 24.65
    done: true
    finished: '2026-12-21T10:49:43+00:00'
  twin:
    wall_s: 70.92
    done: true
    finished: '2026-12-21T10:50:54+00:00'
  ideal:
    wall_s: 1.9
    done: true
    finished: '2026-12-21T10:50:56+00:00'
  weights:
    wall_s: 5.06
    done: true
    finished: '2026-12-21T10:51:01+00:00'
  report:
    wall_s: 20.53
    done: true
    finished: '2026-12-21T10:51:22+00:00'
