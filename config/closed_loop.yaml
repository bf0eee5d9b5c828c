# Parameters of launch/closed_loop.launch.py: the simulator and the controller in real time,
# under any namespace (/**/: the launch file's namespace:=rig1 too).
# SI units unless the name says otherwise; every parameter is described in docs/simulator.md
# and docs/controller.md.
/**/pm_muscle_sim:
  ros__parameters:
    load_kg: 4.0
    supply_pressure_bar: 5.0
    publish_rate_hz: 100.0
/**/pm_muscle_controller:
  ros__parameters:
    law: hinf                   # hinf (eq. 14), pid, or a controller file (.yaml)
    rate_hz: 100.0
    trigger: measurement        # run the law on each measurement (no timer latency)
    reference:
      mode: square              # topic | step | square | sine
      offset_m: 0.020
      amplitude_m: 0.005
      period_s: 20.0
      start_s: 0.0
