"""The browser dashboard: node ``dashboard`` serves one page with the servo's or AIR-2's experiment at a
glance (live plots, goal states, step metrics, set-points, gains, a cmd_vel pad).

Pure modules (no rospy): ``frames`` (decimation of fast topics to what a browser draws), ``model`` (goal
log, step record, AIR-2 path), ``panels`` (what a page draws of each model), ``side`` (a page's side: what
it shows and may send), ``validation`` (what a page may send, checked against the server's own limits),
``access`` (the token). ROS meets them in ``links`` (subscriptions, action client, gains) and the two
sides, ``servo_side`` and ``air2_side``; the web server and the node are ``node``. The page itself is in
the package's web/.
"""
