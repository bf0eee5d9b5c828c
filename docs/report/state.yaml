format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 26.07
    done: true
    finished: '2026-12-17T13:39:35+00:00'
  fits:
    wall_s: 5.69
    done: true
    finished: '2026-12-17T13:39:40+00:00'
  gaps:
    wall_s: 0.07
    done: true
    finished: '2026-12-17T13:39:40+00:00'
  design:
    wall_s: 4.25
    done: true
    finished: '2026-12-17T13:39:45+00:00'
  experiments:
    wall_s: 100.43
    done: true
    finished: '2026-12-17T13:41:25+00:00'
  closed_loop_identification:
    wall_s: 39.71
    done: true
    finished: '2026-12-17T13:42:05+00:00'
  sweep:
    wall_s: 63.49
    done: true
    finished: '2026-12-17T13:43:08+00:00'
  ideal:
    wall_s: 4.26
    done: true
    finished: '2026-12-17T13:43:12+00:00'
  weights:
    wall_s: 15.35
    done: true
    finished: '2026-12-17T13:43:28+00:00'
  report:
    wall_s: 30.34
    done: true
    finished: '2026-12-17T15:10:51+00:00'
