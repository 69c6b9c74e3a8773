"""Everything on rclpy (ROS 2): node start-up, parameters from the ``Param`` specs, the control server on the
goal lifecycle, its step clock, the simulators' transport, the launcher, and the robots' nodes by robot
(``servo``, ``air2``). Nothing outside this folder and ``lab`` imports rclpy."""
