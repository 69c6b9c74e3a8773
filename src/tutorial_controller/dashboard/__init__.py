"""The browser dashboard: node ``dashboard`` serves one page with the servo's or AIR-2's experiment at a
glance (live plots, goal states, step metrics, set-points, gains, a cmd_vel pad).

Pure modules (no rospy, no rclpy): ``frames`` (decimation of fast topics to what a browser draws), ``model`` (goal
log, step record, AIR-2 path), ``panels`` (what a page draws of each model), ``side`` (a page's side: what
it shows and may send), ``validation`` (what a page may send, checked against the server's own limits),
``access`` (the token and the origin rule), and ``server`` (the tornado web server both flavours run). Their
rospy side is ``ros1.dashboard`` (``links``: subscriptions, action client, gains through
dynamic_reconfigure; the sides ``servo_page`` and ``air2_page``; ``node``), their rclpy side
``ros2.dashboard`` (the same parts on ROS 2). The page itself is in the package's web/.
"""
