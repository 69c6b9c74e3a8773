#!/usr/bin/env python3
"""servo_sim and TutorialClient as ``roslaunch tutorial_controller tutorial.launch`` runs them (output on
the terminal), on a terminal that stops reading (Ctrl-S): a write to it then waits until it reads again.

While it is stopped: every goal sent through /cmd_pos still reaches the server's first control step, the
client still follows each goal (its actionlib threads hand their lines over, they do not write them), and
the simulator's loop goes on past its command watchdog's warning (the goal is canceled, the commands stop,
the watchdog warns): /clock keeps running. Once the terminal reads again, every line is there: one
"Goal just went active..." per goal, and the simulator's warning."""
import time
import unittest

import rospy
import rostest
from std_msgs.msg import Float64

from servo_test_support import ServoProbe, wait_until
from tutorial_controller.lab.processes import Terminal, start_process, stop_process

GOALS = 6
SPACING = 0.5           # wall s between goals: each goes active long before the next, even on a loaded machine
ACTIVE = 'Goal just went active...'
WATCHDOG = 'no command on /motor/servo'
COMMAND_TIMEOUT = 0.2   # s of sim time: servo_sim's watchdog


class TerminalStopped(unittest.TestCase):
    def test_nothing_waits_on_a_stopped_terminal(self):
        tuning = 'true' if rospy.get_param('~transport_tuning', True) else 'false'
        terminal = Terminal()
        nodes = [start_process(['rosrun', 'tutorial_controller', 'servo_sim', '_transport_tuning:=' + tuning,
                                '_command_timeout:=%g' % COMMAND_TIMEOUT], terminal=terminal),
                 start_process(['rosrun', 'tutorial_controller', 'TutorialClient'], terminal=terminal)]
        try:
            self._run(terminal)
        finally:
            terminal.resume()
            for node in nodes:
                stop_process(node)
            terminal.close()

    def _run(self, terminal):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server(60) and probe.wait_for_encoder(60))
        self.assertTrue(wait_until(lambda: probe.cmd_pos.get_num_connections() > 0, 60), 'no TutorialClient')
        self.assertTrue(wait_until(lambda: 'Got a Server' in terminal.text(), 30), terminal.text())
        terminal.stop()
        for n in range(GOALS):
            setpoint = round((0.2 + 0.05 * n) * (1 if n % 2 else -1), 3)
            sent = time.monotonic()
            probe.cmd_pos.publish(Float64(setpoint))
            self.assertTrue(wait_until(lambda: any(e[2] == setpoint for e in probe.samples_since(sent)), 10),
                            'goal %.3f never reached a control step' % setpoint)
            time.sleep(SPACING)
        probe.client.cancel_all_goals()   # the server stops the servo and sends no more commands
        self.assertTrue(wait_until(lambda: probe.safe_commands() >= 1 and probe.results, 10), 'no goal end')
        ended = rospy.get_rostime().to_sec()
        # the watchdog warns command_timeout after the last command; the clock must run well past that
        self.assertTrue(wait_until(lambda: rospy.get_rostime().to_sec() >= ended + 5 * COMMAND_TIMEOUT, 30),
                        '/clock stopped at %.3f s, %.3f s after the goal ended' % (
                            rospy.get_rostime().to_sec(), rospy.get_rostime().to_sec() - ended))
        written_while_stopped = terminal.text()
        terminal.resume()
        self.assertTrue(wait_until(lambda: terminal.text().count(ACTIVE) >= GOALS and WATCHDOG in terminal.text(),
                                   15), terminal.text()[len(written_while_stopped):])
        text = terminal.text()
        print('while stopped the terminal showed %d bytes; after: %d "%s" lines, %d of actionlib\'s "not '
              'tracking" errors, the watchdog\'s warning %s' % (
                  len(written_while_stopped), text.count(ACTIVE), ACTIVE, text.count('not tracking'),
                  'present' if WATCHDOG in text else 'missing'))
        self.assertEqual(text.count(ACTIVE), GOALS, text)


if __name__ == '__main__':
    rospy.init_node('terminal_stopped_test')
    rostest.rosrun('tutorial_controller', 'terminal_stopped', TerminalStopped)
