"""The AIR-2 page's side (in the robot's namespace): the path on the unrolled tank as it grows, desired
against obtained body velocities, the motion mode and sequencer phase, the goals of air2_control. It
may send a cmd_vel goal within the server's speed limits, and cancel (STOP).
"""
import rospy
from nav_msgs.msg import Odometry

from tutorial_controller.air2.switcher import Switcher
from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.frames import FrameBuffer
from tutorial_controller.dashboard.model import UnrolledPath
from tutorial_controller.dashboard.panels import Feedback, Latest, Path
from tutorial_controller.dashboard.robot_page import Request, RobotPage, Subscription
from tutorial_controller.msg import MotionControlAction, MotionControlActionFeedback, MotionControlGoal
from tutorial_controller.ros1.dashboard.links import ActionLink, HeldSubscriptions


class Air2Page(RobotPage):
    page = 'air2.html'

    def __init__(self, settings, server, tuning):
        def server_param(name, default):
            return rospy.get_param(server + '/' + name, default)
        # the server's defaults where its launch sets nothing (ros1.air2.server.SERVER_PARAMS, config/air2.yaml)
        self.switcher = Switcher(server_param('linear_threshold', 0.002), server_param('angular_threshold', 0.005),
                                 server_param('max_linear_speed', 0.1), server_param('max_angular_speed', 0.2))
        self.action = ActionLink('air2_control', MotionControlAction,
                                 lambda goal: [goal.x_dot, goal.y_dot, goal.theta_dot], tuning)
        self.path = UnrolledPath(float(server_param('tank_radius', 7.5)))
        self.feedback = Latest()
        held = HeldSubscriptions(self.action.subscriptions + [
            Subscription('ground_truth/odom', Odometry, self._on_truth, 20),
            Subscription('air2_control/feedback', MotionControlActionFeedback, self._on_feedback, 5)])
        config = {'page': 'air2', 'controller': 'air2', 'action': self.action.name,
                  'server': rospy.resolve_name(server),
                  'max_linear_speed': self.switcher.max_linear_speed,
                  'max_angular_speed': self.switcher.max_angular_speed,
                  'tank_radius': self.path.tank_radius}
        super(Air2Page, self).__init__(
            config, FrameBuffer(('x_dot', 'y_dot', 'theta_dot')),
            [Path(self.path), Feedback(self.feedback), self.action.panel()],
            {'goal': Request(self.goal, limit='goal'), 'cancel': Request(self.action.cancel)}, held)

    def _on_truth(self, msg):
        twist, position = msg.twist.twist, msg.pose.pose.position
        self.samples.add((msg.header.stamp.to_sec(), twist.linear.x, twist.linear.y, twist.angular.z))
        self.path.add(position.x, position.y, position.z)

    def _on_feedback(self, msg):
        fb = msg.feedback
        self.feedback.put({'mode': fb.mode, 'phase': fb.phase, 'xi_R': [fb.x_dot, fb.y_dot, fb.theta_dot]})

    def goal(self, request):
        x_dot, y_dot, theta_dot = validation.cmd_vel(request.get('x_dot'), request.get('y_dot'),
                                                     request.get('theta_dot'), self.switcher)
        self.action.send(MotionControlGoal(x_dot=x_dot, y_dot=y_dot, theta_dot=theta_dot))
        return 'cmd_vel (%.4g m/s, %.4g m/s, %.4g rad/s) sent' % (x_dot, y_dot, theta_dot)
