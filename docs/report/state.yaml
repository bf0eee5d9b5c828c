format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 13.97
    done: true
    finished: '2026-12-15T11:28:20+00:00'
  fits:
    wall_s: 5.28
    done: true
    finished: '2026-12-15T11:28:26+00:00'
  gaps:
    wall_s: 0.03
    done: true
    finished: '2026-12-15T11:28:26+00:00'
  design:
    wall_s: 1.91
    done: true
    finished: '2026-12-15T11:28:28+00:00'
  experiments:
    wall_s: 49.11
    done: true
    finished: '2026-12-15T11:29:17+00:00'
  sweep:
    wall_s: 28.55
    done: true
    finished: '2026-12-15T11:29:45+00:00'
  ideal:
    wall_s: 1.87
    done: true
    finished: '2026-12-15T11:29:47+00:00'
  weights:
    wall_s: 7.53
    done: true
    finished: '2026-12-15T11:29:55+00:00'
  report:
    wall_s: 15.76
    done: true
    finished: '2026-12-15T11:30:10+00:00'
