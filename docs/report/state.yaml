format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 9.3
    done: true
    finished: '2026-12-20T16:58:19+00:00'
  fits:
    wall_s: 2.29
    done: true
    finished: '2026-12-20T16:58:21+00:00'
  gaps:
    wall_s: 0.02
    done: true
    finished: '2026-12-20T16:58:21+00:00'
  design:
    wall_s: 1.64
    done: true
    finished: '2026-12-20T16:58:23+00:00'
  experiments:
    wall_s: 25.48
    done: true
    finished: '2026-12-20T16:58:48+00:00'
  closed_loop_identification:
    wall_s: 9.96
    done: true
    finished: '2026-12-20T16:58:58+00:00'
  sweep:
    wall_s: 18.02
    done: true
    finished: '2026-12-20T16:59:16+00:00'
  ideal:
    wall_s: 1.11
    done: true
    finished: '2026-12-20T16:59:18+00:00'
  weights:
    wall_s: 4.72
    done: true
    finished: '2026-12-20T16:59:22+00:00'
  report:
    wall_s: 21.1
    done: true
    finished: '2026-12-20T17:02:15+00:00'
