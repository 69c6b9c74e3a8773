#!/usr/bin/env python3
"""A goal flood cannot starve the control loop: three action clients at 50 goals/s each and
/cmd_pos at 50/s (through TutorialClient), 200 goals/s for 10 s, in real time (rtf 1), a goal running
before; then the same flood again. Judged on the server's own stamps (its per-step action feedback).

Asserted for each flood: every flood goal ends in a terminal state; at least 95 % of
the control periods have a step; no gap between steps is over two periods; a goal sent after the flood
gets its first step within one period of leaving this node (its stamp plus the wall time the send
took). The stamps come from the 1 kHz /clock, so a gap or a take-over read from them is allowed one tick
(1 ms) per stamp. And the server's RSS comes back to within
MAX_RSS_GROWTH (2 MB) of its level before the first flood, and grows by at most MAX_RSS_GROWTH_AGAIN in
the second (a leak grows again by as much).

A longer gap is excused only when the machine had no CPU for it: when one CPU's steal time (the
hypervisor running something else, ``flood_support.StealMeter``) within the gap covers what the gap is
over the bound, less one sampling tick; on a machine without steal nothing is excused. Likewise the
steps missed in a gap count as kept for the 95 % when one CPU's steal inside the gap covers all the time
the gap lost (over one period). The figures are printed on every run (docs/benchmarks.md has them)."""
import threading
import time
import unittest

import rospy
import rostest
from std_msgs.msg import Float64

from flood_support import PERIOD, FloodRecorder, StealMeter, server_rss
from servo_test_support import ServoProbe, wait_until

CLIENTS = ['flood_a', 'flood_b', 'flood_c']
FLOOD_S = 10.0
CLOCK_TICK = 0.001      # s: the /clock period, the resolution of every stamp
MIN_STEP_SHARE = 0.95
MAX_GAP = 2 * PERIOD + CLOCK_TICK
MAX_TAKEOVER = PERIOD + 2 * CLOCK_TICK   # two stamps: the goal's (this node's clock) and the step's
MAX_RSS_GROWTH = 2 * 2 ** 20        # what a flood may leave behind (freed goals: docs/benchmarks.md)
MAX_RSS_GROWTH_AGAIN = 1 * 2 ** 20   # the second flood


