"""Speed of the AIR-2 simulator: bare physics, and the whole headless launch with every topic at its rate.

``bench_air2_sim()`` returns a dict of what it measured (``rosrun tutorial_controller bench`` prints it).
The launch part starts ``air2_sim.launch`` (simulator, odometry, robot_state_publisher) with
``real_time_factor:=0`` (as fast as possible) on a master of its own, and a probe process that subscribes
to every output the way the controllers would; it measures simulated seconds per wall second between
two ground-truth stamps. Wall-clock use is the bench's own business: it times, it does not pace.
"""
import json
import os
import subprocess
import sys
import time

from tutorial_controller.lab.processes import launch_on_own_master, stop_process

TOPICS = ('joint_states', 'imu', 'ground_truth/odom', 'odom')


def bare_physics_rtf(sim_seconds=10.0, physics_rate=200.0):
    """Simulated s per wall s of Air2Plant.step alone (adhesion on, robot held on the wall)."""
    from tutorial_controller import params as P
    from tutorial_controller.air2.plant import PHYSICAL_PARAMS, Air2Plant, default_urdf_path
    plant = Air2Plant(default_urdf_path(), P.validate(PHYSICAL_PARAMS, {}), 1.0 / physics_rate)
    try:
        steps = int(round(sim_seconds * physics_rate))
        start = time.perf_counter()
        for _ in range(steps):
            plant.step()
        return sim_seconds / (time.perf_counter() - start)
    finally:
        plant.close()


def _process_name(process):
    """The ROS node name of a process of the launch (its __name:= argument), else its program's name."""
    try:
        for arg in process.cmdline():
            if arg.startswith('__name:='):
                return arg[len('__name:='):]
        return process.name()
    except Exception:
        return None


def _cpu_seconds(processes):
    """name -> user + system CPU seconds of each process (those that have gone are left out)."""
    import psutil
    seconds = {}
    for name, process in processes:
        try:
            times = process.cpu_times()
        except psutil.Error:
            continue
        seconds[name] = seconds.get(name, 0.0) + times.user + times.system
    return seconds


def probe(namespace, warmup_s, sim_seconds, timeout_s, launch_pid):
    """Runs in its own process (a ROS node): prints one JSON line with the measured figures, including the
    CPU time of every process of the launch ``launch_pid`` and of this probe."""
    import threading
    import psutil
    import rospy
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu, JointState
    rospy.init_node('air2_bench_probe', anonymous=True)
    launch = psutil.Process(launch_pid)
    processes = []

    def list_processes():   # once the nodes run: at the start of the window
        processes[:] = [(_process_name(p), p) for p in [launch] + launch.children(recursive=True)]
        processes.append(('bench_probe', psutil.Process()))
        return _cpu_seconds(processes)
    lock = threading.Lock()
    stamps = {topic: [] for topic in TOPICS}
    window = {}   # 'start' and 'end': (wall, sim) of the first ground truth past warmup_s and past the window

    def recorder(topic):
        def callback(msg):
            t = msg.header.stamp.to_sec()
            with lock:
                stamps[topic].append(t)
                if topic == 'ground_truth/odom':
                    if 'start' not in window and t >= warmup_s:
                        window['start'] = (time.monotonic(), t, list_processes())
                    elif 'start' in window and 'end' not in window and t >= window['start'][1] + sim_seconds:
                        window['end'] = (time.monotonic(), t, _cpu_seconds(processes))
        return callback

    kinds = {'joint_states': JointState, 'imu': Imu, 'ground_truth/odom': Odometry, 'odom': Odometry}
    subs = [rospy.Subscriber('/%s/%s' % (namespace, topic), kinds[topic], recorder(topic), queue_size=1000,
                             tcp_nodelay=True) for topic in TOPICS]
    deadline = time.monotonic() + timeout_s
    while 'end' not in window and time.monotonic() < deadline and not rospy.is_shutdown():
        time.sleep(0.05)
    for sub in subs:
        sub.unregister()
    if 'end' not in window:
        print(json.dumps({'error': 'no %.1f s of sim time within %.0f s wall' % (sim_seconds, timeout_s)}))
        return
    (wall0, sim0, cpu0), (wall1, sim1, cpu1) = window['start'], window['end']
    with lock:
        rates = {t: sum(sim0 < s <= sim1 for s in stamps[t]) / (sim1 - sim0) for t in TOPICS}
    sim = sim1 - sim0
    cpu = {name: (cpu1[name] - cpu0[name]) / sim for name in cpu1 if name in cpu0 and name}
    simulator = cpu.get('air2_sim')
    print(json.dumps({'sim_s': sim, 'wall_s': wall1 - wall0, 'rtf': sim / (wall1 - wall0),
                      'simulator_cpu_s_per_sim_s': simulator,
                      'rtf_on_a_free_core': 1.0 / simulator if simulator else None,
                      'cpu_s_per_sim_s': cpu, 'all_cpu_s_per_sim_s': sum(cpu.values()),
                      'rates_hz': rates}))
    sys.stdout.flush()


def bench_air2_sim(sim_seconds=30.0, warmup_s=3.0, timeout_s=120.0):
    """Measures the simulator's speed; returns a dict: ``bare_physics_rtf`` (Air2Plant.step alone),
    ``rtf`` (the launch, over ``sim_s`` simulated seconds in ``wall_s``), ``simulator_cpu_s_per_sim_s``
    (the air2_sim process's CPU time per simulated second) and ``rtf_on_a_free_core`` (its inverse: the
    real-time factor the simulator would reach with a core to itself), ``cpu_s_per_sim_s`` (the same for
    every process of the launch and the probe, by node name) and their sum ``all_cpu_s_per_sim_s``,
    ``rates_hz`` (messages per
    simulated second the probe received on each topic), the machine's ``load_average_1min`` and ``cpus``
    (the figures are only as quiet as the machine), or ``error``."""
    result = {'bare_physics_rtf': bare_physics_rtf()}
    launch, env = launch_on_own_master('air2_sim.launch', real_time_factor='0')
    try:
        out = subprocess.run(
            [sys.executable, '-c', 'import sys; from tutorial_controller.lab.air2_sim_bench import probe; '
             'probe(sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]))',
             'air2', str(warmup_s), str(sim_seconds), str(timeout_s), str(launch.pid)],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, timeout=timeout_s + 30, text=True).stdout
        lines = [line for line in out.splitlines() if line.startswith('{')]
        result.update(json.loads(lines[-1]) if lines else {'error': 'the probe printed nothing'})
    except subprocess.TimeoutExpired:
        result['error'] = 'the probe did not finish'
    finally:
        stop_process(launch, timeout=30)     # roslaunch stops its nodes, then its master
    result['load_average_1min'] = os.getloadavg()[0]
    result['cpus'] = os.cpu_count()
    return result


if __name__ == '__main__':
    print(json.dumps(bench_air2_sim(), indent=2))
