"""The rospy adapter and nothing else: the control server on the goal lifecycle, its step clock and action
status, the topic-to-goal client, node start-up, real-time scheduling, and (in ``tuning``) every use of
rospy's and actionlib's private internals. Imports no robot and nothing of ``lab``."""
