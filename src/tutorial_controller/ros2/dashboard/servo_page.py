"""The servo page's ROS 2 side: /control/error plotted, the goals of pid_control or fuzzy_control, the step
metrics of the current step and, for the PID, its gains as the server's parameters. It may send a goal
within the server's ``position_limits``, cancel, and (PID) set kp/ki/kd within their specs' ranges; the
same page, panels and checks as the ROS 1 side (``ros1.dashboard.servo_page``)."""
from geometry_msgs.msg import Vector3
from tutorial_controller_interfaces.action import FuzzyControl, Tutorial

from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.frames import FrameBuffer
from tutorial_controller.dashboard.model import StepRecord
from tutorial_controller.dashboard.panels import Gains, StepFigures
from tutorial_controller.dashboard.robot_page import Request, RobotPage, Subscription
from tutorial_controller.ros2.dashboard.links import ActionLink, GainsLink, HeldSubscriptions

ERROR_TOPIC = '/control/error'


class ServoPage(RobotPage):
    """``action`` of ``action_type`` (a ``position`` goal); ``gains``: the server has kp/ki/kd as live
    parameters. ``parameters``: the server's ``ServerParameters`` (its limits, read once, up)."""
    page = 'servo.html'

    def __init__(self, node, settings, parameters, action, action_type, gains):
        self.node = node
        self.limits = tuple(float(v) for v in parameters.get(['position_limits'])['position_limits'])
        self._action_type = action_type
        self.action = ActionLink(node, action, action_type, lambda goal: goal.position)
        self.step = StepRecord()
        self._clock = node.get_clock()
        error = Subscription(ERROR_TOPIC, Vector3, self._on_error, 50)
        held = HeldSubscriptions(node, self.action.subscriptions + [error], self.action.profiles)
        panels = [self.action.panel(), StepFigures(self.step)]
        # a goal waits on the server's answer (a service): off the web server's loop
        requests = {'goal': Request(self.goal, limit='goal', blocking=True), 'cancel': Request(self.action.cancel)}
        if gains:
            self.gains = GainsLink(node, parameters.server)
            panels.append(Gains(self.gains))
            requests['gain'] = Request(self.gains.set, limit='gain change', blocking=True)
        config = {'page': 'servo', 'controller': settings['controller'], 'action': self.action.name,
                  'server': node.resolve_topic_name(parameters.server), 'limits': self.limits, 'window': settings['window'],
                  'gains': gains, 'gains_via': 'its ROS 2 parameters'}
        super(ServoPage, self).__init__(config, FrameBuffer(('setpoint', 'position', 'error')), panels, requests,
                                        held)

    def _on_error(self, msg):
        # Vector3 has no stamp: its arrival in ROS time (the simulator's /clock under use_sim_time)
        t = self._clock.now().nanoseconds / 1e9
        self.samples.add((t, msg.x, msg.y, msg.z))
        self.step.add(t, msg.x, msg.y)

    def goal(self, request):
        position = validation.setpoint(request.get('setpoint'), self.limits)
        self.action.send(self._action_type.Goal(position=position))
        return 'goal %.4g rad sent' % position


def pid(node, settings, parameters):
    """TutorialServer's page: action pid_control, gains as its parameters."""
    return ServoPage(node, settings, parameters, 'pid_control', Tutorial, gains=True)


def fuzzy(node, settings, parameters):
    """FuzzyServer's page: action fuzzy_control."""
    return ServoPage(node, settings, parameters, 'fuzzy_control', FuzzyControl, gains=False)
