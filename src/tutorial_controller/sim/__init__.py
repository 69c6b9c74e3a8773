"""Pure pieces of the simulators: the simulated clock and the command watchdog (no rospy, no rclpy)."""
