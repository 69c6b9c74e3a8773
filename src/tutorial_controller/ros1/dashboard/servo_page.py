"""The servo page's side: /control/error plotted, the goals of pid_control or fuzzy_control, the step
metrics of the current step and, for the PID, its gains through dynamic_reconfigure. It may send a goal
within the server's ``~position_limits``, cancel, and (PID) set kp/ki/kd within the server's ranges.
"""
import struct
import time

import rospy
from geometry_msgs.msg import Vector3

from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.frames import FRAME_RATE_HZ, BatchTimes, FrameBuffer
from tutorial_controller.dashboard.model import StepRecord
from tutorial_controller.dashboard.panels import Gains, StepFigures
from tutorial_controller.dashboard.robot_page import Request, RobotPage, Subscription
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal, TutorialAction, TutorialGoal
from tutorial_controller.ros1.dashboard.links import ActionLink, GainsLink, HeldSubscriptions
from tutorial_controller.ros1.servo.server import SERVO_PARAMS
from tutorial_controller.ros1.tuning import readers


ERROR_TOPIC = '/control/error'
VECTOR3 = struct.Struct('<3d')
VECTOR3_MESSAGE_BYTES = 4 + VECTOR3.size   # on the wire: a 4-byte length, then the three float64s
# Tuned, /control/error is read in batches: rospy's reader is woken once 4 messages wait, or 40 ms after
# it started waiting so that the last samples of a goal are not held back (the cost against reading every
# message is in docs/benchmarks.md).
ERROR_BATCH_MESSAGES = 4
ERROR_BATCH_TIMEOUT = 0.04


class ServoPage(RobotPage):
    """``action`` with its ``action_class`` and ``goal_class`` (a ``position`` goal); ``gains``: the
    server has kp/ki/kd through dynamic_reconfigure."""
    page = 'servo.html'

    def __init__(self, settings, server, tuning, action, action_class, goal_class, gains):
        default_limits = next(p.default for p in SERVO_PARAMS if p.name == 'position_limits')
        self.limits = tuple(float(v) for v in rospy.get_param(server + '/position_limits', default_limits))
        self._goal_class = goal_class
        self._tuning = tuning
        self.action = ActionLink(action, action_class, lambda goal: goal.position, tuning)
        self.step = StepRecord()
        # one /control/error per control step of the server: its rate times the samples of a batch
        rate = float(rospy.get_param(server + '/rate', 100.0))
        self.batch_times = BatchTimes(1.0 / rate if rate > 0 else 0.01)
        # tuned, read raw: three float64s, unpacked here rather than through a genpy message at 100 Hz
        error = (Subscription(ERROR_TOPIC, rospy.AnyMsg, self._on_raw_error, 50) if raw_reads(tuning)
                 else Subscription(ERROR_TOPIC, Vector3, self._on_error, 50))
        held = HeldSubscriptions(self.action.subscriptions + [error])
        panels = [self.action.panel(), StepFigures(self.step)]
        requests = {'goal': Request(self.goal, limit='goal'), 'cancel': Request(self.action.cancel)}
        if gains:
            self.gains = GainsLink(server)
            panels.append(Gains(self.gains))
            requests['gain'] = Request(self.gains.set, limit='gain change', blocking=True)
        config = {'page': 'servo', 'controller': settings['controller'], 'action': self.action.name,
                  'server': rospy.resolve_name(server), 'limits': self.limits, 'window': settings['window'],
                  'gains': gains}
        super(ServoPage, self).__init__(config, FrameBuffer(('setpoint', 'position', 'error')), panels, requests,
                                        held)

    def _on_raw_error(self, msg):
        raw = readers.raw_bytes(self._tuning, msg)
        if raw is not None:
            self._add(VECTOR3.unpack(raw))   # Vector3: setpoint, position, error

    def _on_error(self, msg):
        self._add((msg.x, msg.y, msg.z))

    def _add(self, values):
        # Vector3 has no stamp: when its batch came, in ROS time (the clock is read without building a
        # rospy.Time where ROS time is the wall clock)
        t = time.time() if rospy.rostime.is_wallclock() else rospy.get_rostime().to_sec()
        self._keep(self.batch_times.add(t, values, time.monotonic()))

    def _keep(self, samples):
        for sample in samples:
            self.samples.add(sample)
            self.step.add(sample[0], sample[1], sample[2])

    def before_frame(self, count):
        """The batch that is complete, and (at the first frame, then once a second: a reconnection makes
        a new socket) the batched reads."""
        self._keep(self.batch_times.flush(time.monotonic()))
        if count % int(FRAME_RATE_HZ) == 1:
            sub = self.held.subscriber(ERROR_TOPIC)
            if sub is not None:
                readers.receive_batch(self._tuning, sub, ERROR_BATCH_MESSAGES * VECTOR3_MESSAGE_BYTES,
                                      ERROR_BATCH_TIMEOUT)

    def goal(self, request):
        position = validation.setpoint(request.get('setpoint'), self.limits)
        self.action.send(self._goal_class(position=position))
        return 'goal %.4g rad sent' % position


def raw_reads(tuning):
    """Whether raw reads work here (tuning on, rospy's internals as expected): tried once on a message."""
    probe = rospy.AnyMsg()
    probe.deserialize(VECTOR3.pack(0.0, 0.0, 0.0))
    return readers.raw_bytes(tuning, probe) is not None


def pid(settings, server, tuning):
    """TutorialServer's page: action pid_control, gains through dynamic_reconfigure."""
    return ServoPage(settings, server, tuning, 'pid_control', TutorialAction, TutorialGoal, gains=True)


def fuzzy(settings, server, tuning):
    """FuzzyServer's page: action fuzzy_control."""
    return ServoPage(settings, server, tuning, 'fuzzy_control', FuzzyControlAction, FuzzyControlGoal, gains=False)
