format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 8.75
    done: true
    finished: '2026-12-20T22:17:39+00:00'
  fits:
    wall_s: 3.09
    done: true
    finished: '2026-12-20T22:17:42+00:00'
  gaps:
    wall_s: 0.04
    done: true
    finished: '2026-12-20T22:17:42+00:00'
  design:
    wall_s: 1.53
    done: true
    finished: '2026-12-20T22:17:44+00:00'
  experiments:
    wall_s: 28.85
    done: true
    finished: '2026-12-20T22:18:12+00:00'
  closed_loop_identification:
    wall_s: 7.62
    done: true
    finished: '2026-12-20T22:18:20+00:00'
  sweep:
    wall_s: 29.8
    done: true
    finished: '2026-12-20T22:18:50+00:00'
  twin:
    wall_s: 61.28
    done: true
    finished: '2026-12-20T22:19:51+00:00'
  ideal:
    wall_s: 1.71
    done: true
    finished: '2026-12-20T22:19:53+00:00'
  weights:
    wall_s: 5.47
    done: true
    finished: '2026-12-20T22:19:58+00:00'
  report:
    wall_s: 16.9
    done: true
    finished: '2026-12-20T22:22:22+00:00'
