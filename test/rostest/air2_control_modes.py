#!/usr/bin/env python3
"""AIR-2's scheduled fuzzy controllers converge in each mode: the experiment's five set-points, judged on
the simulator's ground truth (which the controllers never see): each commanded component within 5 %, each
one held at 0 within the experiment's DRIFT_LIMIT / SPIN_LIMIT."""
import unittest

import rospy
import rostest

from tutorial_controller.lab import air2_experiment as experiment
from tutorial_controller.ros1.node import read_private


class Modes(unittest.TestCase):
    def test_five_setpoints_settle_in_the_right_mode_attached(self):
        settings = read_private(experiment.PARAMS)
        rows, truth = experiment.Experiment(settings).run()
        report = experiment.format_rows(rows)
        rospy.loginfo('\n%s', report)
        self.assertEqual([r['label'] for r in rows], ['x_dot', 'y_dot', 'x_dot + y_dot', 'x_dot + theta_dot',
                                                      'theta_dot'])
        self.assertGreater(len(truth), 100)
        for row in rows:
            self.assertTrue(row['mode_ok'], '%s: switcher chose %s, expected %s\n%s' % (
                row['label'], row['modes'], row['expected_mode'], report))
            self.assertTrue(row['attached'], '%s: air gap %r m\n%s' % (row['label'], row['max_gap'], report))
            commanded = [a for a, g in zip(experiment.AXES, row['goal']) if g != 0.0]
            self.assertEqual(sorted(row['axes']), sorted(commanded))
            for axis, figures in row['axes'].items():
                self.assertLessEqual(figures['ss_error_pct'], 5.0, '%s %s\n%s' % (row['label'], axis, report))
            # the components held at 0: no drift, no spin beyond the stated limits
            self.assertEqual(sorted(row['uncommanded']), sorted(set(experiment.AXES) - set(commanded)))
            for axis, held in row['uncommanded'].items():
                self.assertTrue(held['ok'], '%s %s drifts at %+.4f (limit %.4f)\n%s' % (
                    row['label'], axis, held['mean'], held['limit'], report))
        # the wheels had to be re-oriented for every set-point but the first (they start straight)
        self.assertEqual(rows[0]['reorienting_time'], 0.0, report)
        for row in rows[1:]:
            self.assertGreater(row['reorienting_time'], 0.0, '%s\n%s' % (row['label'], report))


if __name__ == '__main__':
    rospy.init_node('air2_control_modes_test')
    rostest.rosrun('tutorial_controller', 'air2_control_modes', Modes)
