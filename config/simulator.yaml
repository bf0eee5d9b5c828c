# Parameters of the pm_muscle simulator node (ros2 run pm_muscle simulator --ros-args
# --params-file simulator.yaml), under any namespace.  SI units unless the name says otherwise;
# see docs/simulator.md.
/**/pm_muscle_sim:
  ros__parameters:
    model: realistic                # realistic: with the effects below; ideal: without them
    load_kg: 4.0                    # mass on the muscle [kg], 0.1-50; settable at run time
    supply_pressure_bar: 5.0        # supply gauge pressure [bar], 1-7; settable at run time
    noise_stddev_m: 5.0e-5          # potentiometer noise [m]
    adc_bits: 12                    # potentiometer ADC resolution [bit], 0 = none
    adc_range_m: 0.1                # ADC full scale [m]
    seed: 0                         # noise seed (read-only)
    publish_rate_hz: 100.0          # control period: measurement and /clock rate (read-only)
    internal_rate_hz: 1000.0        # integration rate (read-only), >= 1000
    publish_clock: false            # be the /clock source (read-only)
    lockstep: false                 # one period per valve_voltage command (read-only)
    lockstep_timeout_s: 1.0         # wall time to wait for a command in lockstep [s]
    lockstep_max_speed: 0.0         # in lockstep, at most this many times real time (0: no cap)
    lockstep_subscribers: 0         # muscle_state subscriptions to wait for before the first
                                    # measurement in lockstep (read-only)
    frame_id: pm_muscle
    max_external_force_n: 500.0     # largest external_force applied [N]; a larger is clamped
    valve:                          # valve and volume model, shared by all conditions
      characteristic_exponent: 2.0  # setpoint p_set = p_supply*(u/10)^k [-]
      proportional_band: 6.022e+4     # pressure error that opens an orifice fully [Pa]
      fill_conductance: 6.497e-11     # ISO 6358 sonic conductance, fill [m^3/(s*Pa)]
      exhaust_conductance: 4.288e-10   # ISO 6358 sonic conductance, exhaust [m^3/(s*Pa)]
      critical_pressure_ratio: 0.5982  # ISO 6358 b [-]
      dead_volume: 4.839e-5           # volume at zero contraction [m^3]
      volume_per_contraction: 1.650e-3  # dV/dy [m^3/m]
      polytropic_index: 1.2         # [-]
      air_temperature: 293.15       # [K]
    effects:                        # the rig's imperfections (model: realistic); 0 = off
      friction_force: 7.6           # braid friction breakaway at 0 bar gauge [N]
      friction_per_pressure: 3.2e-5  # its growth with gauge pressure [N/Pa]
      friction_presliding: 2.0e-4   # deflection at which the stiffest element slips [m]
      friction_elements: 4          # Maxwell-slip elements [-]
      friction_sliding_ratio: 0.315  # sliding over breakaway force (Stribeck drop) [-]
      valve_dead_band: 6500.0       # pressure error within which both orifices stay shut [Pa]
      valve_hysteresis: 0.06        # play between command and setpoint [V]
      supply_droop: 10000.0         # inlet pressure drop at full fill flow [Pa]
      transport_delay: 0.001        # command to valve, from the period's start [s]
    muscle:                         # eqs. (2)-(4) in SI, p gauge [Pa]; the paper's muscle
      fc_linear: 2.43e-3            # Fc = fc_linear*p + fc_quadratic*p^2 [N/Pa]
      fc_quadratic: -1.29e-9        # [N/Pa^2]
      k_constant: 5710.0            # K = k_constant + k_slope*p [N/m]
      k_slope: 0.0307               # [N/(m*Pa)]
      b_inflate_constant: 1010.0    # B while inflating = constant + slope*p [N*s/m]
      b_inflate_slope: 6.91e-3      # [N*s/(m*Pa)]
      b_deflate_constant: 600.0     # B while deflating [N*s/m]
      b_deflate_slope: -8.03e-4     # [N*s/(m*Pa)]
