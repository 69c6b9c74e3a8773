"""What a robot's controller supplies to the goal lifecycle (``control.lifecycle``), pure: no middleware.

A controller holds its sensors' latest ``readings`` (``control.readings.Readings``; the middleware's
subscribers ``put`` into them, and the server hands them to the lifecycle) and four hooks, the three of
ros_control's ``ControllerBase`` plus the goal check. The lifecycle calls them, always from one thread:

``validate(goal)``
    Why the goal cannot be run (a sentence), or None. Pure: it reads the goal and the node's settings only
    and changes nothing, so a middleware may also call it on another thread (rclpy's goal callback, to
    REJECT a bad goal before it is accepted).
``starting(goal, measurement, restarted)``
    The goal starts from ``measurement``; ``restarted``: the first goal since ROS time jumped back (a
    simulator restart): the old world's state (an integral) must not carry over.
``update(goal, now, measurement, dt)``
    One control step at ``now`` (ROS s), ``dt`` s after the last one (0.0 at the goal's first step):
    returns a ``lifecycle.Step`` (the command to send, the feedback, and an outcome to end the goal).
``stopping()``
    The command that leaves the actuator safe (None: there is none to send).

``measure(now)`` is the base's: the values of every sensor in ``readings`` order when each is fit to
control with (``Readings.fresh`` with ``sensor_timeout``), else why not. ``clock()`` gives ROS time now (s);
read after the readings, it tells a reading that came in meanwhile from one from before a jump.
"""


class Controller(object):
    failure_text = 'control law failed'

    def __init__(self, readings, sensor_timeout, clock):
        self.readings = readings
        self.sensor_timeout = sensor_timeout
        self._clock = clock

    def measure(self, now):
        """(values of the sensors, None), or (None, why they are not fit to control with)."""
        return self.readings.fresh(now, self.sensor_timeout, clock=self._clock)

    def validate(self, goal):
        raise NotImplementedError

    def starting(self, goal, measurement, restarted):
        raise NotImplementedError

    def update(self, goal, now, measurement, dt):
        raise NotImplementedError

    def stopping(self):
        raise NotImplementedError
