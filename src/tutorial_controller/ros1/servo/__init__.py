"""The servo's rospy nodes: its simulator, the generic servo action server, the PID and fuzzy servers on it,
and their ``/cmd_pos`` clients."""
