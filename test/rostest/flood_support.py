"""What the goal-flood rostests share: a recorder of the server's results and per-step feedback (the
server's own stamps), the flood's start and end, the figures judged on them, and a meter of the CPU time
the hypervisor took from this virtual machine (``StealMeter``)."""
import bisect
import threading
import time

import rospy

from rostest_support import wait_until
from tutorial_controller.msg import TutorialActionFeedback, TutorialActionGoal, TutorialActionResult

PERIOD = 0.01   # s: the server's 100 Hz


def flood_goal_id(client, flood_round, n):
    """The id of goal ``n`` of a flood client (``goal_flood_client``) in round ``flood_round``."""
    return '%s-%d' % (client, n) if flood_round == 1 else '%s-r%d-%d' % (client, flood_round, n)


class FloodRecorder(object):
    def __init__(self, action='/pid_control'):
        self.lock = threading.Lock()
        self.results = {}    # goal id -> (status, text)
        self.feedback = []   # (server stamp s, goal id, wall arrival s: time.monotonic)
        # synchronous: a goal has left this node when send returns (a queued publisher's writer thread, run
        # late by a starved test, can send it many periods after its stamp)
        from tutorial_controller.ros1.tuning import Tuning, publisher
        self.goal_pub = publisher(Tuning(True), action + '/goal', TutorialActionGoal)
        self.last_send_s = 0.0   # wall s the last send took, from reading the stamp to the goal's leaving
        rospy.Subscriber(action + '/result', TutorialActionResult, self._on_result, queue_size=100000)
        rospy.Subscriber(action + '/feedback', TutorialActionFeedback, self._on_feedback, queue_size=100000)
        from rosgraph_msgs.msg import Clock
        self._clock = []     # (wall arrival s: time.monotonic, /clock s) of each /clock message
        rospy.Subscriber('/clock', Clock, self._on_clock, queue_size=100000)

    def _on_clock(self, msg):
        self._clock.append((time.monotonic(), msg.clock.to_sec()))
        if len(self._clock) > 20000:
            del self._clock[:10000]

    def ros_time_at(self, wall, window=2.0):
        """The ROS time at wall time ``wall`` (time.monotonic) as the simulator's /clock dates it: the
        /clock message of the last ``window`` s that reached this node soonest after the simulator sent it
        (the least of wall arrival - clock) gives the offset. Each arrival comes after its sending, so the
        estimate is never later than the true ROS time (at rtf 1): a take-over measured from it is never
        shorter than the true one. rospy.get_rostime() is the newest /clock this node's subscriber thread
        has taken, which a starved test process takes late."""
        samples = [(w, c) for w, c in list(self._clock) if wall - window <= w <= wall]
        return wall - min(w - c for w, c in samples) if samples else rospy.get_rostime().to_sec()

    def _on_result(self, msg):
        with self.lock:
            self.results[msg.status.goal_id.id] = (msg.status.status, msg.status.text)

    def _on_feedback(self, msg):
        with self.lock:
            self.feedback.append((msg.header.stamp.to_sec(), msg.status.goal_id.id, time.monotonic()))

    def send(self, goal_id, position, offset=0.0):
        """A goal published as any client does, stamped with this node's clock (+ offset); its stamp (s)."""
        from actionlib_msgs.msg import GoalID
        start = time.monotonic()
        stamp = rospy.get_rostime() + rospy.Duration.from_sec(offset)
        msg = TutorialActionGoal()
        msg.header.stamp = stamp
        msg.goal_id = GoalID(stamp=stamp, id=goal_id)
        msg.goal.position = position
        self.goal_pub.publish(msg)
        self.last_send_s = time.monotonic() - start
        self.last_send_wall = start
        return stamp.to_sec()

    def run_flood(self, clients, timeout, flood_round=1):
        """Starts round ``flood_round`` of the flood clients (``/flood/go``) and waits for each to report;
        (sent per client, ROS time span of the flood as this node saw it)."""
        for c in clients:
            if rospy.has_param('/flood/%s/sent' % c):
                rospy.delete_param('/flood/%s/sent' % c)
        start = rospy.get_rostime().to_sec()
        rospy.set_param('/flood/go', flood_round)
        sent = {}
        wait_until(lambda: all(rospy.has_param('/flood/%s/sent' % c) for c in clients), timeout, poll=0.1)
        for c in clients:
            sent[c] = rospy.get_param('/flood/%s/sent' % c, None)
        return sent, (start, rospy.get_rostime().to_sec())

    def unfinished(self, clients, sent, flood_round=1):
        with self.lock:
            ids = [flood_goal_id(c, flood_round, n) for c in clients for n in range(sent[c] or 0)]
            return [goal_id for goal_id in ids if goal_id not in self.results]

    def _steps(self, span):
        """(server stamp, wall arrival) of the per-step feedback within the ROS-time span, in stamp order."""
        with self.lock:
            return sorted((t, wall) for t, _, wall in self.feedback if span[0] <= t <= span[1])

    def _stamps(self, span):
        return [t for t, _ in self._steps(span)]

    def step_figures(self, span):
        """Over the ROS-time span: the steps of the control grid run, as a share of the periods in it,
        and the largest gap between steps, from the server's stamps on its per-step feedback (a goal's
        first step, run at its arrival between two grid steps, is not counted as one of them)."""
        stamps = self._stamps(span)
        grid = stamps[:1]
        for t in stamps[1:]:
            if t - grid[-1] >= 0.5 * PERIOD:
                grid.append(t)
        gaps = [b - a for a, b in zip(stamps, stamps[1:])]
        return len(grid) / ((span[1] - span[0]) / PERIOD), (max(gaps) if gaps else None), len(stamps)

    def missed_by_gaps(self, span):
        """The steps missed as the gaps between the server's step stamps tell it: round(gap / period) - 1
        for each gap over 1.5 periods (a count that a goal starting its own grid between two steps does
        not lower, unlike ``step_figures``' share); and the periods of the span."""
        return sum(missed for missed, _, _, _ in self.missed_in_gaps(span)), (span[1] - span[0]) / PERIOD

    def missed_in_gaps(self, span):
        """Each gap of over 1.5 periods between the server's step stamps within the span, as (steps
        missed in it: round(gap / period) - 1, gap s, wall arrival of the step before it, of the one after)."""
        return [(int(round(gap / PERIOD)) - 1, gap, wall0, wall1)
                for gap, wall0, wall1 in self.gaps_over(span, 1.5 * PERIOD)]

    def first_feedback(self, goal_id):
        with self.lock:
            return next((t for t, g, _ in self.feedback if g == goal_id), None)

    def gaps_over(self, span, bound):
        """The gaps between the server's step stamps within the span longer than ``bound`` s, each as
        (gap s, wall arrival of the step before it, wall arrival of the step after it)."""
        steps = self._steps(span)
        return [(b[0] - a[0], a[1], b[1]) for a, b in zip(steps, steps[1:]) if b[0] - a[0] > bound]


