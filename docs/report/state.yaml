format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 74.45
    done: true
    finished: '2026-12-13T08:12:58+00:00'
  fits:
    wall_s: 3.54
    done: true
    finished: '2026-12-13T08:13:02+00:00'
  gaps:
    wall_s: 0.99
    done: true
    finished: '2026-12-13T08:13:03+00:00'
  design:
    wall_s: 2.17
    done: true
    finished: '2026-12-13T08:13:05+00:00'
  experiments:
    wall_s: 302.68
    done: true
    finished: '2026-12-13T08:18:08+00:00'
  sweep:
    wall_s: 27.46
    done: true
    finished: '2026-12-13T08:18:35+00:00'
  report:
    wall_s: 18.46
    done: true
    finished: '2026-12-13T08:18:54+00:00'
