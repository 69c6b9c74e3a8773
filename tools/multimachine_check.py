#!/usr/bin/env python3
"""The two halves of the multi-machine check (tools/multimachine.sh runs them in their namespaces).

  multimachine_check.py record OUT.csv                    robot side: what the robot's own subscribers get
  multimachine_check.py drive RELAY_SOCKET OUT.json       off-board side: goals, the link's faults, figures
  multimachine_check.py report OUT.csv OUT.json [TIMEOUT] both together: the report, on stdout

``record`` logs every encoder reading (wall arrival, stamp, position, velocity) and every /motor/servo
command as the robot receives it (wall arrival, robot ROS time, value). ``drive`` runs the phases (a 1 rad
step, goal switches, a step with 20 ms delay and 1 % loss each way, a 5 s cut mid-goal, a new goal after
it) and writes what it saw and when (CLOCK_MONOTONIC, shared by all namespaces) as JSON. ``report``
judges the cut on the robot's record: the servo's stop (the speed plateau of the last command, then rest,
on the simulator's own stamps) and the simulator's pace while the link was down.
"""
import json
import os
import socket
import statistics
import sys
import threading
import time

STEP_HOLD = 10.0        # simulated s per step
SWITCHES = 20
CUT_S = float(os.environ.get('MM_CUT_S', 5.0))   # wall s
AFTER_CUT_S = 10.0      # wall s watched after the link returns


# --- robot side ----------------------------------------------------------------------------------------
def record(path):
    import rospy
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64
    rospy.init_node('mm_robot_recorder')
    out = open(path, 'w', buffering=1)
    lock = threading.Lock()

    def on_encoder(msg):
        with lock:
            out.write('enc,%.6f,%.6f,%.6f,%.6f\n' % (time.monotonic(), msg.header.stamp.to_sec(), msg.position[0],
                                                     msg.velocity[0]))

    def on_command(msg):
        with lock:
            out.write('cmd,%.6f,%.6f,%.6f\n' % (time.monotonic(), rospy.get_time(), msg.data))
    rospy.Subscriber('/sensor/encoder/servo', JointState, on_encoder, queue_size=1000, tcp_nodelay=True)
    rospy.Subscriber('/motor/servo', Float64, on_command, queue_size=1000, tcp_nodelay=True)
    rospy.spin()
    out.close()


# --- off-board side ------------------------------------------------------------------------------------
class Link(object):
    """The relay's control socket."""

    def __init__(self, path):
        self.path = path
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.own = '%s.%d' % (path, os.getpid())
        self.sock.bind(self.own)
        self.sock.settimeout(5.0)

    def __call__(self, command):
        self.sock.sendto(command.encode(), self.path)
        return self.sock.recv(1024).decode()

    def close(self):
        self.sock.close()
        os.unlink(self.own)


