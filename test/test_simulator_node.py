"""The simulator node over real topics, in its own process, as a user runs it."""

import json
import math
import pathlib
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import pytest
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64

from pm_muscle_ident.ros.valve_driver import ValveDriver
from pm_muscle_ident.session import processes
from pm_muscle_sim.interface.stamps import stamp_ns
from pm_muscle_sim.model import effects, muscle, plant, units, valve

LOCKSTEP = {'publish_clock': True, 'lockstep': True}
IDEAL = {'model': 'ideal'}
"""The statics of the paper's model and our valve are exact only without the rig's effects."""


def static_contraction(load_kg, supply_bar, voltage):
    params = plant.PlantParameters(load_kg=load_kg, supply_pressure=units.bar_to_pa(supply_bar),
                                   effects=effects.IDEAL)
    return plant.static_contraction(voltage, params)


class Listener(Node):
    """Keeps the last measurement, pressure and diagnostics of the simulator."""

    def __init__(self, **kwargs):
        super().__init__('test_listener', **kwargs)
        self.states, self.pressures, self.diagnostics = [], [], []
        self.receipts = []     # (stamp, reception time on this node's clock) [ns]
        self.create_subscription(JointState, 'muscle_state', self._on_state, 100)
        self.create_subscription(FluidPressure, 'muscle_pressure', self.pressures.append, 100)
        self.create_subscription(DiagnosticArray, '/diagnostics', self.diagnostics.append, 10)

    def _on_state(self, msg):
        self.states.append(msg)
        self.receipts.append((stamp_ns(msg), self.get_clock().now().nanoseconds))

    def diagnostic(self, key):
        values = {kv.key: kv.value for kv in self.diagnostics[-1].status[0].values}
        return values[key]


def stamp(msg):
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def constant_driver(ros, voltage):
    return ros.node(ValveDriver, lambda t, y: voltage)


def test_valve_step_reaches_the_static_equilibrium(ros):
    driver = ros.node(ValveDriver, lambda t, y: 5.0 if t >= 1.0 else 0.0)
    listener = ros.node(Listener)
    ros.start('simulator', dict(LOCKSTEP, **IDEAL, load_kg=4.0, supply_pressure_bar=5.0))
    ros.spin_until(lambda: (driver.last_time or 0) >= 40.0, message='40 s of simulated time')
    t, y, u = zip(*driver.samples)
    before = [yi for ti, yi in zip(t, y) if ti < 1.0]
    assert max(before) < units.mm_to_m(0.2)             # deflated until the step
    final = sum(y[-100:]) / 100
    assert final == pytest.approx(static_contraction(4.0, 5.0, 5.0), abs=units.mm_to_m(0.05))
    joint = listener.states[-1]
    assert list(joint.name) == ['pm_muscle']
    assert len(joint.position) == len(joint.velocity) == len(joint.effort) == 1
    assert abs(joint.velocity[0]) < 1e-4
    pressure = listener.pressures[-1]
    setpoint = plant.equilibrium_pressure(5.0, plant.PlantParameters())
    assert pressure.fluid_pressure == pytest.approx(units.gauge_to_absolute(setpoint), rel=1e-4)
    assert joint.effort[0] == pytest.approx(muscle.contractile_force(setpoint), rel=1e-3)
    # Lockstep: one measurement per 10 ms of simulated time, stamped on the simulated clock.
    steps = [round((b - a) * 1e3, 6) for a, b in zip(t, t[1:])]
    assert set(steps) == {10.0}


def test_measurements_reach_best_effort_and_reliable_subscribers(ros):
    received = {'best_effort': [], 'reliable': []}
    node = ros.node(Node, 'qos_probe')
    node.create_subscription(JointState, 'muscle_state', received['best_effort'].append,
                             qos_profile_sensor_data)
    node.create_subscription(JointState, 'muscle_state', received['reliable'].append, 10)
    ros.start('simulator')
    ros.spin_until(lambda: min(len(v) for v in received.values()) >= 20,
                   message='measurements on both subscriptions')


