format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 15.06
    done: true
    finished: '2026-12-15T10:26:11+00:00'
  fits:
    wall_s: 5.78
    done: true
    finished: '2026-12-15T10:26:17+00:00'
  gaps:
    wall_s: 0.03
    done: true
    finished: '2026-12-15T10:26:17+00:00'
  design:
    wall_s: 1.83
    done: true
    finished: '2026-12-15T10:26:19+00:00'
  experiments:
    wall_s: 53.75
    done: true
    finished: '2026-12-15T10:27:12+00:00'
  sweep:
    wall_s: 34.46
    done: true
    finished: '2026-12-15T10:27:47+00:00'
  ideal:
    wall_s: 2.42
    done: true
    finished: '2026-12-15T10:27:49+00:00'
  weights:
    wall_s: 7.73
    done: true
    finished: '2026-12-15T10:27:57+00:00'
  report:
    wall_s: 17.38
    done: true
    finished: '2026-12-15T10:28:14+00:00'
