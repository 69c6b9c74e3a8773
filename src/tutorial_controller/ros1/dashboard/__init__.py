"""The browser dashboard's rospy side: the node (web server and WebSocket), its links to the ROS graph
(subscriptions, action client, gains) and the servo's and AIR-2's sides. The models it serves are the pure
``tutorial_controller.dashboard``'s."""