def test_real_time_mode_publishes_every_period_and_diagnostics(ros):
    listener = ros.node(Listener)
    ros.start('simulator', {'publish_rate_hz': 50.0})
    ros.spin_until(lambda: len(listener.diagnostics) >= 2 and len(listener.states) > 100,
                   message='measurements and two diagnostics')
    stamps = [stamp(m) for m in listener.states]
    assert all(round((b - a) * 1e3, 3) == 20.0 for a, b in zip(stamps, stamps[1:]))
    status = listener.diagnostics[-1].status[0]
    assert status.name == 'pm_muscle_sim: plant'
    assert listener.diagnostic('mode') == 'real time'
    # Real time never runs ahead of the wall clock: every measurement is stamped no later
    # than it is received (a loaded machine may make the plant lag, never lead).
    assert all(stamped <= received + 1_000_000 for stamped, received in listener.receipts)
    assert float(listener.diagnostic('real_time_factor')) > 0.0


def test_sim_time_follower_sees_the_published_clock(ros):
    clocks = []
    follower = ros.node(Node, 'follower', parameter_overrides=[
        Parameter('use_sim_time', value=True)])
    follower.create_subscription(Clock, '/clock', clocks.append, 10)
    driver = constant_driver(ros, 3.0)
    ros.start('simulator', LOCKSTEP)
    ros.spin_until(lambda: (driver.last_time or 0) >= 2.0, message='2 s of simulated time')
    now = follower.get_clock().now().nanoseconds * 1e-9
    assert 1.9 < now <= driver.last_time + 1e-9
    # The follower's time is one of the published clock values (its own subscription may be a
    # message ahead of or behind this one).
    published = {round(c.clock.sec + c.clock.nanosec * 1e-9, 6) for c in clocks}
    ros.spin_for(0.2)
    published |= {round(c.clock.sec + c.clock.nanosec * 1e-9, 6) for c in clocks}
    assert round(now, 6) in published


def test_run_time_parameter_changes_move_the_equilibrium(ros):
    driver = constant_driver(ros, 6.0)
    ros.start('simulator', dict(LOCKSTEP, **IDEAL, load_kg=2.0, supply_pressure_bar=5.0))

    def settled_after(seconds):
        target = driver.last_time + seconds
        ros.spin_until(lambda: driver.last_time >= target, message=f'{seconds} s more')
        return sum(s[1] for s in driver.samples[-100:]) / 100

    ros.spin_until(lambda: driver.last_time is not None, message='first measurement')
    light = settled_after(40.0)
    assert light == pytest.approx(static_contraction(2.0, 5.0, 6.0), abs=units.mm_to_m(0.05))
    results = ros.set_parameters('pm_muscle_sim', [Parameter('load_kg', value=8.0)])
    assert results[0].successful, results[0].reason
    heavy = settled_after(40.0)
    assert heavy == pytest.approx(static_contraction(8.0, 5.0, 6.0), abs=units.mm_to_m(0.05))
    results = ros.set_parameters('pm_muscle_sim', [Parameter('supply_pressure_bar', value=3.0)])
    assert results[0].successful, results[0].reason
    low = settled_after(40.0)
    assert low == pytest.approx(static_contraction(8.0, 3.0, 6.0), abs=units.mm_to_m(0.05))
    assert heavy < light and low != heavy


@pytest.mark.parametrize('name, value', [
    ('load_kg', -1.0), ('load_kg', math.nan), ('load_kg', math.inf), ('load_kg', 'heavy'),
    ('load_kg', 100.0), ('supply_pressure_bar', 9.0), ('supply_pressure_bar', True),
    ('noise_stddev_m', -0.001), ('adc_bits', 64), ('valve.fill_conductance', 0.0),
    ('publish_rate_hz', 50.0), ('lockstep', True), ('model', 'perfect'), ('model', 1),
    ('effects.friction_sliding_ratio', 0.0), ('effects.transport_delay', 0.5),
    ('effects.friction_elements', 0), ('effects.valve_dead_band', -1.0),
    ('lockstep_max_speed', 0.5)])
def test_bad_parameters_are_rejected_and_change_nothing(ros, name, value):
    ros.node(Node, 'param_probe')
    ros.start('simulator')
    before = ros.get_parameters('pm_muscle_sim', [name])
    results = ros.set_parameters('pm_muscle_sim', [Parameter(name, value=value)])
    assert not results[0].successful
    assert results[0].reason
    assert ros.get_parameters('pm_muscle_sim', [name]) == before


