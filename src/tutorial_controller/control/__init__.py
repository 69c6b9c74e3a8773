"""Pure control pieces shared by every server and middleware: sensor readings, step timing, liveness,
the settle check and the goal lifecycle (no rospy, no rclpy)."""
