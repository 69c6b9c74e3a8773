"""What the AIR-2 control rostests share: a probe in the robot's namespace that drives ``air2_control``
through a real action client and records the server's feedback, the encoders, the wheel commands and the
ground truth. Deadlines are wall-clock (the test's own patience); the data carries ROS time.
"""
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from rostest_support import STATE_NAMES, ActionProbe, wait_until
from tutorial_controller.air2.kinematics import STEER_JOINTS, WHEEL_JOINTS, WHEELS
from tutorial_controller.msg import MotionControlAction, MotionControlGoal

__all__ = ['Air2ControlProbe', 'STATE_NAMES', 'wait_until']


class Air2ControlProbe(ActionProbe):
    def __init__(self):
        super(Air2ControlProbe, self).__init__('air2_control', MotionControlAction)
        self.feedback = []    # (t, goal handle, feedback message)
        self.joints = []      # (t, steering [4], wheel speeds [4])
        self.truth = []       # (t, (x_dot, y_dot, theta_dot))
        self.heard = set()    # the server's sensor topics heard at least once
        self.wheel_commands = []   # (t, wheel index, value)
        rospy.Subscriber('joint_states', JointState, self._on_joints, queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber('ground_truth/odom', Odometry, self._on_truth, queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber('odom', Odometry, lambda m: self.heard.add('odom'), queue_size=1)
        rospy.Subscriber('imu', rospy.AnyMsg, lambda m: self.heard.add('imu'), queue_size=1)
        for i, wheel in enumerate(WHEELS):
            rospy.Subscriber('%s_wheel/command' % wheel, Float64, self._on_wheel_command, callback_args=i,
                             queue_size=1000, tcp_nodelay=True)

    def _now(self):
        return rospy.get_rostime().to_sec()

    def _on_joints(self, msg):
        index = {n: i for i, n in enumerate(msg.name)}
        steering = [msg.position[index[n]] for n in STEER_JOINTS]
        wheels = [msg.velocity[index[n]] for n in WHEEL_JOINTS]
        with self.lock:
            self.joints.append((msg.header.stamp.to_sec(), steering, wheels))

    def _on_truth(self, msg):
        tw = msg.twist.twist
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), (tw.linear.x, tw.linear.y, tw.angular.z)))

    def _on_wheel_command(self, msg, index):
        with self.lock:
            self.wheel_commands.append((self._now(), index, msg.data))

    def _on_feedback(self, handle, feedback):
        with self.lock:
            # actionlib wraps each callback's goal in a new ClientGoalHandle: compare with ==, not id()
            self.feedback.append((self._now(), handle, feedback))

    # --- set-up -------------------------------------------------------------------------------------
    def wait_ready(self, timeout=60.0):
        """The server is up and the sensors talk (odometry and IMU included: a goal before them aborts)."""
        return (self.client.wait_for_server(rospy.Duration(timeout)) and
                wait_until(lambda: self.latest('joints') and self.latest('truth') and
                           self.heard >= {'odom', 'imu'}, timeout) and self.hold(0.5))

    # --- goals --------------------------------------------------------------------------------------
    def send(self, x_dot, y_dot, theta_dot):
        return self._send_goal(MotionControlGoal(x_dot, y_dot, theta_dot), feedback_cb=self._on_feedback)

    def wait_phase(self, handle, phase, timeout):
        def seen():
            last = self.last_feedback(handle)
            return last is not None and last.phase == phase
        return wait_until(seen, timeout)

    def hold(self, seconds, timeout=120.0):
        """Waits ``seconds`` of ROS time (wall timeout as a guard)."""
        end = self._now() + seconds
        return wait_until(lambda: self._now() >= end, timeout)

    # --- records ------------------------------------------------------------------------------------
    def latest(self, series):
        with self.lock:
            data = getattr(self, series)
            return data[-1] if data else None

    def between(self, series, start, end):
        with self.lock:
            return [s for s in getattr(self, series) if start <= s[0] <= end]

    def last_feedback(self, handle):
        with self.lock:
            for _, owner, feedback in reversed(self.feedback):
                if owner == handle:
                    return feedback
        return None

    def feedback_of(self, handle):
        with self.lock:
            return [(t, f) for t, owner, f in self.feedback if owner == handle]

    def mean_truth(self, start, end):
        samples = [xi for _, xi in self.between('truth', start, end)]
        if not samples:
            return None
        return tuple(sum(s[k] for s in samples) / len(samples) for k in range(3))
