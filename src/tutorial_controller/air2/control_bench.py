"""Benchmark of AIR-2's scheduled fuzzy controllers (issue 5): ``run()`` returns a dict of what it measured.

* ``tick_*``: the per-step compute of the server's pure controller (``ScheduledFuzzyControl.tick``: the
  switcher's check, the sequencer and the active motion controller's 8 fuzzy controllers; the other 16
  wait), driving in each motion mode, at the 100 Hz rate of the server. Target: <= 1 ms per tick.
* ``skfuzzy_eight_ms``: for comparison, eight stock scikit-fuzzy ``ControlSystemSimulation.compute()``
  calls of the same two definitions (4 wheel, 4 steering), the cost of one tick done the textbook way.
* ``launch_rtf``: simulated seconds per wall second of the whole AIR-2 launch (simulator, odometry,
  robot_state_publisher, server, client) headless as fast as it goes, while a free-motion goal runs
  (everything working). Target: >= 5. Needs the built workspace (rosrun/roslaunch on the PATH).

``python -m tutorial_controller.air2.control_bench [--no-launch]`` prints the dict as JSON.
"""
import json
import math
import os
import socket
import statistics
import subprocess
import sys
import time

from tutorial_controller import params as P
from tutorial_controller.air2 import motion_control as mc
from tutorial_controller.air2.switcher import FREE, LINEAR, ORIENTATION

BENCH_GOALS = {LINEAR: (0.035, 0.035, 0.0), FREE: (0.05, 0.0, 0.1), ORIENTATION: (0.0, 0.0, 0.1)}


def _control():
    import yaml
    from tutorial_controller.air2.server import SERVER_PARAMS, build_control
    with open(mc.package_path('config', 'air2_control.yaml')) as stream:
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
    from tutorial_controller.fuzzy.definition import build_skfuzzy, load_definition
    simulations = []
    for name in ['air2_wheel_speed'] * 4 + ['air2_steering'] * 4:
        system, antecedents, _ = build_skfuzzy(load_definition(mc.package_path('config', 'fuzzy', name + '.yaml')))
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


def _free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def launch_rtf(wall_seconds=20.0, startup_timeout=60.0):
    """Starts air2.launch headless at an unlimited real-time factor on its own master, runs a free-motion
    goal and measures simulated s per wall s over ``wall_seconds`` (in a probe subprocess: rospy allows
    one node per process)."""
    port = _free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    launch = subprocess.Popen(['roslaunch', '-p', str(port), 'tutorial_controller', 'air2.launch',
                               'real_time_factor:=0', 'output:=log', 'client:=false'],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    try:
        probe = subprocess.run([sys.executable, '-m', 'tutorial_controller.air2.control_bench', '--rtf-probe',
                                str(wall_seconds), str(startup_timeout)],
                               env=env, capture_output=True, text=True, timeout=startup_timeout + wall_seconds + 30)
        lines = [line for line in probe.stdout.splitlines() if line.startswith('{')]
        if probe.returncode != 0 or not lines:
            return {'launch_rtf': None, 'launch_rtf_error': (probe.stderr or probe.stdout)[-400:]}
        return json.loads(lines[-1])
    finally:
        os.killpg(launch.pid, 2)     # SIGINT: roslaunch shuts its nodes down
        try:
            launch.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, 9)
            launch.wait()


def _rtf_probe(wall_seconds, startup_timeout):
    import actionlib
    import rospy
    from tutorial_controller.msg import MotionControlAction, MotionControlGoal
    rospy.init_node('air2_rtf_probe', anonymous=True)
    client = actionlib.SimpleActionClient('/air2/air2_control', MotionControlAction)
    if not client.wait_for_server(rospy.Duration(startup_timeout)):
        raise SystemExit('no /air2/air2_control server')
    client.send_goal(MotionControlGoal(*BENCH_GOALS[FREE]))
    rospy.sleep(2.0)                      # past the re-orientation: driving
    sim0, wall0 = rospy.get_rostime().to_sec(), time.monotonic()
    time.sleep(wall_seconds)              # the probe measures wall time itself: this is the benchmark
    sim1, wall1 = rospy.get_rostime().to_sec(), time.monotonic()
    state = client.get_state()
    client.cancel_all_goals()
    print(json.dumps({'launch_rtf': (sim1 - sim0) / (wall1 - wall0), 'launch_rtf_sim_s': sim1 - sim0,
                      'launch_rtf_wall_s': wall1 - wall0, 'launch_rtf_goal_state': state,
                      'launch_rtf_target': 5.0}))


def run(launch=True, ticks=2000):
    figures = tick_timing(ticks)
    figures.update(skfuzzy_eight())
    if launch:
        figures.update(launch_rtf())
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
