#!/usr/bin/env python3
"""A goal-flood client for the flood rostests (a node, not a test): once ``/flood/go`` reaches the round
(1, 2, ...) it publishes ``~rate`` goals a second on ``~action``/goal for ``~duration`` wall seconds,
stamped with its own ROS clock plus ``~stamp_offset`` s (a client whose clock runs ahead, or behind), ids
``flood_support.flood_goal_id``, set-points alternating around 0; then it sets ``/flood/<node name>/sent``
to the number of goals sent, and waits for the next round."""
import time

import rospy
from actionlib_msgs.msg import GoalID

from flood_support import flood_goal_id
from tutorial_controller.msg import TutorialActionGoal


def main():
    rospy.init_node('goal_flood_client')
    rate = float(rospy.get_param('~rate', 50.0))
    duration = float(rospy.get_param('~duration', 10.0))
    offset = rospy.Duration.from_sec(float(rospy.get_param('~stamp_offset', 0.0)))
    action = rospy.get_param('~action', '/pid_control')
    name = rospy.get_name().strip('/').replace('/', '_')
    pub = rospy.Publisher(action + '/goal', TutorialActionGoal, queue_size=1000)
    flood_round = 1
    while not rospy.is_shutdown():
        while not rospy.is_shutdown() and int(rospy.get_param('/flood/go', 0)) < flood_round:
            time.sleep(0.05)   # the test's own patience: wall time
        sent, start = 0, time.monotonic()
        while not rospy.is_shutdown() and time.monotonic() - start < duration:
            stamp = rospy.get_rostime() + offset
            msg = TutorialActionGoal()
            msg.header.stamp = stamp
            msg.goal_id = GoalID(stamp=stamp, id=flood_goal_id(name, flood_round, sent))
            msg.goal.position = (0.2 + 0.001 * (sent % 100)) * (1 if sent % 2 else -1)
            pub.publish(msg)
            sent += 1
            time.sleep(max(0.0, start + sent / rate - time.monotonic()))
        rospy.set_param('/flood/%s/sent' % name, sent)
        flood_round += 1


if __name__ == '__main__':
    main()
