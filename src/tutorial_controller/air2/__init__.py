"""AIR-2, the chapter's climbing robot with four steerable magnetic wheels, on a spherical LPG tank.

Pure modules: ``kinematics`` (cross-layout inverse and forward kinematics), ``adhesion`` (the magnetic
attraction law), ``plant`` (the PyBullet world). ROS glue: ``sim_node``, ``odometry_node``.
"""
