format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 21.87
    done: true
    finished: '2026-12-15T06:06:40+00:00'
  fits:
    wall_s: 5.05
    done: true
    finished: '2026-12-15T06:06:45+00:00'
  gaps:
    wall_s: 0.03
    done: true
    finished: '2026-12-15T06:06:45+00:00'
  design:
    wall_s: 2.05
    done: true
    finished: '2026-12-15T06:06:47+00:00'
  experiments:
    wall_s: 49.07
    done: true
    finished: '2026-12-15T06:07:36+00:00'
  sweep:
    wall_s: 34.58
    done: true
    finished: '2026-12-15T06:08:11+00:00'
  ideal:
    wall_s: 2.4
    done: true
    finished: '2026-12-15T06:08:13+00:00'
  weights:
    wall_s: 8.21
    done: true
    finished: '2026-12-15T06:08:21+00:00'
  report:
    wall_s: 18.42
    done: true
    finished: '2026-12-15T06:08:40+00:00'
