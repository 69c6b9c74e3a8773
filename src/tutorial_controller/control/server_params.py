"""The params every control server reads, whatever its middleware (the rospy adapter adds its transport
tuning's): the control rate, the wall-clock liveness timeout, real-time scheduling."""
from tutorial_controller.params import Param, positive, within
from tutorial_controller.params import priority_param

RATE_MIN, RATE_MAX = 1.0, 1000.0   # Hz: below, one step a second is no control; above, the loop cannot keep up

SERVER_PARAMS = [
    Param('rate', 100.0, float, within(RATE_MIN, RATE_MAX), 'control rate, Hz (ROS time)'),
    Param('liveness_timeout', 2.0, float, positive, 'wall s without ROS time or sensor progress that abort a goal'),
    priority_param("the server's"),
]