class Driver(object):
    def __init__(self):
        import actionlib
        import rospy
        from geometry_msgs.msg import Vector3
        from sensor_msgs.msg import JointState
        from tutorial_controller.msg import TutorialAction
        self.rospy = rospy
        self.lock = threading.Lock()
        self.encoder = []      # (wall, stamp, position)
        self.errors = []       # (wall, setpoint)
        self.client = actionlib.ActionClient('pid_control', TutorialAction)
        rospy.Subscriber('/sensor/encoder/servo', JointState, self._on_encoder, queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber('/control/error', Vector3, self._on_error, queue_size=1000, tcp_nodelay=True)
        self.handle = None

    def _on_encoder(self, msg):
        with self.lock:
            self.encoder.append((time.monotonic(), msg.header.stamp.to_sec(), msg.position[0]))

    def _on_error(self, msg):
        with self.lock:
            self.errors.append((time.monotonic(), msg.x))

    def position(self):
        with self.lock:
            return self.encoder[-1][2] if self.encoder else None

    def wait(self, predicate, timeout):
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline or self.rospy.is_shutdown():
                return bool(predicate())
            time.sleep(0.005)
        return True

    def goal(self, setpoint):
        from tutorial_controller.msg import TutorialGoal
        self.handle = self.client.send_goal(TutorialGoal(position=setpoint))
        return time.monotonic()

    def sim_wait(self, seconds, timeout):
        """Waits for ``seconds`` of the robot's time, as its encoder stamps show."""
        with self.lock:
            start = self.encoder[-1][1]
        return self.wait(lambda: self.encoder[-1][1] >= start + seconds, timeout)

    def step(self, setpoint, hold=STEP_HOLD):
        from tutorial_controller.dashboard.step_metrics import step_metrics
        start_position = self.position()
        with self.lock:
            t0 = self.encoder[-1][1]
        self.goal(setpoint)
        self.sim_wait(hold, hold * 4 + 20)
        with self.lock:
            samples = [(s, p) for _, s, p in self.encoder if s >= t0]
        figures = step_metrics([s for s, _ in samples], [p for _, p in samples], start_position, setpoint)
        return {k: figures[k] for k in ('start', 'setpoint', 'rise_time', 'overshoot_pct', 'settling_time',
                                        'steady_state_error')}


def goal_state(handle):
    from actionlib_msgs.msg import GoalStatus
    names = {v: k for k, v in vars(GoalStatus).items() if k.isupper()}
    try:
        return names.get(handle.get_goal_status(), '?'), handle.get_goal_status_text()
    except Exception as error:    # no status yet
        return 'unknown', str(error)


def drive(relay_path, out_path):
    import rospy
    rospy.init_node('mm_offboard_driver')
    link = Link(relay_path)
    d = Driver()
    report = {}
    try:
        if not d.client.wait_for_server(rospy.Duration(60)) or not d.wait(lambda: d.position() is not None, 60):
            raise RuntimeError('no action server or no encoder across the link')
        d.sim_wait(0.5, 30)

        report['step'] = d.step(1.0)

        latencies = []
        for i in range(SWITCHES):
            setpoint = 0.8 if i % 2 == 0 else 1.2
            sent = d.goal(setpoint)
            got = d.wait(lambda: any(w >= sent and x == setpoint for w, x in d.errors[-20:]), 10)
            if got:
                with d.lock:
                    first = min(w for w, x in d.errors if w >= sent and x == setpoint)
                latencies.append(first - sent)
            d.sim_wait(0.3, 10)
        latencies.sort()
        report['switches'] = {'count': SWITCHES, 'answered': len(latencies),
                              'median_ms': 1e3 * statistics.median(latencies) if latencies else None,
                              'p90_ms': 1e3 * latencies[int(0.9 * (len(latencies) - 1))] if latencies else None,
                              'max_ms': 1e3 * latencies[-1] if latencies else None}

        d.step(0.0, hold=6.0)      # back near 0 on a clean link
        link('delay 0.02')
        link('loss 0.01')
        report['delay_loss'] = d.step(1.0)
        report['delay_loss']['relay'] = link('stats')
        link('delay 0')
        link('loss 0')

        d.step(-1.0, hold=6.0)
        sent = d.goal(1.0)
        d.wait(lambda: d.position() >= -0.5, 30)
        cut_at = time.monotonic()
        link('cut')
        with d.lock:
            last_before = d.encoder[-1][1]
        time.sleep(CUT_S)
        during = goal_state(d.handle)
        restored_at = time.monotonic()
        link('restore')
        back = d.wait(lambda: d.encoder[-1][0] > restored_at, AFTER_CUT_S)
        back_at = d.encoder[-1][0] if back else None
        time.sleep(AFTER_CUT_S)
        report['cut'] = {'goal_sent': sent, 'cut_at': cut_at, 'restored_at': restored_at,
                         'last_stamp_before': last_before, 'encoder_back_after_s': back_at - restored_at if back else None,
                         'goal_state_during': during, 'goal_state_after': goal_state(d.handle),
                         'position_after': d.position(), 'relay': link('stats')}

        sent = d.goal(0.3)
        settled = d.wait(lambda: abs(d.position() - 0.3) < 0.03 and any(
            w >= sent and x == 0.3 for w, x in d.errors[-5:]), 60)
        report['recovery'] = {'new_goal_settled': settled, 'wall_s': time.monotonic() - sent,
                              'goal_state': goal_state(d.handle), 'position': d.position()}
        d.handle.cancel()
    finally:
        link.close()
        with open(out_path, 'w') as out:
            json.dump(report, out, indent=1)


# --- the report ----------------------------------------------------------------------------------------
def stop_after_cut(encoder, cut_at, restored_at):
    """How the servo stopped, from the robot's readings (wall, stamp, position, velocity) between 1 s
    before the cut and the link's return (``lab.stop_trace.stop_after_last_command``), or None."""
    from tutorial_controller.lab.stop_trace import stop_after_last_command
    return stop_after_last_command([r[1:] for r in encoder if cut_at - 1.0 <= r[0] <= restored_at])


def report(csv_path, json_path, command_timeout=0.2):
    encoder, commands = [], []
    for line in open(csv_path):
        fields = line.strip().split(',')
        if fields[0] == 'enc' and len(fields) == 5:
            encoder.append(tuple(float(f) for f in fields[1:]))
        elif fields[0] == 'cmd' and len(fields) == 4:
            commands.append(tuple(float(f) for f in fields[1:]))
    r = json.load(open(json_path))
    lines = []
    s = r.get('step')
    if s:
        lines.append('1 rad step across the link: rise (10-90 %%) %.2f s, overshoot %.1f %%, steady-state error '
                     '%.3f rad after %g s' % (s['rise_time'] or float('nan'), s['overshoot_pct'],
                                              s['steady_state_error'], STEP_HOLD))
    w = r.get('switches')
    if w:
        lines.append('goal switch (goal sent -> first /control/error with the new set-point, off-board): median '
                     '%.1f ms, p90 %.1f ms, max %.1f ms (%d of %d)' % (w['median_ms'], w['p90_ms'], w['max_ms'],
                                                                       w['answered'], w['count']))
    s = r.get('delay_loss')
    if s:
        lines.append('20 ms delay and 1 %% loss each way: rise %.2f s, overshoot %.1f %%, steady-state error %.3f rad '
                     '(relay: %s)' % (s['rise_time'] or float('nan'), s['overshoot_pct'], s['steady_state_error'],
                                      s['relay']))
    c = r.get('cut')
    if c:
        cut_at, restored_at = c['cut_at'], c['restored_at']
        during = [e for e in encoder if cut_at <= e[0] <= restored_at]
        lines.append('%g s cut mid-goal (link down %.2f s wall):' % (CUT_S, restored_at - cut_at))
        if len(during) > 1:
            stamps = [e[1] for e in during]
            arrivals = [e[0] for e in during]
            lines.append('  robot-local subscriber during the cut: %d readings, simulated time %.2f s in %.2f s wall '
                         '(pace %.2f), largest step between stamps %.3f s, longest wall gap %.3f s' % (
                             len(during), stamps[-1] - stamps[0], arrivals[-1] - arrivals[0],
                             (stamps[-1] - stamps[0]) / (arrivals[-1] - arrivals[0]),
                             max(b - a for a, b in zip(stamps, stamps[1:])),
                             max(b - a for a, b in zip(arrivals, arrivals[1:]))))
        else:
            lines.append('  robot-local subscriber during the cut: NO readings (the simulator blocked)')
        stop = stop_after_cut(encoder, cut_at, restored_at)
        if stop:
            plateau, speed, rest, position = stop
            lines.append('  servo: last command %.3f rad/s held from %.3f s, at rest from %.3f s: stopped %.3f s after '
                         'the last command (~command_timeout %g s), at %.3f rad' % (
                             speed, plateau, rest, rest - plateau, command_timeout, position))
        else:
            lines.append('  servo: NOT at rest after the cut began')
        last_cmd = [x for x in commands if x[0] < restored_at]
        first_back = [x for x in commands if x[0] >= restored_at]
        lines.append('  commands at the robot: the last one arrived %.3f s (wall) before the cut, the next one '
                     '%.2f s after the link returned' % (
                         (cut_at - last_cmd[-1][0]) if last_cmd else float('nan'),
                         (first_back[0][0] - restored_at) if first_back else float('nan')))
        lines.append('  off-board: encoder back %s after the link returned; goal during the cut %s, %s after it '
                     '(%s), position then %.3f rad; relay: %s' % (
                         '%.2f s' % c['encoder_back_after_s'] if c['encoder_back_after_s'] is not None else 'NOT',
                         c['goal_state_during'][0], '%g s' % AFTER_CUT_S, ': '.join(c['goal_state_after']),
                         c['position_after'], c['relay']))
    v = r.get('recovery')
    if v:
        lines.append('recovery: a new goal (0.3 rad) %s in %.2f s wall (%s)' % (
            'settled within 0.03 rad' if v['new_goal_settled'] else 'did NOT settle', v['wall_s'],
            ': '.join(v['goal_state'])))
    print('\n'.join(lines))
    ok = bool(c) and bool(stop_after_cut(encoder, c['cut_at'], c['restored_at'])) and bool(v) and v['new_goal_settled']
    return 0 if ok else 1


def main(argv):
    if len(argv) == 3 and argv[1] == 'record':
        record(argv[2])
        return 0
    if len(argv) == 4 and argv[1] == 'drive':
        drive(argv[2], argv[3])
        return 0
    if len(argv) in (4, 5) and argv[1] == 'report':
        return report(argv[2], argv[3], *(float(a) for a in argv[4:]))
    sys.stderr.write(__doc__)
    return 2


if __name__ == '__main__':
    sys.exit(main(sys.argv))
