"""What a node's process needs whatever its middleware (no rospy, no rclpy): the bounded exit after a stop
signal."""
