"""The AIR-2 page's ROS 2 side (in the robot's namespace): the path on the unrolled tank as it grows, desired
against obtained body velocities, the motion mode and sequencer phase, the goals of air2_control. It may
send a cmd_vel goal within the server's speed limits, and cancel (STOP); the same page, panels and checks
as the ROS 1 side (``ros1.dashboard.air2_page``)."""
from nav_msgs.msg import Odometry
from tutorial_controller_interfaces.action import MotionControl

from tutorial_controller.air2.switcher import Switcher
from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.frames import FrameBuffer
from tutorial_controller.dashboard.model import UnrolledPath
from tutorial_controller.dashboard.panels import Feedback, Latest, Path
from tutorial_controller.dashboard.robot_page import Request, RobotPage, Subscription
from tutorial_controller.ros2.dashboard.links import ActionLink, HeldSubscriptions
from tutorial_controller.ros2.node import nanoseconds

# the server's values where it has none of its own (config/air2.yaml, config/air2_control.yaml)
DEFAULTS = {'linear_threshold': 0.002, 'angular_threshold': 0.005, 'max_linear_speed': 0.1,
            'max_angular_speed': 0.2, 'tank_radius': 7.5}


class Air2Page(RobotPage):
    page = 'air2.html'

    def __init__(self, node, settings, parameters):
        values = parameters.get(list(DEFAULTS))
        value = {name: float(DEFAULTS[name] if values.get(name) is None else values[name]) for name in DEFAULTS}
        self.switcher = Switcher(value['linear_threshold'], value['angular_threshold'], value['max_linear_speed'],
                                 value['max_angular_speed'])
        self.action = ActionLink(node, 'air2_control', MotionControl,
                                 lambda goal: [goal.x_dot, goal.y_dot, goal.theta_dot])
        self.path = UnrolledPath(value['tank_radius'])
        self.feedback = Latest()
        held = HeldSubscriptions(node, self.action.subscriptions + [
            Subscription('ground_truth/odom', Odometry, self._on_truth, 20),
            Subscription('air2_control/_action/feedback', MotionControl.Impl.FeedbackMessage, self._on_feedback, 5)],
            self.action.profiles)
        config = {'page': 'air2', 'controller': 'air2', 'action': self.action.name, 'server': node.resolve_topic_name(parameters.server),
                  'max_linear_speed': self.switcher.max_linear_speed,
                  'max_angular_speed': self.switcher.max_angular_speed,
                  'tank_radius': self.path.tank_radius}
        super(Air2Page, self).__init__(
            config, FrameBuffer(('x_dot', 'y_dot', 'theta_dot')),
            [Path(self.path), Feedback(self.feedback), self.action.panel()],
            {'goal': Request(self.goal, limit='goal', blocking=True), 'cancel': Request(self.action.cancel)}, held)

    def _on_truth(self, msg):
        twist, position = msg.twist.twist, msg.pose.pose.position
        self.samples.add((nanoseconds(msg.header.stamp) / 1e9, twist.linear.x, twist.linear.y, twist.angular.z))
        self.path.add(position.x, position.y, position.z)

    def _on_feedback(self, msg):
        fb = msg.feedback
        self.feedback.put({'mode': fb.mode, 'phase': fb.phase, 'xi_R': [fb.x_dot, fb.y_dot, fb.theta_dot]})

    def goal(self, request):
        x_dot, y_dot, theta_dot = validation.cmd_vel(request.get('x_dot'), request.get('y_dot'),
                                                     request.get('theta_dot'), self.switcher)
        self.action.send(MotionControl.Goal(x_dot=x_dot, y_dot=y_dot, theta_dot=theta_dot))
        return 'cmd_vel (%.4g m/s, %.4g m/s, %.4g rad/s) sent' % (x_dot, y_dot, theta_dot)
