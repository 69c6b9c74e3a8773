"""The servo's rclpy nodes: its simulator, the PID and fuzzy servers and their ``/cmd_pos`` clients."""
