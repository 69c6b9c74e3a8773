#!/usr/bin/env python3
"""A kp change early in a move leaves no lasting offset and makes no bump.

The goal -0.5 runs twice from the same start (the servo at 0, the integral at 0): once on the chapter's
gains, then, after a simulator restart (a new world: the server's integral starts from zero), with kp
1.5 -> 2.25 set 0.33 s into the move (in another new world if it landed too late to be the case).
Absorbing ``dkp * e`` into the integral (ki 0.1) would leave it holding an offset that the slow integral
takes tens of seconds to unwind: the servo creeps. Required: 4 s after the change the error is no larger
than the unchanged run's at the same time into the move, plus 0.02 rad; and no command step around the
change exceeds pid_reconfigure's bound. Times are the server's own: its feedback stamps and the stamp of
its log line that reports the new gains.
"""
import time
import unittest

import rosnode
import rospy
import rostest
from dynamic_reconfigure.client import Client

from rostest_support import LogWatch
from servo_test_support import ServoProbe, goal_id, wait_until
from tutorial_controller.pid import CHAPTER_GAINS

GOAL = -0.5
NEW_KP = 2.25
CHANGE_AFTER = 0.33   # s of ROS time into the move
# the case: the error at the change still this large (until about 0.6 s into the move), where absorbing
# dkp * e into the integral leaves an offset beyond the tolerance 4 s later (0.047 rad and more)
LARGE_ERROR = 0.2     # rad
LOOK_AFTER = 4.0      # s after the change
RUN_FOR = 4.8         # s of each move: past the latest change that is the case, plus LOOK_AFTER
TOLERANCE = 0.02      # rad
ATTEMPTS = 3          # a change this process made too late (a loaded machine) is tried again, in a new world


class GainTransfer(unittest.TestCase):
    def run_goal(self, probe, until, on_step=None):
        """Sends the goal; returns its steps [(server's s into the move, position, command)] once the
        server's steps reach ``until`` s into the move. ``on_step(start)`` runs once the first step is in."""
        sent = time.monotonic()
        handle = probe.send(GOAL)
        self.assertTrue(probe.wait_active(handle))
        key = goal_id(handle)

        def steps():
            with probe.lock:
                return [s for s in probe.steps if s[0] == key]
        self.assertTrue(wait_until(steps, 10), 'no step of the goal')
        start = steps()[0][1]
        if on_step is not None:
            on_step(start)
        self.assertTrue(wait_until(lambda: steps()[-1][1] >= start + until, 60),
                        'the server never ran %.1f s into the move' % until)
        # every step publishes its command before its feedback: the goal's commands pair with its steps
        self.assertTrue(wait_until(lambda: len(probe.commands_since(sent)) >= len(steps()), 5))
        ours, commands = steps(), probe.commands_since(sent)
        probe.cancel_all()
        self.assertIsNotNone(probe.ended_at(handle))
        return [(s[1] - start, s[2], c[2]) for s, c in zip(ours, commands)], start

    @staticmethod
    def error_at(run, t):
        return GOAL - min(run, key=lambda s: abs(s[0] - t))[1]

    def restarted(self, probe):
        """Kills the simulator; roslaunch respawns it: its clock from 0, the servo at 0, and the server
        starts its integral from zero."""
        before = rospy.get_rostime().to_sec()
        rosnode.kill_nodes(['/servo_sim'])
        self.assertTrue(wait_until(lambda: 0 < rospy.get_rostime().to_sec() < before, 30), 'time never jumped back')
        self.assertTrue(probe.wait_for_encoder(), 'no reading of the new simulator reached the server')

    def test_kp_change_early_in_a_move(self):
        probe, log = ServoProbe(), LogWatch()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        self.assertTrue(log.wait_connected('/TutorialServer'))
        reconfigure = Client('/TutorialServer', timeout=30)
        self.assertEqual(reconfigure.get_configuration(timeout=10)['kp'], CHAPTER_GAINS['kp'])

        unchanged, _ = self.run_goal(probe, RUN_FOR)

        def change(start):
            self.assertTrue(wait_until(lambda: rospy.get_rostime().to_sec() >= start + CHANGE_AFTER, 10))
            self.assertEqual(reconfigure.update_configuration({'kp': NEW_KP})['kp'], NEW_KP)
        for attempt in range(1, ATTEMPTS + 1):
            self.restarted(probe)
            said = len(log.said('/TutorialServer', 'gains kp %.4g' % NEW_KP))
            changed, start = self.run_goal(probe, RUN_FOR, change)
            self.assertTrue(wait_until(lambda: len(log.said('/TutorialServer', 'gains kp %.4g' % NEW_KP)) > said, 10),
                            'the server never said it took kp %g' % NEW_KP)
            change_at = log.said('/TutorialServer', 'gains kp %.4g' % NEW_KP)[said][3] - start
            error_at_change = self.error_at([s for s in changed if s[0] <= change_at], change_at)
            if abs(error_at_change) >= LARGE_ERROR and change_at + LOOK_AFTER <= RUN_FOR - 0.05:
                break
            print('attempt %d: the change landed %.3f s into the move (error %.4f), too late to be the case' % (
                attempt, change_at, error_at_change))
            self.assertEqual(reconfigure.update_configuration({'kp': CHAPTER_GAINS['kp']})['kp'], CHAPTER_GAINS['kp'])
        self.assertGreaterEqual(abs(error_at_change), LARGE_ERROR, 'no change landed early enough in %d moves' % ATTEMPTS)

        around = [s for s in changed if change_at - 0.1 <= s[0] <= change_at + 0.1]
        jumps = [(abs(b[2] - a[2]), b[0] - a[0]) for a, b in zip(around, around[1:])]
        bound = max(0.1, 0.5 * (NEW_KP - CHAPTER_GAINS['kp']) * abs(error_at_change))
        bump, bump_dt = max(jumps)
        late, base = self.error_at(changed, change_at + LOOK_AFTER), self.error_at(unchanged, change_at + LOOK_AFTER)
        print('change %.3f s into the move at error %.4f; largest command step around it %.4f (over %.3f s; '
              'bound %.3f); error %.1f s later %.4f, unchanged run %.4f' % (
                  change_at, error_at_change, bump, bump_dt, bound, LOOK_AFTER, late, base))
        self.assertGreater(len(around), 10, around)
        self.assertLess(bump, bound, 'a bump at the gain change: %r' % jumps)
        self.assertLessEqual(abs(late), abs(base) + TOLERANCE,
                             'error %.4f %.1f s after the change, %.4f without it' % (late, LOOK_AFTER, base))

if __name__ == '__main__':
    rospy.init_node('pid_gain_transfer_test')
    rostest.rosrun('tutorial_controller', 'pid_gain_transfer', GainTransfer)
