"""Everything on rospy (ROS 1): the control server on the goal lifecycle, its step clock and action status,
the topic-to-goal client, node start-up, the simulators' transport, (in ``tuning``) every use of rospy's and
actionlib's private internals, and the robots' nodes by robot (``servo``, ``air2``, ``dashboard``). Nothing
outside this folder and ``lab`` imports rospy or actionlib."""
