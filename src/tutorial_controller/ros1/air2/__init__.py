"""AIR-2's rospy nodes: its simulator, odometry, the scheduled fuzzy server (action ``air2_control``) and the
``cmd_vel`` client."""
