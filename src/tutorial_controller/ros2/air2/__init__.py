"""AIR-2's rclpy nodes: its simulator, odometry, the scheduled fuzzy server and the ``cmd_vel`` client."""
