"""The browser dashboard (issue 12): node ``dashboard`` serves one page on localhost with the servo's or
AIR-2's experiment at a glance (live plots, goal states, step metrics, set-points, gains, a cmd_vel pad).

Pure modules (no rospy): ``frames`` (decimation of fast topics to what a browser draws), ``validation``
(what the page may send, checked against the server's own limits), ``model`` (goal log, step record,
AIR-2 path). ROS and the web server meet in ``node`` only; the page itself is in the package's web/.
"""
