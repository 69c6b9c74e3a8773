#!/usr/bin/env python3
"""air2_control: preempted by a new goal in the middle of re-orienting the wheels, the server goes to
the newest goal's angles without ever driving the wheels while the steering is off, reaches that goal,
and a cancel stops the wheels (speed 0, held by the simulator)."""
import math
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from air2_control_support import STATE_NAMES, Air2ControlProbe, wait_until

ROLLING = 0.5      # rad/s: a wheel faster than this rolls (2.5 cm/s at the rim); a held wheel whose servo
                   # swings reads up to about 0.3 rad/s in the simulator (it scrubs round its contact)
STEERED = 0.1      # rad: a servo farther than this from its set-point is still swinging
STILL = 0.01       # m/s: the body counts as standing (a fifth of the goal speed)


class PreemptMidSteering(unittest.TestCase):
    def test_preempt_while_steering(self):
        probe = Air2ControlProbe()
        self.assertTrue(probe.wait_ready(), 'no server or no sensors')
        forward = probe.send(0.05, 0.0, 0.0)
        self.assertTrue(probe.wait_phase(forward, 'driving', 30), 'x_dot never drives')
        self.assertTrue(probe.hold(2.0))

        sideways = probe.send(0.0, 0.05, 0.0)        # every servo swings a quarter turn
        status, text, ok = probe.wait_terminal(forward)
        self.assertEqual(status, GoalStatus.PREEMPTED, STATE_NAMES.get(status))
        self.assertFalse(ok)
        self.assertIn('preempted by a new goal', text)
        self.assertTrue(probe.wait_phase(sideways, 'steering', 30), 'y_dot never starts steering')
        # mid-swing: the servos are between 0 and 90 degrees
        self.assertTrue(wait_until(lambda: any(0.1 < abs(b) < 1.45 for b in probe.latest('joints')[1]), 10),
                        'never caught the servos mid-swing: %r' % (probe.latest('joints'),))
        swing_seen = list(probe.latest('joints')[1])
        diagonal_at = rospy.get_rostime().to_sec()
        diagonal = probe.send(0.035, 0.035, 0.0)
        status, text, ok = probe.wait_terminal(sideways)
        self.assertEqual(status, GoalStatus.PREEMPTED, STATE_NAMES.get(status))
        self.assertIn('preempted by a new goal', text)
        self.assertTrue(probe.wait_phase(diagonal, 'driving', 30), 'x_dot + y_dot never drives')
        driving_at = next(t for t, f in probe.feedback_of(diagonal) if f.phase == 'driving')
        self.assertTrue(probe.hold(6.0))
        end = rospy.get_rostime().to_sec()

        # The new goal's first feedback: still not driving, wheel set-points 0 (the servos were swinging).
        first = probe.feedback_of(diagonal)[0][1]
        self.assertIn(first.phase, ('stopping', 'steering'), 'drove straight away from %r' % swing_seen)
        self.assertEqual(list(first.wheel_speeds), [0.0] * 4)
        # Until it drove, every step's wheel commands were 0 (the feedback carries each step's set-points;
        # the command topics' receive times can lag a step behind on a loaded machine) ...
        target = [math.pi / 4] * 4
        for t, f in probe.feedback_of(diagonal):
            if f.phase != 'driving':
                self.assertEqual(list(f.wheel_speeds), [0.0] * 4, 'wheels commanded %r at %.3f in %s' % (
                    list(f.wheel_speeds), t, f.phase))
        # ... the body stood still while the servos swung: until the server drove, or (by the simulator's own
        # stamps, as the body's) until the servos reached their angles, if that was first. Under load a
        # feedback stamp (its publishing time) can come after the body, moved by that step's commands, is seen moving.
        steered_at = next((t for t, steering, _ in probe.between('joints', diagonal_at, end)
                           if max(abs(b - a) for b, a in zip(steering, target)) <= STEERED), None)
        self.assertIsNotNone(steered_at, 'the servos never reached their angles')
        for t, xi in probe.between('truth', diagonal_at, min(driving_at, steered_at) - 0.011):
            self.assertLess(math.hypot(xi[0], xi[1]), STILL, 'the body moved at %r at %.3f while steering' % (xi, t))
        for t, steering, wheels in probe.between('joints', diagonal_at, end):
            off = max(abs(b - a) for b, a in zip(steering, target))
            rolling = max(abs(w) for w in wheels)
            if off > STEERED:
                # the server's set-points near that moment tell a servo passing through from a slow one
                commanded = [(round(ft, 3), f.phase, [round(a, 3) for a in f.steering_angles])
                             for ft, f in probe.feedback_of(diagonal) if abs(ft - t) < 0.2]
                self.assertLess(rolling, ROLLING, 'at %.3f a wheel rolled at %.3f rad/s with a servo %.3f rad '
                                'off its angle (steering %r); the server drove from %.3f; its set-points then: %r'
                                % (t, rolling, off, [round(b, 3) for b in steering], driving_at, commanded))
        # and the newest goal is reached
        mean = probe.mean_truth(end - 2.0, end)
        self.assertAlmostEqual(mean[0], 0.035, delta=0.05 * 0.035, msg='x_dot %r' % (mean,))
        self.assertAlmostEqual(mean[1], 0.035, delta=0.05 * 0.035, msg='y_dot %r' % (mean,))

        # A cancel preempts and stops the wheels.
        cancel_sent = rospy.get_rostime().to_sec()   # the server cannot stop the wheels before this
        diagonal.cancel()
        status, text, ok = probe.wait_terminal(diagonal)
        self.assertEqual(status, GoalStatus.PREEMPTED, STATE_NAMES.get(status))
        self.assertIn('canceled', text)
        cancelled = rospy.get_rostime().to_sec()   # when this test heard of it: late under load
        self.assertTrue(probe.hold(1.5))
        commands = probe.between('wheel_commands', cancel_sent, cancelled + 1.5)
        self.assertEqual({i for _, i, value in commands if value == 0.0}, {0, 1, 2, 3}, commands[:8])
        # a control step already under way when the cancel came may publish once; nothing after that
        late_commands = [c for c in commands if c[0] > cancelled + 0.05]
        self.assertTrue(all(value == 0.0 for _, _, value in late_commands), late_commands[:8])
        late = probe.between('joints', cancelled + 1.0, cancelled + 1.5)
        self.assertTrue(late)
        for t, steering, wheels in late:
            self.assertLess(max(abs(w) for w in wheels), ROLLING, 'still rolling at %.3f: %r' % (t, wheels))


if __name__ == '__main__':
    rospy.init_node('air2_control_preempt_test')
    rostest.rosrun('tutorial_controller', 'air2_control_preempt', PreemptMidSteering)
