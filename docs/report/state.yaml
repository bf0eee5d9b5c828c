format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 12.36
    done: true
    finished: '2026-12-15T07:38:53+00:00'
  fits:
    wall_s: 4.65
    done: true
    finished: '2026-12-15T07:38:57+00:00'
  gaps:
    wall_s: 0.03
    done: true
    finished: '2026-12-15T07:38:57+00:00'
  design:
    wall_s: 1.51
    done: true
    finished: '2026-12-15T07:38:59+00:00'
  experiments:
    wall_s: 45.42
    done: true
    finished: '2026-12-15T07:39:44+00:00'
  sweep:
    wall_s: 34.41
    done: true
    finished: '2026-12-15T07:40:19+00:00'
  ideal:
    wall_s: 3.44
    done: true
    finished: '2026-12-15T07:40:22+00:00'
  weights:
    wall_s: 8.8
    done: true
    finished: '2026-12-15T07:40:31+00:00'
  report:
    wall_s: 18.85
    done: true
    finished: '2026-12-15T07:40:50+00:00'
