"""rospy infrastructure and nothing else: the control-server base, the restartable action server, the
control loop, the topic-to-goal client, node start-up, synchronous publishers, and (in ``rospy_internals``)
every private rospy/actionlib attribute the package relies on. Imports no robot (servo/, air2/) and no lab/."""
