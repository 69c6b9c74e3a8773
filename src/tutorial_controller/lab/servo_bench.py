"""The servo benches and the measuring machinery they share with the fuzzy benches (goal switches, loop
periods, CPU, RSS soaks). ``bench`` lists and runs them.

Every bench is a function returning a dict of measured figures. The figures are wall-clock, measured from this process (a subscriber's arrival times include its own
scheduling), on whatever else the machine is running: they are noisy on a shared machine.
"""
import struct
import sys
import threading
import time

from tutorial_controller.lab.latency_figures import percentile, summary_ms  # noqa: F401 (the benches' names)
from tutorial_controller.lab.servo_experiment import READY_S, EncoderWatch
from tutorial_controller.ros1.tuning import Tuning, readers
from tutorial_controller.lab.processes import Running, Terminal, start_launch, start_process, wait_until

SWITCHES = 60            # goal switches per latency bench
SWITCH_ROUNDS = 2        # runs of each output, interleaved (goal_switch_latency)
LOOP_SECONDS = 60.0      # 100 Hz loop run: period, CPU and RSS figures
FAST_LOOP_SECONDS = 10.0  # 1 kHz loop run
RTF_SECONDS = 10.0       # simulator real-time-factor window
SOAK_SIM_SECONDS = 600.0  # memory soak: ten minutes of control, on sim time
SOAK_RTF = 10.0           # ... at 10x real time (a minute of wall time)


class Arrivals(object):
    """Wall-clock arrival times (and a value) of one topic's messages."""

    def __init__(self, topic, msg_class, value=lambda m: None):
        import rospy
        self._lock = threading.Lock()
        self._value = value
        self.items = []
        self._sub = rospy.Subscriber(topic, msg_class, self._on_msg, queue_size=10000, tcp_nodelay=True)

    def _on_msg(self, msg):
        now = time.perf_counter()
        with self._lock:
            self.items.append((now, self._value(msg)))

    def since(self, t):
        with self._lock:
            return [item for item in self.items if item[0] >= t]

    def close(self):
        self._sub.unregister()


def node_process(node_name):
    """psutil.Process of a running ROS node, asked through its XML-RPC API."""
    import psutil
    import rosgraph
    import rosnode
    from xmlrpc.client import ServerProxy
    uri = rosnode.get_api_uri(rosgraph.Master('/bench'), node_name, skip_cache=True)
    code, _, pid = ServerProxy(uri).getPid('/bench')
    if code != 1:
        raise RuntimeError('no pid for %s' % node_name)
    return psutil.Process(pid)


def wait_for_node(node_name, timeout=60.0):
    def up():
        try:
            node_process(node_name)
            return True
        except Exception:
            return False
    if not wait_until(up, timeout, 0.2):
        raise RuntimeError('%s did not come up' % node_name)


def measure_goal_switches(switches=SWITCHES, action='pid_control', result_class=None, ready=None):
    """Publishes /cmd_pos setpoints; returns latencies to the first /control/error with each, and the
    statuses of the replaced goals (``result_class``: the action's ActionResult, Tutorial's by default).
    ``ready()``, if given, is called once the client and the simulator run, before the first setpoint."""
    latencies, preempted = switch_latencies(switches, action, result_class, ready)
    return dict(summary_ms(latencies), replaced_goals=switches, replaced_goals_preempted=preempted)


def switch_latencies(switches=SWITCHES, action='pid_control', result_class=None, ready=None):
    """``measure_goal_switches``' measurement: (the latencies in s, how many replaced goals ended PREEMPTED)."""
    import rospy
    from geometry_msgs.msg import Vector3
    from std_msgs.msg import Float64
    if result_class is None:
        from tutorial_controller.msg import TutorialActionResult as result_class
    errors = Arrivals('/control/error', Vector3, lambda m: m.x)
    results = Arrivals('/%s/result' % action, result_class, lambda m: (m.status.status, m.status.text))
    cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
    encoder = EncoderWatch()
    try:
        if not wait_until(lambda: cmd_pos.get_num_connections() > 0, 60.0):
            raise RuntimeError('no client on /cmd_pos')
        if not encoder.wait_running(READY_S, 60.0):   # else the first goal is aborted: "no reading yet"
            raise RuntimeError('no encoder readings')
        if ready is not None:
            ready()
        latencies = []
        for n in range(switches + 1):
            setpoint = round((0.3 + 0.005 * n) * (1 if n % 2 else -1), 4)
            sent = time.perf_counter()
            cmd_pos.publish(Float64(setpoint))
            if not wait_until(lambda: any(x == setpoint for _, x in errors.since(sent)), 5.0, 0.0005):
                raise RuntimeError('setpoint %r never reached /control/error' % setpoint)
            if n:   # the first goal replaces nothing
                latencies.append(next(t for t, x in errors.since(sent) if x == setpoint) - sent)
            time.sleep(0.15 + 0.0013 * (n % 8))   # land at different phases of the control period
        time.sleep(0.5)
        ended = [value for _, value in results.items]
    finally:
        errors.close()
        results.close()
        encoder.close()
        cmd_pos.unregister()
    from actionlib_msgs.msg import GoalStatus
    return latencies, sum(1 for status, _ in ended if status == GoalStatus.PREEMPTED)


