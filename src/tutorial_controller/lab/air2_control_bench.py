"""Benchmark of AIR-2's scheduled fuzzy controllers: ``run()`` returns a dict of what it measured.

* ``tick_*``: the per-step compute of the server's pure controller (``ScheduledFuzzyControl.tick``: the
  switcher's check, the sequencer and the active motion controller's 8 fuzzy controllers; the other 16
  wait), driving in each motion mode, at the 100 Hz rate of the server. Target: <= 1 ms per tick.
* ``skfuzzy_eight_ms``: for comparison, eight stock scikit-fuzzy ``ControlSystemSimulation.compute()``
  calls of the same two definitions (4 wheel, 4 steering), the cost of one tick done the textbook way.
* ``launch_unpaced_rtf``, ``launch_paced_5x_rtf``: simulated seconds per wall second of the whole AIR-2
  launch (simulator, odometry, robot_state_publisher, server) headless, unpaced and paced at 5x, while a
  free-motion goal runs; with
  ``launch_goal_still_active`` (the goal survived) and ``launch_control_rate_hz``, the control steps per
  simulated second (100 when the server keeps up with the unpaced simulator). Target: >= 5. Needs the
  built workspace (roslaunch on the PATH).

``python -m tutorial_controller.lab.air2_control_bench [--no-launch]`` prints the dict as JSON.
"""
import json
import math
import statistics
import subprocess
import sys
import time

from tutorial_controller import params as P
from tutorial_controller.resources import package_file
from tutorial_controller.lab.processes import launch_on_own_master, stop_process
from tutorial_controller.air2 import motion_control as mc
from tutorial_controller.air2.switcher import FREE, LINEAR, ORIENTATION

BENCH_GOALS = {LINEAR: (0.035, 0.035, 0.0), FREE: (0.05, 0.0, 0.1), ORIENTATION: (0.0, 0.0, 0.1)}


def _control():
    import yaml
    from tutorial_controller.ros1.air2.server import SERVER_PARAMS, build_control
    with open(package_file('config', 'air2_control.yaml')) as stream:
        raw = yaml.safe_load(stream)
    return build_control(P.validate(SERVER_PARAMS, raw))


def _driving_measurement(control, goal):
    """A measurement of the robot already steered for ``goal`` and rolling slightly slow (the fuzzy
    controllers have an error to work on)."""
    steering, speeds = control.kinematics.inverse(*goal)
    odometry = tuple(0.9 * v for v in goal)
    return mc.Measurement(odometry, 0.9 * goal[2], [float(b) for b in steering], [0.0] * 4,
                          [0.9 * float(w) for w in speeds])


def tick_timing(ticks=2000):
    """Per-tick compute (us) of the pure controller driving in each motion mode."""
    figures = {}
    all_ticks = []
    for mode, goal in BENCH_GOALS.items():
        control = _control()
        measurement = _driving_measurement(control, goal)
        control.set_goal(*goal)
        still = measurement._replace(wheel_speeds=[0.0] * 4)
        for _ in range(50):     # through stopping/steering (already steered) into driving
            command = control.tick(still, 0.01)
        if command.phase != 'driving' or command.mode != mode:
            raise RuntimeError('bench set-up did not reach %s driving: %s %s' % (mode, command.mode, command.phase))
        samples = []
        clock = time.perf_counter
        for _ in range(ticks):
            start = clock()
            control.switcher.select(*goal)      # the MUX decision, as on every goal
            control.tick(measurement, 0.01)
            samples.append((clock() - start) * 1e6)
        samples.sort()
        figures['tick_%s_median_us' % mode] = statistics.median(samples)
        figures['tick_%s_p99_us' % mode] = samples[int(0.99 * len(samples))]
        all_ticks += samples
    all_ticks.sort()
    figures['tick_median_us'] = statistics.median(all_ticks)
    figures['tick_p99_us'] = all_ticks[int(0.99 * len(all_ticks))]
    figures['tick_cpu_at_100hz_pct'] = figures['tick_median_us'] * 100 / 1e4
    figures['controllers_total'] = len(control.all_controllers)
    figures['controllers_active_per_tick'] = 8
    figures['tick_target_us'] = 1000.0
    return figures


def skfuzzy_eight(calls=10):
    """ms for 8 stock scikit-fuzzy computes (4 wheel + 4 steering definitions), median over ``calls``."""
    from skfuzzy import control as ctrl
    from tutorial_controller.fuzzy import load_definition
    from tutorial_controller.lab.skfuzzy_model import build_skfuzzy
    simulations = []
    for name in ['air2_wheel_speed'] * 4 + ['air2_steering'] * 4:
        system, antecedents, _ = build_skfuzzy(load_definition(package_file('config', 'fuzzy', name + '.yaml')))
        simulations.append((ctrl.ControlSystemSimulation(system), antecedents))
    samples = []
    for n in range(calls):
        start = time.perf_counter()
        for simulation, antecedents in simulations:
            simulation.input[antecedents[0].label] = 0.1 + 0.001 * n
            simulation.input[antecedents[1].label] = -0.01
            simulation.compute()
        samples.append((time.perf_counter() - start) * 1e3)
    return {'skfuzzy_eight_ms': statistics.median(samples)}