class StealMeter(object):
    """Samples each CPU's steal time (``/proc/stat``: time the hypervisor ran something else while this
    virtual machine's CPU was ready to run) every ``interval`` wall s, in a thread of its own, from
    ``start()`` to ``stop()``. A gap in the control loop that the machine had no CPU for is no fault of the
    server: on a loaded virtual machine the hypervisor can take a CPU away for a whole sample (100 ms of
    steal in one 0.1 s sample), and the server's steps then show a gap as long.
    ``most_stolen(wall0, wall1)``: the most steal (s) any one CPU had within that wall window; on a machine
    without steal (bare metal) always 0."""

    def __init__(self, interval=0.005, path='/proc/stat'):
        import os
        self.interval, self._path = interval, path
        self.tick = 1.0 / os.sysconf('SC_CLK_TCK')   # s: the resolution of the kernel's CPU times
        self._samples = []   # (wall s, [steal ticks per CPU])
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='steal_meter')
        self._thread.daemon = True

    def _read(self):
        with open(self._path) as f:
            return [int(line.split()[8]) for line in f if line.startswith('cpu') and line[3].isdigit()]

    def _run(self):
        while not self._stop.is_set():
            self._samples.append((time.monotonic(), self._read()))
            self._stop.wait(self.interval)

    def start(self):
        self._thread.start()
        return self

    def stop(self):
        self._stop.set()
        self._thread.join(2.0)

    def most_stolen(self, wall0, wall1):
        samples = list(self._samples)
        if len(samples) < 2:
            return 0.0
        walls = [w for w, _ in samples]
        first = samples[max(0, bisect.bisect_right(walls, wall0) - 1)][1]
        last = samples[min(len(samples) - 1, bisect.bisect_left(walls, wall1))][1]
        return max(b - a for a, b in zip(first, last)) * self.tick


def server_rss(node):
    """Resident set size (bytes) of a node's process, asked through its XML-RPC getPid."""
    import xmlrpc.client
    import psutil
    import rosgraph
    uri = rosgraph.Master(rospy.get_name()).lookupNode(node)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())
    return psutil.Process(pid).memory_info().rss
