#!/usr/bin/env python3
"""The rospy step waiter's wake-ups on a real 1 kHz /clock: a wake-up asked for just before the one the /clock receive
thread already waits for comes no later than that one.

Tuned, the server batches /clock with the socket's low-water mark: the receive thread wakes once per
control step, not once per message (``ros1.clock_feed``). Linux fixes a waiting read's target when the read
begins, and a mark lowered under it wakes the read only at the first multiple of the new mark past the
old one. So if the control thread set the mark for an earlier due time (a goal taken off the step grid
in a flood), a 9-message mark under a 10-message read would return after 18 messages: a step 8 ms late.
Only the receive thread sets the mark, after each batch.

Here this node is the control thread of an in-process step waiter (``clock_feed.step_waiter``) on servo_sim's /clock: it keeps a
10 ms step grid, and every few steps asks for a wake-up one /clock tick before the next grid step, the
moment the receive thread's read already waits for. Judged on ROS time (the clock message that woke
it), in the median of TRIALS, so a loaded machine that delays a wake-up now and then does not decide it."""
import unittest

import rospy
import rostest

from rostest_support import wait_until
from tutorial_controller.ros1.clock_feed import step_waiter
from tutorial_controller.ros1.tuning import Tuning
from tutorial_controller.ros1.node import use_realtime

PERIOD_NS = 10 * 1000 * 1000
TICK_NS = 1000 * 1000        # servo_sim's /clock period (clock_rate 1000)
TRIALS = 20
GRID_STEPS = 3               # steps on the grid before each trial: the receive thread is batching again


def now_ns():
    return rospy.get_rostime().to_nsec()


class StepClockWake(unittest.TestCase):
    def test_an_earlier_wake_up_is_not_delayed(self):
        clock = step_waiter(PERIOD_NS, Tuning(True), use_sim_time=True)
        self.assertTrue(wait_until(lambda: now_ns() > 0, 20), 'no /clock')
        use_realtime(10)     # as the servers run in the suite; without the right, normally scheduled
        due = now_ns() + PERIOD_NS
        late, on_grid = [], []
        for _ in range(TRIALS):
            for _ in range(GRID_STEPS):
                self.assertTrue(self._wait(clock, due), 'ROS time stopped')
                on_grid.append(now_ns() - due)
                due += PERIOD_NS
            # the receive thread's read now waits for `due`: ask for one tick before it
            early = due - TICK_NS
            self.assertTrue(self._wait(clock, early), 'ROS time stopped')
            late.append(now_ns() - early)
            due = max(due, now_ns()) + PERIOD_NS
        late.sort()
        on_grid.sort()
        median = late[len(late) // 2]
        print('a wake-up one tick before the awaited one: late by median %.1f ms, max %.1f ms (%d trials); '
              'grid steps: median %.1f ms, max %.1f ms' % (median / 1e6, late[-1] / 1e6, TRIALS,
                                                           on_grid[len(on_grid) // 2] / 1e6, on_grid[-1] / 1e6))
        # no later than the awaited grid step (one tick after it was asked for) and one tick of slack; a
        # mark lowered under the waiting read makes it nine ticks
        self.assertLessEqual(median, 2 * TICK_NS, late)

    @staticmethod
    def _wait(clock, due_ns, wall_timeout=2.0):
        clock.wait(due_ns, wall_timeout)
        return now_ns() >= due_ns


if __name__ == '__main__':
    rospy.init_node('step_clock_wake_test')
    rostest.rosrun('tutorial_controller', 'step_clock_wake', StepClockWake)
