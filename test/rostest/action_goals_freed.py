#!/usr/bin/env python3
"""A finished goal is freed once it leaves the status list (the server's memory returns after a flood).

actionlib's StatusTracker and its HandleTrackerDeleter refer to each other, so each finished goal is a
cycle of about a dozen objects that only a full collection of the cyclic GC frees, and CPython runs those
rarely. Here the cyclic GC is off, 300 goals run through an ``actionlib.ActionServer`` whose status the
tuning bounds (``ros1.action_status.ActionStatus``, as every control server's) in this process, and the
trackers still alive are counted: those in the status list, no more."""
import gc
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib.status_tracker import StatusTracker
from actionlib_msgs.msg import GoalID

from rostest_support import wait_until
from tutorial_controller.msg import TutorialAction, TutorialActionGoal, TutorialResult
from tutorial_controller.ros1.action_status import STATUS_LIST_TIMEOUT, ActionStatus
from tutorial_controller.ros1.tuning import Tuning

GOALS = 300


class GoalsFreed(unittest.TestCase):
    def test_finished_goals_are_freed_without_the_cyclic_gc(self):
        done = []

        def on_goal(handle):
            handle.set_accepted('taken')
            handle.set_succeeded(TutorialResult(ok=True), 'done')
            done.append(handle.get_goal().position)
        server = actionlib.ActionServer('goals_freed', TutorialAction, on_goal, auto_start=False)
        server.start()
        status = ActionStatus(server, Tuning(True))
        status.start()
        pub = rospy.Publisher('goals_freed/goal', TutorialActionGoal, queue_size=GOALS)
        self.assertTrue(wait_until(lambda: pub.get_num_connections() > 0, 20))
        time.sleep(0.5)

        def send(n):
            msg = TutorialActionGoal()
            msg.header.stamp = rospy.get_rostime()
            msg.goal_id = GoalID(stamp=msg.header.stamp, id='goal-%d' % n)
            msg.goal.position = 0.001 * n
            pub.publish(msg)

        gc.collect()
        gc.disable()     # from here only reference counting frees
        try:
            for n in range(GOALS):
                send(n)
                time.sleep(0.002)
            self.assertTrue(wait_until(lambda: len(done) == GOALS, 20), len(done))
            time.sleep(STATUS_LIST_TIMEOUT + 0.5)   # every one of them is due to leave the status list
            send(GOALS)                             # its transitions publish the status: the list is pruned
            self.assertTrue(wait_until(lambda: len(done) == GOALS + 1, 10))
            time.sleep(0.2)
            status.beat(rospy.get_rostime().to_nsec())   # and one held back goes out
            listed = len(server.status_list)
            alive = sum(1 for o in gc.get_objects() if isinstance(o, StatusTracker))
        finally:
            gc.enable()
        print('%d goals: %d trackers alive, %d in the status list' % (GOALS + 1, alive, listed))
        self.assertLess(listed, 10, 'the status list was not pruned: the test did not test')
        self.assertLessEqual(alive, listed + 2)


if __name__ == '__main__':
    rospy.init_node('action_goals_freed_test')
    rostest.rosrun('tutorial_controller', 'action_goals_freed', GoalsFreed)
