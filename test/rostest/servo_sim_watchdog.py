#!/usr/bin/env python3
"""The robot-side command watchdog: TutorialServer killed with SIGKILL mid-goal in velocity mode (it cannot
send a last safe command) -> servo_sim stops the servo within ~command_timeout of the last command.

Judged on the simulator's own JointState stamps and velocities: while the PID commands, the speed changes
from one reading to the next; once the server is dead its last command holds the speed exactly (the
plateau), until the watchdog stops the servo. Without the watchdog the servo runs on into its end stop."""
import os
import signal
import unittest

import actionlib
import rospy
import rostest

from rostest_support import node_pid
from servo_sim_support import SimProbe, wait_until
from servo_test_support import ServoProbe
from tutorial_controller.lab.stop_trace import stop_after_last_command

GOAL = 1.5             # rad: PID speed about 1.5 * error, below its +-pi clamp, so it changes every step
KILL_AT = 0.3          # rad: kill the server once the servo is on its way
END_STOP = 3.5         # rad
ENCODER_PERIOD = 0.01  # s
AT_REST = 1e-3         # rad/s


class Watchdog(unittest.TestCase):
    def test_killed_server_servo_stops(self):
        timeout = rospy.get_param('/servo_sim/command_timeout')
        self.assertGreater(timeout, 0.0)
        sim = SimProbe(clock=False)
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        moving = lambda: (sim.last() or (0, 0, 0, [0]))[3][0] >= KILL_AT   # noqa: E731
        for attempt in range(1, 4):
            # a goal the server ended before the servo got going (on a starved machine: "encoder silent")
            # is not what this test is about: sent again, at most twice, and said so
            handle = probe.send(GOAL)
            wait_until(lambda: moving() or handle.get_comm_state() == actionlib.CommState.DONE, 30)
            if moving() or handle.get_comm_state() != actionlib.CommState.DONE:
                break
            print('attempt %d: the goal ended before the servo moved: %s' % (attempt, handle.get_goal_status_text()))
        self.assertTrue(moving(), 'the servo did not start moving: %s' % handle.get_goal_status_text())
        os.kill(node_pid('/TutorialServer'), signal.SIGKILL)
        killed_at = sim.last()[1]
        # two simulated seconds after the kill: long enough for the end stop, had nothing stopped it
        self.assertTrue(sim.wait_stamp(killed_at + 2.0, 60))
        with sim.lock:
            readings = [(stamp, p[0], v[0]) for _, stamp, _, p, v in sim.encoder if stamp >= killed_at - 1.0]
        found = stop_after_last_command(readings, at_rest=AT_REST)
        self.assertIsNotNone(found, 'the servo is not at rest 2 s after the kill: %r' % (readings[-3:],))
        plateau, speed, stopped, _ = found
        final = readings[-1][1]
        print('last command held %.3f rad/s from %.3f s; at rest from %.3f s: %.3f s after the last command '
              '(command_timeout %g s); at rest at %.3f rad' % (speed, plateau, stopped, stopped - plateau,
                                                               timeout, final))
        self.assertGreater(speed, 0.5, 'the plateau is no moving command')
        # the last command reached the servo within one encoder period before the plateau's first reading
        self.assertLessEqual(stopped - plateau, timeout + 2 * ENCODER_PERIOD + 0.005)
        self.assertGreaterEqual(stopped - plateau, timeout - ENCODER_PERIOD - 0.005)
        self.assertLess(final, END_STOP - 1.0)
        self.assertLess(max(abs(r[2]) for r in readings if r[0] >= stopped), AT_REST)


if __name__ == '__main__':
    rospy.init_node('servo_sim_watchdog_test')
    rostest.rosrun('tutorial_controller', 'servo_sim_watchdog', Watchdog)
