#!/usr/bin/env python3
"""AIR-2 held on the vertical wall: attached with adhesion, falling without (~attached says which).

Stated tolerances with adhesion (~attached true), over ~duration s of sim time after SETTLE_S:
the base stays within [-ATTACHED_BAND, +ATTACHED_BAND] of its attached height above the tank, creeps
at most MAX_CREEP_M and turns at most MAX_TURN_DEG about its normal. Without adhesion (~attached false): within ~duration s the base has dropped more than
FALL_DROP_M (from its start position) and left the surface by more than FALL_GAP_M.
"""
import unittest

import numpy as np
import rospy
import rostest

from air2_test_support import Air2Probe, yaw_between

SETTLE_S = 1.0          # the start places the wheels 1 mm off the steel; adhesion pulls them in
ATTACHED_BAND = 0.003   # m around the attached height (base at axle height, 2.1 mm inside the wheels' sphere)
MAX_CREEP_M = 0.005     # m over 60 s
MAX_TURN_DEG = 0.5
FALL_DROP_M = 0.5
FALL_GAP_M = 0.05


class Hold(unittest.TestCase):
    def test_hold_or_fall(self):
        duration = float(rospy.get_param('~duration'))
        attached = bool(rospy.get_param('~attached'))
        sim = 'air2_sim/'   # the simulator's private params, beside this node in the robot's namespace
        surface = rospy.get_param(sim + 'tank_radius') + rospy.get_param(sim + 'wheel_radius')
        half_span = rospy.get_param(sim + 'half_span')
        # base_link sits on the chord between opposite wheels, inside the sphere of the wheel centres
        attached_height = np.sqrt(surface ** 2 - half_span ** 2) - surface
        probe = Air2Probe()
        self.assertTrue(probe.wait_for_topics(), 'the simulator publishes nothing')
        # The simulator does not wait for this probe: the window starts once both are running.
        start_t = max(SETTLE_S, probe.sim_time())
        end = start_t + duration
        self.assertTrue(probe.wait_sim_time(end, timeout=75), 'sim time stalled at %.2f s' % probe.sim_time())
        samples = probe.between('truth', start_t, end)
        heights = np.array([np.linalg.norm(s[1]) - surface for s in samples])
        if attached:
            held = samples
            start = held[0][1]
            creep = max(np.linalg.norm(s[1] - start) for s in held)
            turn = max(abs(np.degrees(yaw_between(held[0][3], s[3]))) for s in held)
            deviation = np.abs(heights - attached_height).max()
            rospy.loginfo('held %.1f s: creep %.2f mm, turn %.3f deg, height deviation %.2f mm (%d samples)',
                          held[-1][0] - held[0][0], 1e3 * creep, turn, 1e3 * deviation, len(held))
            self.assertGreaterEqual(held[-1][0] - held[0][0], duration - 0.05)
            self.assertLessEqual(deviation, ATTACHED_BAND, 'left the surface by %.2f mm' % (1e3 * deviation))
            self.assertLessEqual(creep, MAX_CREEP_M, 'crept %.2f mm' % (1e3 * creep))
            self.assertLessEqual(turn, MAX_TURN_DEG, 'turned %.2f degrees' % turn)
        else:   # from the start position, which the probe may have missed
            latitude = np.radians(rospy.get_param(sim + 'start_latitude'))
            drop = (surface + 0.001) * np.sin(latitude) - samples[-1][1][2]
            rospy.loginfo('without adhesion, after %.1f s: dropped %.2f m, %.2f m off the surface',
                          samples[-1][0], drop, heights[-1])
            self.assertGreater(drop, FALL_DROP_M, 'dropped only %.3f m' % drop)
            self.assertGreater(heights[-1] - attached_height, FALL_GAP_M, 'still on the surface')


if __name__ == '__main__':
    rospy.init_node('air2_sim_hold_test')
    rostest.rosrun('tutorial_controller', 'air2_sim_hold', Hold)
