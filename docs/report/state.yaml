format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 18.52
    done: true
    finished: '2026-12-17T11:14:06+00:00'
  fits:
    wall_s: 3.27
    done: true
    finished: '2026-12-17T11:14:09+00:00'
  gaps:
    wall_s: 0.06
    done: true
    finished: '2026-12-17T11:14:09+00:00'
  design:
    wall_s: 2.11
    done: true
    finished: '2026-12-17T11:14:11+00:00'
  experiments:
    wall_s: 72.19
    done: true
    finished: '2026-12-17T11:15:23+00:00'
  sweep:
    wall_s: 40.26
    done: true
    finished: '2026-12-17T11:16:04+00:00'
  ideal:
    wall_s: 2.94
    done: true
    finished: '2026-12-17T11:16:07+00:00'
  weights:
    wall_s: 8.54
    done: true
    finished: '2026-12-17T11:16:15+00:00'
  report:
    wall_s: 27.49
    done: true
    finished: '2026-12-17T11:16:43+00:00'
