format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 127.58
    done: true
    finished: '2026-12-15T00:07:32+00:00'
  fits:
    wall_s: 5.3
    done: true
    finished: '2026-12-15T00:07:38+00:00'
  gaps:
    wall_s: 0.02
    done: true
    finished: '2026-12-15T00:07:38+00:00'
  design:
    wall_s: 4.02
    done: true
    finished: '2026-12-15T00:07:42+00:00'
  experiments:
    wall_s: 345.78
    done: true
    finished: '2026-12-15T00:13:27+00:00'
  sweep:
    wall_s: 126.93
    done: true
    finished: '2026-12-15T00:15:34+00:00'
  ideal:
    wall_s: 9.96
    done: true
    finished: '2026-12-15T00:15:44+00:00'
  weights:
    wall_s: 20.06
    done: true
    finished: '2026-12-15T00:16:04+00:00'
  report:
    wall_s: 23.06
    done: true
    finished: '2026-12-15T00:18:22+00:00'
