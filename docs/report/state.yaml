format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 79.45
    done: true
    finished: '2026-12-13T07:33:35+00:00'
  fits:
    wall_s: 3.5
    done: true
    finished: '2026-12-13T07:33:39+00:00'
  gaps:
    wall_s: 0.99
    done: true
    finished: '2026-12-13T07:33:40+00:00'
  design:
    wall_s: 2.12
    done: true
    finished: '2026-12-13T07:33:42+00:00'
  experiments:
    wall_s: 370.1
    done: true
    finished: '2026-12-13T07:39:52+00:00'
  sweep:
    wall_s: 24.0
    done: true
    finished: '2026-12-13T07:40:16+00:00'
  report:
    wall_s: 17.68
    done: true
    finished: '2026-12-13T08:06:20+00:00'