# How the nodes' output goes: as launched (``output`` screen, the default: on the terminal roslaunch runs
# in), on that terminal stopped (Ctrl-S: every write to it waits until it reads again), or to log files.
OUTPUTS = ('screen', 'screen_stopped', 'log')


def switches_with_output(output, switches=SWITCHES):
    """One tutorial.launch run of ``measure_goal_switches`` with the nodes' output as ``output`` says."""
    terminal = Terminal()
    stop = terminal.stop if output == 'screen_stopped' else None
    try:
        with Running(start_launch('tutorial.launch', terminal=terminal, real_time_factor='1',
                                  output='log' if output == 'log' else 'screen')):
            try:
                return switch_latencies(switches, ready=stop)
            finally:
                terminal.resume()   # before the stop: roslaunch and its nodes write as they end
    finally:
        terminal.close()


def goal_switch_latency():
    """/cmd_pos publish -> first /control/error with the new setpoint, through TutorialClient, at 100 Hz,
    sim time at real-time factor 1 (tutorial.launch, headless), with the nodes' output as launched (screen,
    on a terminal this bench reads as a terminal emulator does), on that terminal stopped (Ctrl-S) and to
    log files: SWITCH_ROUNDS runs of each, interleaved; the switches of all runs of an output together, the
    median of each run, and the ratios of the medians to log's."""
    latencies = {output: [] for output in OUTPUTS}
    run_medians = {output: [] for output in OUTPUTS}
    preempted = {output: 0 for output in OUTPUTS}
    for _ in range(SWITCH_ROUNDS):
        for output in OUTPUTS:
            run, replaced = switches_with_output(output)
            latencies[output] += run
            run_medians[output].append(round(1000 * percentile(run, 50), 3))
            preempted[output] += replaced
    figures = {output: dict(summary_ms(latencies[output]), run_medians_ms=run_medians[output],
                            replaced_goals=SWITCH_ROUNDS * SWITCHES, replaced_goals_preempted=preempted[output])
               for output in OUTPUTS}
    log = figures['log']['median_ms']
    return dict(figures, server='servo_server (goal callback)',
                median_ratio_to_log={output: round(figures[output]['median_ms'] / log, 3) for output in OUTPUTS})


def goal_switch_latency_stock():
    """The same with the stock execute-callback port (stock_pid_server) in place of TutorialServer."""
    with Running(start_launch('servo_sim.launch', command_mode='velocity', real_time_factor='1')):
        wait_for_node('/servo_sim')   # it sets /use_sim_time, which the nodes below read at start
        with Running(start_process([sys.executable, '-m', 'tutorial_controller.lab.stock_pid_server']),
                     start_process(['rosrun', 'tutorial_controller', 'TutorialClient'])):
            return dict(measure_goal_switches(), server='stock SimpleActionServer execute_cb port')


def feedback_stamp(msg):
    """header.stamp (s) of an action feedback, the server's clock when it sent the step's feedback: read
    raw from a rospy.AnyMsg; a process that also subscribes the topic typed (an action client) gets the
    typed message on every subscription of the topic, so that is read too."""
    header = getattr(msg, 'header', None)
    if header is not None:
        return header.stamp.to_sec()
    secs, nsecs = struct.unpack_from('<II', readers.raw_bytes(Tuning(True), msg), 4)   # after header.seq
    return secs + 1e-9 * nsecs


