# pm-muscle reproduce: a twin of the simulated rig from the nine PRBS bags in bags/identification
# load with: ros2 run pm_muscle simulator --ros-args --params-file twin_rig.yaml
/**/pm_muscle_sim:
  ros__parameters:
    model: realistic
    valve:
      characteristic_exponent: 2.0
      proportional_band: 60227.5
      fill_conductance: 6.49731e-11
      exhaust_conductance: 4.29042e-10
      critical_pressure_ratio: 0.5982
      dead_volume: 4.839e-05
      volume_per_contraction: 0.00165
      polytropic_index: 1.2
      air_temperature: 293.15
    effects:
      friction_force: 7.11287
      friction_per_pressure: 3.27066e-05
      friction_presliding: 0.000191896
      friction_elements: 4
      friction_sliding_ratio: 0.329658
      valve_dead_band: 6496.02
      valve_hysteresis: 0.115314
      supply_droop: 10239.1
      transport_delay: 0.001
    muscle:
      fc_linear: 0.00243178
      fc_quadratic: -1.29095e-09
      k_constant: 5711.4
      k_slope: 0.0307075
      b_inflate_constant: 1014.65
      b_inflate_slope: 0.00694182
      b_deflate_constant: 602.763
      b_deflate_slope: -0.000806698
