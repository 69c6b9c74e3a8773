#!/usr/bin/env python3
"""FuzzyServer loaded from config/fuzzy/servo.fll (the export of servo.yaml) gives the same step response as
the YAML controller: every command the server published during a step equals what the YAML-defined
incremental law computes from the server's own /control/error data (its measured angles, step by step),
to 1e-9 rad. The same replay with a wrong controller (another definition, or the law gain lost in the
FLL) fails, so the check discriminates. Judged only on the server's data: CPU load changes the step
timing, not the comparison. The step also meets the chapter's figures (overshoot < 1 %, settled)."""
import copy
import unittest

import actionlib
import rospy
import rostest

from servo_test_support import ServoProbe, wait_until
from tutorial_controller.fuzzy import IncrementalFuzzyLaw, compile_definition, load_definition, package_definition_path
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal

SETPOINT = 1.0          # rad
RUN_S = 8.0             # simulated s of control (under load many steps hold: dt 0)
MATCH = 1e-9            # rad
MAX_OVERSHOOT = 0.01    # of the step
MAX_FINAL_ERROR = 0.01  # rad


def replay(definition, errors, commands, gain=None):
    """(matched, held, mismatched) steps of the law replayed over the server's (setpoint, position) data;
    ``commands`` must start with the goal's first command (u = the measured angle)."""
    law = IncrementalFuzzyLaw(compile_definition(definition), gain=gain, limits=definition.law_limits)
    setpoint, position = errors[0][2], errors[0][3]
    law.reset(position)
    law.update(setpoint, position, 0.0)
    matched = held = mismatched = 0
    for (_, _, setpoint, position, _), (_, _, command) in zip(errors[1:], commands[1:]):
        stepped = copy.copy(law)
        stepped.update(setpoint, position, 0.01)
        if abs(stepped.u - command) <= MATCH:
            law, matched = stepped, matched + 1
        elif abs(law.u - command) <= MATCH:   # a step on which ROS time had not advanced (dt = 0)
            law.update(setpoint, position, 0.0)
            held += 1
        else:
            law, mismatched = stepped, mismatched + 1
    return matched, held, mismatched


class FllServer(unittest.TestCase):
    def test_fll_server_steps_exactly_like_the_yaml_controller(self):
        self.assertTrue(rospy.get_param('/FuzzyServer/definition').endswith('servo.fll'))
        probe = ServoProbe('fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
        self.assertTrue(probe.wait_for_server(), 'no fuzzy_control server')
        self.assertTrue(probe.wait_for_encoder(), 'no encoder readings reached the server')
        with probe.lock:
            command_count = len(probe.commands)
        handle = probe.send(SETPOINT)
        self.assertTrue(probe.wait_active(handle), 'goal not active')
        wait_until(lambda: len([e for e in probe.errors if e[2] == SETPOINT]) >= RUN_S * 100
                   or handle.get_comm_state() == actionlib.CommState.DONE, 60)
        self.assertNotEqual(handle.get_comm_state(), actionlib.CommState.DONE,
                            'the goal ended early: %s' % handle.get_goal_status_text())
        self.assertGreaterEqual(len([e for e in probe.errors if e[2] == SETPOINT]), RUN_S * 100,
                                'the server did not run %g simulated s of control' % RUN_S)
        probe.cancel_all()
        probe.wait_terminal(handle)
        with probe.lock:
            errors = [e for e in probe.errors if e[2] == SETPOINT]
            commands = probe.commands[command_count:]
        # the goal's first command is u = the first measured angle (the law's reset): align on it
        start = next(i for i, c in enumerate(commands) if abs(c[2] - errors[0][3]) <= MATCH)
        commands = commands[start:start + len(errors)]
        self.assertGreaterEqual(len(commands), 0.95 * len(errors))

        yaml = load_definition(package_definition_path('servo'))
        matched, held, mismatched = replay(yaml, errors, commands)
        summary = 'YAML replay: %d steps matched, %d held (dt 0), %d mismatched' % (matched, held, mismatched)
        rospy.loginfo(summary)
        self.assertEqual(mismatched, 0, summary)
        # under CPU load sim time often has not advanced at a control step (dt 0: the law holds u, and the
        # server's command must then equal the previous one exactly); most steps still evaluate the law
        self.assertGreater(matched, 0.5 * (len(commands) - 1), summary)

        # a wrong controller fails the same replay: the AIR-2 steering table, and the servo without its law gain
        wrong = load_definition(package_definition_path('air2_steering'))
        self.assertGreater(replay(wrong, errors, commands, gain=yaml.law_gain)[2], 0.3 * len(commands))
        self.assertGreater(replay(yaml, errors, commands, gain=1.0)[2], 0.3 * len(commands))

        peak = max(e[3] for e in errors)
        self.assertLess(peak - SETPOINT, MAX_OVERSHOOT * SETPOINT, 'overshoot: peak %.4f' % peak)
        self.assertLess(abs(errors[-1][4]), MAX_FINAL_ERROR, 'not settled: final error %.4f' % errors[-1][4])


if __name__ == '__main__':
    rospy.init_node('fuzzy_fll_test')
    rostest.rosrun('tutorial_controller', 'fuzzy_fll', FllServer)