def run_loop(rate, seconds, switch_every=None, launch_file='tutorial.launch', server_node='/TutorialServer',
             action='pid_control'):
    """``server_node`` of ``launch_file`` at ``rate`` Hz on wall time with a goal running; command
    periods (at a subscriber, and from the server's own stamps on the action feedback of each step),
    CPU, RSS."""
    import rospy
    from geometry_msgs.msg import Vector3
    from std_msgs.msg import Float64
    with Running(start_launch(launch_file, use_sim_time='false', rate='%g' % rate)):
        cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
        commands = Arrivals('/motor/servo', Float64)
        errors = Arrivals('/control/error', Vector3)   # published with a deeper queue than the command
        feedback = Arrivals('/%s/feedback' % action, rospy.AnyMsg, feedback_stamp)
        try:
            if not wait_until(lambda: cmd_pos.get_num_connections() > 0, 60.0):
                raise RuntimeError('no client on /cmd_pos')
            server = node_process(server_node)
            cmd_pos.publish(Float64(1.0))
            time.sleep(5.0)   # warm-up
            start, cpu0, rss0 = time.perf_counter(), server.cpu_times(), server.memory_info().rss
            switches = []
            while time.perf_counter() - start < seconds:
                time.sleep(switch_every or seconds)
                if switch_every and time.perf_counter() - start < seconds:
                    switches.append(time.perf_counter())
                    cmd_pos.publish(Float64(-1.0 if len(switches) % 2 else 1.0))
            end, cpu1, rss1 = time.perf_counter(), server.cpu_times(), server.memory_info().rss
            arrivals = [t for t, _ in commands.since(start) if t <= end]
            error_count = len([t for t, _ in errors.since(start) if t <= end])
            stamps = [stamp for t, stamp in feedback.since(start) if t <= end]
        finally:
            commands.close()
            errors.close()
            feedback.close()
            cmd_pos.unregister()
    # a switch sends one extra command at once: leave out the periods around each switch
    periods = [b - a for a, b in zip(arrivals, arrivals[1:])
               if not any(a - 0.001 <= s <= b + 0.03 for s in switches)]
    # the same from the server's stamps (wall time: use_sim_time false); a switch's extra step is a
    # period far below nominal, so periods under half of it are left out
    stamped = [b - a for a, b in zip(stamps, stamps[1:]) if b - a >= 0.5 / rate]
    wall = end - start
    cpu = (cpu1.user + cpu1.system - cpu0.user - cpu0.system) / wall
    return {'rate_hz': rate, 'seconds': round(wall, 1), 'achieved_rate_hz': round(len(arrivals) / wall, 2),
            'control_error_rate_hz': round(error_count / wall, 2),
            'command_period': summary_ms(periods),
            'server_stamped_period': summary_ms(stamped) if stamped else None,
            'cpu_percent_of_a_core': round(100 * cpu, 2),
            'rss_start_mb': round(rss0 / 2 ** 20, 3), 'rss_end_mb': round(rss1 / 2 ** 20, 3),
            'rss_growth_mb': round((rss1 - rss0) / 2 ** 20, 3),
            'rss_growth_mb_per_10min_extrapolated': round((rss1 - rss0) / 2 ** 20 * 600.0 / wall, 3),
            'goal_switches': len(switches)}


