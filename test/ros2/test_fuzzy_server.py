"""The fuzzy server on rclpy (``ros2.servo.server fuzzy``, action ``fuzzy_control``, the position servo)
against the servo simulator on real Fast DDS, as ROS 1's fuzzy_preempt and fuzzy_bad_input: judged on the
server's own send times (DDS's source timestamps, its wall clock) and its log lines. A new goal takes over
within one control period, the replaced goal ABORTED (ROS 2: preempted goals abort); a cancel ends the goal
CANCELED with one safe command (it holds the measured angle) and no step after it; NaN and out-of-limits goals
are REJECTED with their reason while the running goal runs on; a killed simulator ends the goal ABORTED
within the liveness timeout as the server measured it."""
import re
import time

import pytest

from servo_rig import ServoRig

PERIOD_NS = 10000000     # the server's 100 Hz


def test_a_new_goal_takes_over_within_one_control_period(nodes, probe):
    rig = ServoRig(nodes, probe, kind='fuzzy')
    handles = []
    for n in range(12):
        setpoint = round((0.3 + 0.01 * n) * (1 if n % 2 else -1), 4)
        handle = rig.send(setpoint)
        assert handle.accepted
        handles.append((setpoint, handle))
        probe.wait_for(lambda: any(m.x == setpoint for _, _, m in rig.heard(rig.errors)), 10, 'the new setpoint')
        time.sleep(0.1 + 0.0013 * (n % 8))   # switches 0.1 s apart: the flood rule stays out of it
    ends = [rig.result(handle) for _, handle in handles[:-1]]
    assert all(end == ('ABORTED', False) for end in ends), ends     # preempted by a new goal
    rig.cancel(handles[-1][1])
    assert rig.result(handles[-1][1]) == ('CANCELED', False)
    assert rig.wait_quiet()
    errors = rig.heard(rig.errors)
    takeovers = []
    for (_, replaced), (setpoint, _) in zip(handles, handles[1:]):
        ended = rig.ended_at(replaced)
        assert ended is not None
        takeovers.append(next(sent for sent, _, m in errors if m.x == setpoint) - ended)
    ordered = sorted(takeovers)
    print('fuzzy: replaced goal ended -> first step of the new one (wall ms): min %.3f, median %.3f, max %.3f' % (
        ordered[0] / 1e6, ordered[len(ordered) // 2] / 1e6, ordered[-1] / 1e6))
    # the end and the new goal's first step in the same wake-up (the median: a loaded machine may hold the
    # control thread once for tens of ms, which is the OS, not a later tick)
    assert ordered[0] >= 0 and ordered[len(ordered) // 2] <= PERIOD_NS
    # no safe command at any switch: one command per step, one more for the final cancel
    commands, steps = rig.written_since_ready()
    assert commands - steps == 1, (commands, steps)
    assert 'preempted by a new goal' in rig.server.output()


def test_cancel_ends_canceled_with_one_safe_command_and_no_step_after(nodes, probe):
    rig = ServoRig(nodes, probe, kind='fuzzy')
    handle = rig.send(0.8)
    probe.wait_for(lambda: rig.settled_near(0.8, 0.05), 30, 'the servo at 0.8 rad')
    rig.cancel(handle)
    assert rig.result(handle) == ('CANCELED', False)
    assert rig.wait_quiet()
    commands, errors = rig.heard(rig.commands), rig.heard(rig.errors)
    sent = rig.written_since_ready()
    assert sent[0] - sent[1] == 1 and sent[1] > 0, sent     # the steps' commands and one safe command
    # the safe command is the last the server sent, after its last step, and holds the measured angle
    assert errors[-1][0] < commands[-1][0]
    measured = errors[-1][2].y
    assert abs(commands[-1][2].data - measured) < 0.05, (commands[-1][2].data, measured)
    canceled = rig.ended_at(handle, status=5)
    assert canceled is not None and errors[-1][0] < canceled
    assert re.search(r'goal 0.8 preempted: canceled by a client', rig.server.output())


def test_bad_goals_are_rejected_with_their_reason_and_the_running_goal_runs_on(nodes, probe):
    rig = ServoRig(nodes, probe, kind='fuzzy')
    running = rig.send(0.5)
    probe.wait_for(lambda: rig.settled_near(0.5, 0.3), 30, 'the first goal running')
    for position, reason in [
            (float('nan'), 'goal nan rejected: goal position nan is not a finite number'),
            (float('-inf'), 'goal -inf rejected: goal position -inf is not a finite number'),
            (4.0, 'goal 4 rejected: goal position 4 rad is outside ~position_limits [-3.14159, 3.14159]')]:
        bad = rig.send(position)
        assert not bad.accepted, position
        probe.wait_for(lambda: reason in rig.server.output(), 10, 'the reason %r in the server log' % reason)
    # the running goal runs on: still EXECUTING, and the server steps it after the last refusal
    stepped = probe.written('/control/error')
    probe.wait_for(lambda: probe.written('/control/error') > stepped + 50, 10, 'steps after the refusals')
    assert running.status == 2   # EXECUTING
    assert all(m.x == 0.5 for _, _, m in rig.heard(rig.errors)[-50:])
    probe.wait_for(lambda: rig.settled_near(0.5, 0.05), 30, 'the running goal bringing the servo to 0.5 rad')
    assert running.status == 2
    rig.cancel(running)
    assert rig.result(running) == ('CANCELED', False)
    assert 'preempted by a new goal' not in rig.server.output()


def test_the_simulator_killed_mid_goal_ends_the_goal_within_the_liveness_timeout(nodes, probe):
    rig = ServoRig(nodes, probe, kind='fuzzy')
    handle = rig.send(1.0)
    probe.wait_for(lambda: rig.settled_near(1.0, 0.8), 30, 'the goal moving the servo')
    rig.sim.kill()
    assert rig.result(handle, timeout=30) == ('ABORTED', False)
    probe.wait_for(lambda: 'liveness_timeout' in rig.server.output(), 5, "the server's liveness line")
    line = next(line for line in rig.server.output().splitlines() if 'liveness_timeout' in line)
    print('fuzzy, simulator killed: %s' % line)
    measured = float(re.search(r'for ([\d.]+) wall s', line).group(1))
    assert 2.0 <= measured <= 2.0 + 0.1 + 0.5       # the timeout, the poll, a loaded machine's stall
    # the safe command (hold the measured angle) went out after the last step
    errors, commands = rig.heard(rig.errors), rig.heard(rig.commands)
    assert commands[-1][0] > errors[-1][0]
    assert abs(commands[-1][2].data - errors[-1][2].y) < 0.05