class GoalFlood(unittest.TestCase):
    def test_flood(self):
        probe = ServoProbe()
        recorder = FloodRecorder()
        self.steal = StealMeter().start()
        self.addCleanup(self.steal.stop)
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        self.assertTrue(wait_until(lambda: probe.cmd_pos.get_num_connections() > 0, 30))
        recorder.send('before-flood', 0.5)
        self.assertTrue(wait_until(lambda: recorder.first_feedback('before-flood') is not None, 10))
        time.sleep(2.0)
        rss = [server_rss('/TutorialServer')]
        for flood_round in (1, 2):
            self._flood(probe, recorder, flood_round)
            rss.append(server_rss('/TutorialServer'))
            print('flood %d: RSS %.2f -> %.2f MB' % (flood_round, rss[-2] / 2 ** 20, rss[-1] / 2 ** 20))
        self.assertLessEqual(rss[1] - rss[0], MAX_RSS_GROWTH)
        # memory a flood leaves behind is reused by the next one: a leak grows again by as much
        self.assertLessEqual(rss[2] - rss[1], MAX_RSS_GROWTH_AGAIN)
        probe.cancel_all()

    def _flood(self, probe, recorder, flood_round):
        cmd_pos_sent = [0]

        def cmd_pos_storm():
            start = time.monotonic()
            while time.monotonic() - start < FLOOD_S and not rospy.is_shutdown():
                cmd_pos_sent[0] += 1
                probe.cmd_pos.publish(Float64(0.1 * (1 if cmd_pos_sent[0] % 2 else -1)))
                time.sleep(max(0.0, start + cmd_pos_sent[0] / 50.0 - time.monotonic()))
        storm = threading.Thread(target=cmd_pos_storm)
        storm.start()
        sent, span = recorder.run_flood(CLIENTS, FLOOD_S + 30, flood_round)
        storm.join()
        self.assertTrue(all(sent.values()), sent)
        total = sum(sent.values()) + cmd_pos_sent[0]
        time.sleep(0.5)   # the last flood goals reach the server
        after = 'after-flood-%d' % flood_round
        after_stamp = recorder.send(after, 0.3)   # it ends the flood's last goal, still running
        self.assertTrue(wait_until(lambda: recorder.first_feedback(after) is not None, 10))
        # from the goal's leaving this node (rtf 1: wall s are ROS s), not from its stamp, when this node
        # was slow to send it
        takeover = recorder.first_feedback(after) - after_stamp - recorder.last_send_s
        sent_at = recorder.ros_time_at(recorder.last_send_wall + recorder.last_send_s)
        print('flood %d take-over: stamp %.4f, ROS time at its send by /clock %.4f (the test\'s clock %.1f ms '
              'behind), first step %.4f: %.1f ms after the send'
              % (flood_round, after_stamp, sent_at, 1000 * (sent_at - after_stamp - recorder.last_send_s),
                 recorder.first_feedback(after), 1000 * (recorder.first_feedback(after) - sent_at)))
        self.assertTrue(wait_until(lambda: not recorder.unfinished(CLIENTS, sent, flood_round), 30),
                        'goals without a terminal state: %r' % recorder.unfinished(CLIENTS, sent, flood_round)[:5])
        share, max_gap, steps = recorder.step_figures(span)
        missed, periods = recorder.missed_by_gaps(span)
        time.sleep(4.0)   # finished goals leave actionlib's status list (1 s of ROS time) and their logs
        print('flood %d: %d goals in %.1f s of ROS time (%d flood clients %r, /cmd_pos %d); steps in %.1f %% '
              'of the periods (%d feedback), largest gap %.1f ms; take-over after %.1f ms (sending it took '
              '%.1f ms); by the gaps %d steps missed of %.0f periods (%.1f %% kept)'
              % (flood_round, total, span[1] - span[0], len(CLIENTS), sent, cmd_pos_sent[0], 100 * share, steps,
                 1000 * max_gap, 1000 * takeover, 1000 * recorder.last_send_s, missed, periods,
                 100 * (1 - missed / periods)))
        long_gaps = [(gap, self.steal.most_stolen(wall0, wall1)) for gap, wall0, wall1
                     in recorder.gaps_over(span, MAX_GAP)]
        unexcused = [(gap, stolen) for gap, stolen in long_gaps if stolen < gap - MAX_GAP - self.steal.tick]
        if long_gaps:
            print('flood %d: gaps over %.0f ms, with the most steal one CPU had in each: %s' % (
                flood_round, 1000 * MAX_GAP, ', '.join('%.0f ms (steal %.0f ms)' % (1000 * g, 1000 * t)
                                                     for g, t in long_gaps)))
        # the steps missed in gaps that the machine had no CPU for: one CPU's steal inside the gap covers
        # the time the gap lost (what it is over one period); no tick allowed, so a gap of one missed step
        # with no steal measured is the server's
        excused = sum(missed for missed, gap, wall0, wall1 in recorder.missed_in_gaps(span)
                      if self.steal.most_stolen(wall0, wall1) >= gap - PERIOD - 1e-9)
        if excused:
            print('flood %d: %d missed steps excused by steal: %.1f %% of the periods with a step or stolen'
                  % (flood_round, excused, 100 * (share + excused / periods)))
        self.assertGreaterEqual(share + excused / periods, MIN_STEP_SHARE,
                                'steps in %.1f %% of the periods, %d more excused by steal'
                                % (100 * share, excused))
        self.assertEqual(unexcused, [], 'gaps over %.0f ms that no steal time covers: %s' % (
            1000 * MAX_GAP, ', '.join('%.1f ms (steal %.0f ms)' % (1000 * g, 1000 * t) for g, t in unexcused)))
        self.assertLessEqual(takeover, MAX_TAKEOVER, 'take-over after %.1f ms' % (1000 * takeover))


if __name__ == '__main__':
    rospy.init_node('pid_flood_test')
    rostest.rosrun('tutorial_controller', 'pid_flood', GoalFlood)
