"""The servo, pure: its PyBullet plant and simulation, the goal control every servo server runs, the PID's
and the fuzzy law's params. Its nodes are in ``ros1.servo`` (rospy) and ``ros2.servo`` (rclpy)."""