def test_integers_for_doubles_and_a_valve_too_fast_for_the_plant(ros):
    # An integer is the double it means; a combination of accepted values the plant cannot
    # integrate is refused, saying why, and changes nothing; a fast one is integrated finer.
    listener = ros.node(Listener)
    ros.start('simulator')
    results = ros.set_parameters('pm_muscle_sim', [Parameter('load_kg', value=8),
                                                   Parameter('supply_pressure_bar', value=6)])
    assert all(result.successful for result in results)
    assert ros.get_parameters('pm_muscle_sim', ['load_kg', 'supply_pressure_bar']) == [8.0, 6.0]
    corner = [Parameter('valve.fill_conductance', value=1e-7),
              Parameter('valve.exhaust_conductance', value=1e-7),
              Parameter('valve.dead_volume', value=1e-6),
              Parameter('valve.proportional_band', value=1000)]
    refused = ros.set_parameters_atomically('pm_muscle_sim', corner)
    assert not refused.successful and 'too fast to integrate' in refused.reason
    assert ros.get_parameters('pm_muscle_sim', ['valve.dead_volume']) == [
        valve.ValveParameters().dead_volume]
    fast = ros.set_parameters('pm_muscle_sim', [Parameter('valve.exhaust_conductance',
                                                          value=1e-7)])
    assert fast[0].successful
    ros.spin_until(lambda: listener.diagnostics and float(
        listener.diagnostic('integration_rate_hz')) > 10_000.0, message='the finer steps')


def test_the_realistic_model_is_the_default_and_switches_to_ideal_at_run_time(ros):
    # The same constant command, approached from above: the realistic rig's friction and
    # valve hysteresis hold the muscle above the ideal model's equilibrium.
    driver = ros.node(ValveDriver, lambda t, y: 8.0 if t < 10.0 else 5.0)
    listener = ros.node(Listener)
    ros.start('simulator', dict(LOCKSTEP, load_kg=4.0, supply_pressure_bar=5.0))
    ros.spin_until(lambda: (driver.last_time or 0) >= 40.0, message='40 s of simulated time')
    realistic = sum(y for _, y, _ in driver.samples[-100:]) / 100
    n = len(listener.diagnostics)
    ros.spin_until(lambda: len(listener.diagnostics) > n, message='diagnostics')
    assert listener.diagnostic('model') == 'realistic'
    assert listener.diagnostic('core') == 'compiled'
    ideal = static_contraction(4.0, 5.0, 5.0)
    assert realistic > ideal + units.mm_to_m(0.3)
    results = ros.set_parameters('pm_muscle_sim', [Parameter('model', value='ideal')])
    assert results[0].successful, results[0].reason
    target = driver.last_time + 30.0
    ros.spin_until(lambda: driver.last_time >= target, message='30 s more')
    settled = sum(y for _, y, _ in driver.samples[-100:]) / 100
    assert settled == pytest.approx(ideal, abs=units.mm_to_m(0.05))
    n = len(listener.diagnostics)
    ros.spin_until(lambda: len(listener.diagnostics) > n, message='diagnostics')
    assert listener.diagnostic('model') == 'ideal'


def test_bad_voltages_are_ignored_or_clamped_and_counted(ros):
    commands = iter([10.0] * 1500 + [math.nan, math.inf, -math.inf] * 100 + [25.0] * 500
                    + [-4.0] * 2000)
    driver = ros.node(ValveDriver, lambda t, y: next(commands, 0.0))
    listener = ros.node(Listener)
    ros.start('simulator', dict(LOCKSTEP, **IDEAL))
    ros.spin_until(lambda: len(driver.samples) >= 2300, message='bad commands answered')
    expected = static_contraction(4.0, 5.0, 10.0)
    # 300 non-finite commands held the last valid 10 V, and 25 V acted as 10 V.
    held = [y for _, y, _ in driver.samples[1500:2300]]
    assert max(abs(y - expected) for y in held) < units.mm_to_m(0.25)
    ros.spin_until(lambda: len(driver.samples) >= 4000, message='negative commands answered')
    # −4 V acted as 0 V: vented, back on the end stop (the reading is noise only).
    assert driver.samples[-1][1] < units.mm_to_m(0.3)
    assert all(math.isfinite(m.position[0]) and math.isfinite(m.velocity[0])
               for m in listener.states)
    n = len(listener.diagnostics)
    ros.spin_until(lambda: len(listener.diagnostics) > n, message='fresh diagnostics')
    assert int(listener.diagnostic('invalid_commands')) == 300
    assert int(listener.diagnostic('clamped_commands')) >= 2000
    assert listener.diagnostics[-1].status[0].level == b'\x01'   # WARN


