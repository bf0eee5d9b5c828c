format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 18.94
    done: true
    finished: '2026-12-15T10:50:58+00:00'
  fits:
    wall_s: 5.23
    done: true
    finished: '2026-12-15T10:51:04+00:00'
  gaps:
    wall_s: 0.03
    done: true
    finished: '2026-12-15T10:51:04+00:00'
  design:
    wall_s: 1.79
    done: true
    finished: '2026-12-15T10:51:05+00:00'
  experiments:
    wall_s: 47.86
    done: true
    finished: '2026-12-15T10:51:53+00:00'
  sweep:
    wall_s: 31.49
    done: true
    finished: '2026-12-15T10:52:25+00:00'
  ideal:
    wall_s: 2.2
    done: true
    finished: '2026-12-15T10:52:27+00:00'
  weights:
    wall_s: 7.97
    done: true
    finished: '2026-12-15T10:52:35+00:00'
  report:
    wall_s: 16.91
    done: true
    finished: '2026-12-15T10:52:52+00:00'
