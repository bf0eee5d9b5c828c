format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 7.65
    done: true
    finished: '2026-12-15T13:02:23+00:00'
  fits:
    wall_s: 2.78
    done: true
    finished: '2026-12-15T13:02:25+00:00'
  gaps:
    wall_s: 0.01
    done: true
    finished: '2026-12-15T13:02:25+00:00'
  design:
    wall_s: 0.78
    done: true
    finished: '2026-12-15T13:02:26+00:00'
  experiments:
    wall_s: 24.58
    done: true
    finished: '2026-12-15T13:02:51+00:00'
  sweep:
    wall_s: 26.83
    done: true
    finished: '2026-12-15T13:03:18+00:00'
  ideal:
    wall_s: 1.99
    done: true
    finished: '2026-12-15T13:03:20+00:00'
  weights:
    wall_s: 6.47
    done: true
    finished: '2026-12-15T13:03:26+00:00'
  report:
    wall_s: 15.26
    done: true
    finished: '2026-12-15T13:03:41+00:00'
