"""Scenarios the PID (pid_control) and fuzzy (fuzzy_control) rostests share: both servers are the one
generic servo server, so a test script builds its ServoProbe, runs a scenario here against it and adds what
only its controller or servo mode has (the thresholds, the safe command). ``test`` is the calling
unittest.TestCase, whose assertions these use.
"""
import rospy
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import Float64

from rostest_support import STATE_NAMES, LogWatch, wait_until
from tutorial_controller.lab.servo_experiment import PID_HOLD_S, PID_SETPOINTS, SETTLING_BAND, SETTLING_MIN_BAND
from tutorial_controller.dashboard.step_metrics import step_metrics


def preempt_then_cancel(test, probe):
    """A second goal preempts the first (PREEMPTED, ok false, with a reason) and takes over; a cancel
    preempts it too. Judged by the server's own stamps and counts, not by when this test called cancel():
    no control step stamped after the cancelled goal's terminal status, and exactly one command beyond
    the steps' own over the whole run (the cancel's safe command; the first goal hands over without one).
    Returns the last command, for the caller's check of the safe value."""
    test.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
    first = probe.send(1.0)
    test.assertTrue(probe.wait_active(first))
    test.assertTrue(probe.wait_settled_near(1.0, 0.05, 30), 'the first goal does not bring the servo to 1 rad')
    second = probe.send(-0.5)
    status, text, ok = probe.wait_terminal(first, 10)
    test.assertEqual(status, GoalStatus.PREEMPTED, STATE_NAMES.get(status))
    test.assertFalse(ok)
    test.assertIn('preempted by a new goal', text)
    test.assertTrue(probe.wait_active(second))
    test.assertTrue(probe.wait_settled_near(-0.5, 0.05, 30), 'the second goal does not take over')

    second.cancel()
    status, text, ok = probe.wait_terminal(second, 10)
    test.assertEqual(status, GoalStatus.PREEMPTED, STATE_NAMES.get(status))
    test.assertFalse(ok)
    test.assertIn('canceled', text)
    ended = probe.ended_at(second)
    test.assertIsNotNone(ended, 'no result message for the cancelled goal')
    test.assertTrue(probe.wait_quiet(ended), 'the topics never went quiet after the cancel')
    test.assertEqual(probe.steps_after(ended), [], 'the server kept stepping after the cancel')
    # counted once all is in (a command lands before its step's error): exactly the cancel's safe command
    test.assertTrue(wait_until(lambda: probe.safe_commands() == 1, 5),
                    '%d commands beyond the control steps, one safe command expected; last commands %r'
                    % (probe.safe_commands(), probe.commands[-3:]))
    return probe.commands[-1][2]


def record_goal_positions(topic, action_goal_class):
    """The list, growing, of the goal positions heard on the server's goal ``topic``."""
    positions = []
    rospy.Subscriber(topic, action_goal_class, lambda m: positions.append(m.goal.position))
    return positions


def bad_goals_abort(test, probe, bad_goals):
    """Each (position, reason) in ``bad_goals`` is ABORTED with ok false and that reason in its text."""
    test.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
    for position, reason in bad_goals:
        handle = probe.send(position)
        status, text, ok = probe.wait_terminal(handle, 10)
        test.assertEqual(status, GoalStatus.ABORTED, STATE_NAMES.get(status))
        test.assertFalse(ok)
        test.assertIn(reason, text)


def client_drops_nan(test, probe, goals_seen, goals_before, client, tolerance):
    """NaN on /cmd_pos: the chapter's client (node ``client``) says it sent no goal, and still forwards
    the good setpoint after it, which the server runs to within ``tolerance``. ``goals_seen`` is what
    record_goal_positions returned, ``goals_before`` how many goals were sent before. The client's own
    log line is the evidence that it has handled the NaN (it handles /cmd_pos in order), and the goal
    topic, in order too, shows the good goal as the only one after the bad ones."""
    log = LogWatch()
    test.assertTrue(log.wait_connected(client))
    test.assertTrue(wait_until(lambda: probe.cmd_pos.get_num_connections() > 0, 30))
    test.assertTrue(wait_until(lambda: len(goals_seen) == goals_before, 5), goals_seen)
    probe.cmd_pos.publish(Float64(float('nan')))
    test.assertTrue(log.wait_said(client, 'no goal sent', 10), '%s did not refuse the NaN setpoint' % client)
    probe.cmd_pos.publish(Float64(0.6))
    test.assertTrue(wait_until(lambda: len(goals_seen) >= goals_before + 1, 10), '%s stopped forwarding goals' % client)
    test.assertEqual(goals_seen[goals_before:], [0.6], '%s forwarded a NaN setpoint' % client)
    test.assertTrue(probe.wait_settled_near(0.6, tolerance, 30), 'the server did not run the good goal')


def demo_setpoint_steps(test, probe, server, hold_over, hold_timeout, check_step, label, check_held=None):
    """Steps the servo through the demo's setpoints, each held PID_HOLD_S of ROS time: ``hold_over(t)`` says
    the hold ending at ROS time t is over (within ``hold_timeout`` wall s). Calls ``check_held(handle)``, if
    given, as the hold ends, then ``check_step(handle, setpoint, metrics)`` with the step's step_metrics;
    logs them all as ``label``, then cancels the last goal."""
    test.assertTrue(probe.wait_for_server(), 'no %s server' % server)
    test.assertTrue(probe.wait_for_encoder(), 'no encoder')
    report = []
    for setpoint in PID_SETPOINTS:
        start = rospy.get_rostime().to_sec()
        handle = probe.send(setpoint)
        test.assertTrue(probe.wait_active(handle), 'goal %.2f never went active' % setpoint)
        test.assertTrue(wait_until(lambda: hold_over(start + PID_HOLD_S), hold_timeout), 'simulated time stalled')
        if check_held is not None:
            check_held(handle)
        with probe.lock:
            samples = [s for s in probe.errors if s[0] >= start and s[2] == setpoint]
        times = [s[0] for s in samples]
        positions = [s[3] for s in samples]
        m = step_metrics(times, positions, positions[0], setpoint, SETTLING_BAND, SETTLING_MIN_BAND)
        report.append(m)
        check_step(handle, setpoint, m)
    for m in report:
        rospy.loginfo('%s %.2f -> %.2f: rise %s s, overshoot %.2f %%, settle %s s, ss error %+.4f', label,
                      m['start'], m['setpoint'], m['rise_time'], m['overshoot_pct'], m['settling_time'],
                      m['steady_state_error'])
    probe.cancel_all()