def test_lockstep_with_a_controller_process_is_deterministic(ros, tmp_path):
    runs = []
    for run in range(2):
        out = tmp_path / f'run{run}.json'
        controller = subprocess.Popen(
            [sys.executable, str(pathlib.Path(__file__).with_name('lockstep_p_controller.py')),
             str(out), '6.0'],
            env=ros.claim.environment())
        simulator = ros.start('simulator', dict(LOCKSTEP, seed=3), name=f'sim{run}')
        assert controller.wait(timeout=120) == 0
        processes.stop_process(simulator)
        runs.append([tuple(s) for s in json.loads(out.read_text()) if s[0] >= 0.5])
    first, second = runs
    assert len(first) == len(second) == 551
    assert first == second
    # The loop did work: a proportional law leaves an offset, but holds the muscle near 20 mm.
    assert units.mm_to_m(15.0) < first[-1][1] < units.mm_to_m(30.0)
    assert len({u for _, _, u in first}) > 20


def test_reset_service_deflates_the_muscle(ros):
    ros.node(Node, 'reset_probe')
    driver = constant_driver(ros, 10.0)
    ros.start('simulator', LOCKSTEP)
    ros.spin_until(lambda: (driver.last_time or 0) > 10.0, message='inflation')
    assert driver.samples[-1][1] > 0.03
    assert ros.call_trigger('pm_muscle_sim/reset').success
    n = len(driver.samples)
    ros.spin_until(lambda: len(driver.samples) > n + 2, message='measurement after reset')
    assert driver.samples[n + 1][1] < units.mm_to_m(0.5)


