format: pm_muscle_reproduce/1
profile: full
stages:
  identification:
    wall_s: 78.66
    done: true
    finished: '2026-12-14T21:30:30+00:00'
  fits:
    wall_s: 5.03
    done: true
    finished: '2026-12-14T21:30:35+00:00'
  gaps:
    wall_s: 0.03
    done: true
    finished: '2026-12-14T21:30:35+00:00'
  design:
    wall_s: 4.62
    done: true
    finished: '2026-12-14T21:30:40+00:00'
  experiments:
    wall_s: 286.79
    done: true
    finished: '2026-12-14T21:35:27+00:00'
  sweep:
    wall_s: 59.29
    done: true
    finished: '2026-12-14T21:36:26+00:00'
  report:
    wall_s: 27.25
    done: true
    finished: '2026-12-14T21:36:53+00:00'
