"""The rclpy adapter (ROS 2): node start-up, parameters from the ``Param`` specs, stamps, the simulators'
transport. Imports no rospy and no robot package; the robots' rclpy nodes (``servo.ros2_sim``,
``air2.ros2_sim``, ``air2.ros2_odometry``) build on it."""