@pytest.mark.parametrize('arguments, message', [
    (['-p', 'lockstep:=true'], 'lockstep:=true needs publish_clock:=true'),
    (['-p', 'load_kg:=-3.0'], 'load_kg'),
    (['-p', 'supply_pressure_bar:=nan'], 'supply_pressure_bar'),
    (['-p', 'lockstep_max_speed:=0.25'], 'lockstep_max_speed must be 0 (no cap) or at least 1'),
])
def test_bad_start_up_parameters_exit_with_a_clear_error(ros_domain, arguments, message):
    command = processes.node_command('simulator')[:-1] + ['--ros-args'] + arguments
    result = subprocess.run(command, env=ros_domain.environment(), capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2
    assert message in result.stderr


@pytest.mark.parametrize('signal_name', ['SIGINT', 'SIGTERM'])
def test_signals_stop_the_node_cleanly(ros, signal_name):
    import signal
    listener = ros.node(Listener)
    simulator = ros.start('simulator')
    ros.spin_until(lambda: len(listener.states) > 5, message='measurements')
    simulator.send_signal(getattr(signal, signal_name))
    assert simulator.wait(timeout=30) == 0


def test_lockstep_advances_on_timeout_and_counts_it(ros):
    listener = ros.node(Listener)
    driver = constant_driver(ros, 10.0)
    ros.start('simulator', dict(LOCKSTEP, lockstep_timeout_s=0.05))
    ros.spin_until(lambda: len(driver.samples) >= 20, message='20 answered periods')
    ros.executor.remove_node(driver)      # the controller falls silent
    ros.spin_until(lambda: listener.diagnostics
                   and int(listener.diagnostic('lockstep_timeouts')) >= 5,
                   message='timeouts counted in the diagnostics')
    assert listener.diagnostics[-1].status[0].level == b'\x01'   # WARN
    assert stamp(listener.states[-1]) > driver.samples[-1][0]   # time went on without it


def test_late_ticks_in_real_time_are_counted_and_reported(ros):
    # The node in this process, its steady clock replaced: one tick on time, then one tick
    # five periods after the last (a loaded machine), whose four owed periods go out late.
    from pm_muscle_sim.ros.simulator_node import SimulatorNode
    node = ros.node(SimulatorNode)
    now = [0.0]
    node._steady_seconds = lambda: now[0]
    node._wall_start = node._last_publish_wall = 0.0
    node._diag_wall, node._step = 0.0, 0
    published = []
    node._diagnostics_pub.publish = published.append
    for now[0] in (0.0105, 0.0605):
        node._real_time_tick()
    assert node._step == 6
    now[0] = 1.0
    node._publish_diagnostics()
    status = published[-1].status[0]
    values = {item.key: item.value for item in status.values}
    assert values['late_periods'] == '4' and float(values['longest_gap_s']) == 0.05
    assert status.level == DiagnosticStatus.WARN
    assert '4 periods published late' in status.message
    assert '(longest gap 50 ms)' in status.message
    now[0] = 0.0705                        # a tick on time: the next diagnostics are OK
    node._real_time_tick()
    now[0] = 2.0
    node._publish_diagnostics()
    status = published[-1].status[0]
    assert status.level == DiagnosticStatus.OK and 'late' not in status.message


def test_another_muscle_from_its_parameters_and_an_unphysical_change_refused(ros):
    # A muscle 1.3 times as stiff as the paper's (muscle.k_*), settled where its own
    # equations say; a run-time change that would leave the deflation damping negative at
    # the supply pressure is refused with the reason and changes nothing.
    stiffer = muscle.PAPER.scaled(stiffness=1.3)
    driver = constant_driver(ros, 5.0)
    ros.start('simulator', dict(LOCKSTEP, **IDEAL, load_kg=4.0, supply_pressure_bar=5.0,
                                **{'muscle.k_constant': stiffer.k_constant,
                                   'muscle.k_slope': stiffer.k_slope}))
    ros.spin_until(lambda: (driver.last_time or 0) >= 30.0, message='30 s of simulated time')
    params = plant.PlantParameters(load_kg=4.0, muscle=stiffer)
    final = sum(y for _, y, _ in driver.samples[-100:]) / 100
    assert final == pytest.approx(plant.static_contraction(5.0, params), abs=units.mm_to_m(0.05))
    results = ros.set_parameters('pm_muscle_sim', [Parameter('muscle.b_deflate_slope',
                                                             value=-0.002)])
    assert not results[0].successful
    assert 'the deflation damping B of the muscle is' in results[0].reason
    assert ros.get_parameters('pm_muscle_sim', ['muscle.b_deflate_slope']) == [
        muscle.B_DEFLATE_SLOPE]


def test_an_external_force_deflects_by_f_over_k_and_a_bad_one_is_never_used(ros):
    # Friction and noise off: the node's static deflection under F is F/K(p) at the
    # muscle's pressure.  Then NaN and infinity are ignored and counted, and a force beyond
    # max_external_force_n acts as that limit.
    probe = ros.node(Node, 'force_probe')
    force_pub = probe.create_publisher(Float64, 'external_force', 10)
    schedule = {3000: 20.0, 3001: math.nan, 3002: math.inf, 6000: 900.0}

    def command(t, y):
        value = schedule.get(round(t * 100))
        if value is not None:
            force_pub.publish(Float64(data=value))
        return 6.0
    driver = ros.node(ValveDriver, command)
    listener = ros.node(Listener)
    ros.start('simulator', dict(LOCKSTEP, **IDEAL, noise_stddev_m=0.0, adc_bits=0,
                                max_external_force_n=100.0))
    ros.spin_until(lambda: (driver.last_time or 0) >= 90.0, message='90 s of simulated time')
    y = {round(t * 100): yi for t, yi, _ in driver.samples}
    pressure = listener.pressures[-1].fluid_pressure - units.ATMOSPHERIC_PRESSURE
    stiffness = muscle.stiffness(pressure)
    assert y[2999] - y[5999] == pytest.approx(20.0 / stiffness, rel=0.02)
    assert y[2999] - y[8999] == pytest.approx(100.0 / stiffness, rel=0.02)
    n = len(listener.diagnostics)
    ros.spin_until(lambda: len(listener.diagnostics) > n, message='fresh diagnostics')
    assert float(listener.diagnostic('external_force_n')) == 100.0
    assert int(listener.diagnostic('invalid_external_forces')) == 2
    assert int(listener.diagnostic('clamped_external_forces')) == 1
    assert listener.diagnostics[-1].status[0].level == b'\x01'   # WARN: forces ignored
    # The reset clears the force with the state, and says so at once.
    assert ros.call_trigger('pm_muscle_sim/reset').success
    ros.spin_until(lambda: float(listener.diagnostic('external_force_n')) == 0.0,
                   message='the force cleared')