def run_soak(launch_file, server_node, sim_seconds=SOAK_SIM_SECONDS, rtf=SOAK_RTF, switch_every=5.0):
    """``server_node`` of ``launch_file`` on sim time at ``rtf`` for ``sim_seconds`` of control, a goal
    switch every ``switch_every`` simulated s: RSS at the start and end, control steps, CPU. The server
    does the same work per simulated second at any real-time factor, so this is ten minutes of control."""
    import rospy
    from geometry_msgs.msg import Vector3
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64

    def sim_now():   # the simulator answers a new /clock subscriber at once; no 1 kHz stream here
        return rospy.wait_for_message('/clock', Clock, 30.0).clock.to_sec()
    with Running(start_launch(launch_file, real_time_factor='%g' % rtf)):
        cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
        errors = Arrivals('/control/error', Vector3)
        try:
            if not wait_until(lambda: cmd_pos.get_num_connections() > 0, 60.0):
                raise RuntimeError('no client on /cmd_pos')
            server = node_process(server_node)
            cmd_pos.publish(Float64(1.0))
            warm_up_end = sim_now() + 5.0
            while sim_now() < warm_up_end:
                time.sleep(0.1)
            start_sim, start, cpu0, rss0 = sim_now(), time.perf_counter(), server.cpu_times(), server.memory_info().rss
            switches, next_switch, now = 0, start_sim + switch_every, start_sim
            rss_samples, next_sample = [], start_sim + sim_seconds / 10.0
            while now - start_sim < sim_seconds:
                if now >= next_sample:   # the trend: does it level off or keep growing?
                    rss_samples.append(round(server.memory_info().rss / 2 ** 20, 3))
                    next_sample += sim_seconds / 10.0
                if now >= next_switch:
                    switches += 1
                    next_switch += switch_every
                    cmd_pos.publish(Float64(-1.0 if switches % 2 else 1.0))
                time.sleep(0.05)
                now = sim_now()
            end, cpu1, rss1 = time.perf_counter(), server.cpu_times(), server.memory_info().rss
            steps = len([t for t, _ in errors.since(start) if t <= end])
        finally:
            errors.close()
            cmd_pos.unregister()
    simulated, wall = now - start_sim, end - start
    return {'sim_seconds': round(simulated, 1), 'wall_seconds': round(wall, 1),
            'achieved_real_time_factor': round(simulated / wall, 2),
            'control_steps': steps, 'control_steps_per_sim_second': round(steps / simulated, 1),
            'goal_switches': switches,
            'cpu_s_per_sim_s': round((cpu1.user + cpu1.system - cpu0.user - cpu0.system) / simulated, 4),
            'rss_start_mb': round(rss0 / 2 ** 20, 3), 'rss_end_mb': round(rss1 / 2 ** 20, 3),
            'rss_growth_mb': round((rss1 - rss0) / 2 ** 20, 3), 'rss_mb_each_tenth': rss_samples}


def server_soak_10min():
    """TutorialServer's RSS growth over ten minutes of control (600 simulated s at 10x real time, 100 Hz,
    a goal switch every 5 simulated s), measured, not extrapolated."""
    return run_soak('tutorial.launch', '/TutorialServer')


def server_loop_100hz():
    """Command period at 100 Hz (wall time, measured at a subscriber), server CPU and RSS growth over
    LOOP_SECONDS with a goal switch every 5 s, RSS extrapolated linearly to 10 minutes."""
    return run_loop(100.0, LOOP_SECONDS, switch_every=5.0)


def server_loop_1khz():
    """Whether the server holds 1 kHz: achieved command rate and period over FAST_LOOP_SECONDS."""
    figures = run_loop(1000.0, FAST_LOOP_SECONDS)
    figures['holds_1khz'] = figures['control_error_rate_hz'] >= 990.0   # loop steps, not dropped commands
    return figures


def sim_real_time_factor():
    """The simulator alone, headless, as fast as it goes (servo_sim.launch real_time_factor 0):
    simulated seconds per wall second over RTF_SECONDS."""
    import rospy
    from rosgraph_msgs.msg import Clock

    def clock():
        return rospy.wait_for_message('/clock', Clock, 30.0).clock.to_sec(), time.perf_counter()
    with Running(start_launch('servo_sim.launch', real_time_factor='0')):
        sim0, wall0 = clock()
        time.sleep(RTF_SECONDS)
        sim1, wall1 = clock()
    return {'real_time_factor': round((sim1 - sim0) / (wall1 - wall0), 2), 'wall_seconds': round(wall1 - wall0, 2)}


def servo_sim_cpu():
    """servo_sim's CPU at 1 kHz physics in tutorial.launch (real time, a goal held) with /clock at 1 kHz (the
    default) and at 200 Hz, both launches at once on masters of their own (``lab.side_by_side``): each
    node's CPU % of a core per window, the simulator's CPU ms per simulated s and its ratio to 1 kHz's."""
    from tutorial_controller.lab import side_by_side
    return side_by_side.run([('clock_1000hz', None, {}), ('clock_200hz', None, {'clock_rate': '200'})])


BENCHES = [(f.__name__, f) for f in (goal_switch_latency, goal_switch_latency_stock, server_loop_100hz,
                                     server_loop_1khz, server_soak_10min, sim_real_time_factor, servo_sim_cpu)]