def launch_rtf(real_time_factor=0.0, wall_seconds=20.0, startup_timeout=60.0):
    """Starts air2.launch headless at ``real_time_factor`` (0: unpaced) on its own master, runs a
    free-motion goal and measures simulated s per wall s over ``wall_seconds`` (in a probe subprocess:
    rospy allows one node per process). Keys are prefixed ``launch_<label>_``."""
    label = 'unpaced' if real_time_factor <= 0 else 'paced_%gx' % real_time_factor
    # sensor_timeout 2 s of sim time: unpaced, a node descheduled for 0.1 s wall misses ~1 s of sim time
    launch, env = launch_on_own_master('air2.launch', real_time_factor='%g' % real_time_factor, client='false',
                                       sensor_timeout='2.0')
    try:
        probe = subprocess.run([sys.executable, '-m', 'tutorial_controller.lab.air2_control_bench', '--rtf-probe',
                                str(wall_seconds), str(startup_timeout)],
                               env=env, capture_output=True, text=True, timeout=startup_timeout + wall_seconds + 30)
        lines = [line for line in probe.stdout.splitlines() if line.startswith('{')]
        if probe.returncode != 0 or not lines:
            return {'launch_%s_error' % label: (probe.stderr or probe.stdout)[-400:]}
        return {'launch_%s_%s' % (label, key): value for key, value in json.loads(lines[-1]).items()}
    finally:
        stop_process(launch)


def _rtf_probe(wall_seconds, startup_timeout):
    import actionlib
    import rospy
    from tutorial_controller.msg import MotionControlAction, MotionControlGoal
    import rosgraph
    from std_msgs.msg import Float64
    # rospy picks sim or wall time at init_node: wait for the launch to set /use_sim_time first
    master, deadline = rosgraph.Master('/air2_rtf_probe'), time.monotonic() + startup_timeout
    while True:
        try:
            if master.getParam('/use_sim_time'):
                break
        except Exception:
            pass   # master not up or the parameter not set yet
        if time.monotonic() > deadline:
            raise SystemExit('the launch never set /use_sim_time')
        time.sleep(0.1)
    rospy.init_node('air2_rtf_probe', anonymous=True)
    steps = []
    # every control step publishes each wheel's command once (Float64 has no stamp: counted on arrival)
    rospy.Subscriber('/air2/front_wheel/command', Float64, lambda m: steps.append(rospy.get_rostime().to_sec()),
                     queue_size=1000)
    client = actionlib.SimpleActionClient('/air2/air2_control', MotionControlAction)
    if not client.wait_for_server(rospy.Duration(startup_timeout)):
        raise SystemExit('no /air2/air2_control server')
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu
    for topic, kind in (('/air2/odom', Odometry), ('/air2/imu', Imu)):   # a goal before them aborts
        rospy.wait_for_message(topic, kind, timeout=startup_timeout)
    client.send_goal(MotionControlGoal(*BENCH_GOALS[FREE]))
    rospy.sleep(2.0)                      # past the re-orientation: driving
    sim0, wall0 = rospy.get_rostime().to_sec(), time.monotonic()
    time.sleep(wall_seconds)              # the probe measures wall time itself: this is the benchmark
    sim1, wall1 = rospy.get_rostime().to_sec(), time.monotonic()
    state = client.get_state()
    client.cancel_all_goals()
    # control steps per simulated second while measured: 100 when the server keeps up with the simulator
    done = [t for t in steps if sim0 <= t <= sim1]
    print(json.dumps({'rtf': (sim1 - sim0) / (wall1 - wall0), 'sim_s': sim1 - sim0,
                      'wall_s': wall1 - wall0, 'rtf_target': 5.0,
                      'goal_still_active': state == actionlib.GoalStatus.ACTIVE,
                      'goal_status_text': client.get_goal_status_text(),
                      'control_rate_hz': len(done) / max(sim1 - sim0, 1e-9)}))


def run(launch=True, ticks=2000):
    figures = tick_timing(ticks)
    figures.update(skfuzzy_eight())
    if launch:
        figures.update(launch_rtf(0.0))     # as fast as it goes: does the controller keep up?
        figures.update(launch_rtf(5.0))     # paced at the target: achieved rtf with the controller at 100 Hz
    return figures


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ['--rtf-probe']:
        _rtf_probe(float(argv[1]), float(argv[2]))
        return
    figures = run(launch='--no-launch' not in argv)
    print(json.dumps({k: (round(v, 3) if isinstance(v, float) and math.isfinite(v) else v)
                      for k, v in figures.items()}, indent=1))


if __name__ == '__main__':
    main()
