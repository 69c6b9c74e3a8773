"""The PID server on rclpy (``ros2.servo.server``) against the servo simulator on real Fast DDS, driven by a
real action client, judged on the server's own stamps (its goal acceptance stamp and the DDS send times of
its messages, both its wall clock) and on the simulator's: a new goal takes over within one control period,
cancel sends the safe command once, NaN and out-of-limits goals are REJECTED with their reason, a killed
simulator ends the goal within the liveness timeout, a killed server leaves the servo stopped by the
simulator's watchdog, the gains change live and without a bump."""
import re
import time

import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters

from conftest import ns
from servo_rig import ServoRig
from tutorial_controller.lab.stop_trace import stop_after_last_command

PERIOD_NS = 10000000     # the server's 100 Hz


@pytest.mark.parametrize('transport_tuning', ['true', 'false'])
def test_a_new_goal_takes_over_within_one_control_period(nodes, probe, transport_tuning):
    """Judged on the server's own send times (DDS's source timestamps, its wall clock): the status message
    that ends the replaced goal and the new goal's first control step go out in the same wake-up of its
    control thread, no step of the grid waited for (the flood rule aside: the switches are 0.1 s apart).
    On the tuned path (/clock and the encoder taken by the control thread through ``ros2.tuning``) and on
    the plain one (public API: an executor for each)."""
    rig = ServoRig(nodes, probe, server=[('transport_tuning', transport_tuning)])
    handles = []
    for n in range(16):
        setpoint = round((0.3 + 0.01 * n) * (1 if n % 2 else -1), 4)
        handle = rig.send(setpoint)
        assert handle.accepted
        handles.append((setpoint, handle))
        probe.wait_for(lambda: any(m.x == setpoint for _, _, m in rig.heard(rig.errors)), 10, 'the new setpoint')
        time.sleep(0.1 + 0.0013 * (n % 8))
    ends = [rig.result(handle) for _, handle in handles[:-1]]
    assert all(end == ('ABORTED', False) for end in ends), ends     # preempted by a new goal
    rig.cancel(handles[-1][1])
    assert rig.result(handles[-1][1]) == ('CANCELED', False)
    assert rig.wait_quiet()
    takeovers = []
    errors = rig.heard(rig.errors)
    for (_, replaced), (setpoint, _) in zip(handles, handles[1:]):
        ended = rig.ended_at(replaced)
        first = next(sent for sent, _, m in errors if m.x == setpoint)
        assert ended is not None
        takeovers.append(first - ended)
    ordered = sorted(takeovers)
    print('replaced goal ended -> first step of the new one (wall ms): min %.3f, median %.3f, max %.3f' % (
        ordered[0] / 1e6, ordered[len(ordered) // 2] / 1e6, ordered[-1] / 1e6))
    # the median: a loaded machine may hold the control thread for tens of ms once, which is the OS, not a
    # later tick; the first command after the end, in the same wake-up
    assert ordered[0] >= 0 and ordered[len(ordered) // 2] <= PERIOD_NS
    # every switch hands over without a safe command in between: one command per step, and one more for
    # the final cancel only
    commands, errors = rig.written_since_ready()
    assert commands - errors == 1, (commands, errors)
    output = rig.server.output()
    assert 'preempted by a new goal' in output
    path = '/clock and sensors taken by the control thread (transport tuning)' if transport_tuning == 'true' else \
        '/clock taken by the control thread (public API)'
    assert path in output, output[:2000]


def test_a_goal_from_idle_steps_within_one_control_period_of_its_arrival(nodes, probe):
    """Without a goal the control thread sleeps until a wake-up: a goal's arrival wakes it, and its first
    step follows within a few periods, by the server's own clocks (the goal response's acceptance stamp, the
    server node's system clock, and the first /control/error's DDS send time); median of six goals."""
    rig = ServoRig(nodes, probe)
    delays = []
    for k in range(6):
        setpoint = 0.2 + 0.05 * k
        handle = rig.send(setpoint)
        probe.wait_for(lambda: rig._stepped(setpoint), 10, 'the first step of goal %d' % k)
        accepted = handle.stamp.sec * 1000000000 + handle.stamp.nanosec
        first = min(s for s, _, m in rig.heard(rig.errors) if m.x == setpoint)
        delays.append((first - accepted) / 1e6)
        rig.cancel(handle)
        assert rig.result(handle) == ('CANCELED', False)
        assert rig.wait_quiet()
        time.sleep(1.2)   # idle for longer than the server's idle poll, so that only a wake-up can take the goal
    delays.sort()
    print('a goal from idle: its first step %s ms after it was accepted' % ['%.2f' % d for d in delays])
    # three periods of slack for the scheduler of a busy machine; a wake-up lost in the wait costs the idle
    # poll instead (hundreds of ms)
    assert delays[len(delays) // 2] <= 30.0, delays


def test_cancel_sends_the_safe_command_once(nodes, probe):
    rig = ServoRig(nodes, probe, rtf=2.0)
    handle = rig.send(1.0)
    probe.wait_for(lambda: rig.settled_near(1.0, 0.05), 30, 'the servo at 1 rad')
    rig.cancel(handle)
    assert rig.result(handle) == ('CANCELED', False)
    assert rig.wait_quiet()
    commands, errors = rig.heard(rig.commands), rig.heard(rig.errors)
    sent = rig.written_since_ready()
    assert sent[0] - sent[1] == 1 and sent[1] > 0, sent
    # the safe command (velocity 0) is the last the server sent; no control step came after it
    assert commands[-1][2].data == 0.0
    assert errors[-1][0] < commands[-1][0]
    assert re.search(r'goal 1 preempted: canceled by a client', rig.server.output())


@pytest.mark.parametrize('position, reason', [
    (float('nan'), 'goal nan rejected: goal position nan is not a finite number'),
    (4.0, 'goal 4 rejected: goal position 4 rad is outside ~position_limits [-3.14159, 3.14159]')],
    ids=['nan', 'out_of_limits'])
def test_a_bad_goal_is_rejected_with_its_reason(nodes, probe, position, reason):
    rig = ServoRig(nodes, probe)
    running = rig.send(0.5)
    probe.wait_for(lambda: rig.settled_near(0.5, 0.3), 30, 'the first goal running')
    bad = rig.send(position)
    assert not bad.accepted
    probe.wait_for(lambda: reason in rig.server.output(), 10, 'the reason in the server log')
    # the running goal runs on, and still steers the servo
    assert rig.settled_near(0.5, 0.3) and running.status == 2   # EXECUTING
    rig.cancel(running)
    assert rig.result(running) == ('CANCELED', False)


def test_the_simulator_killed_mid_goal_ends_the_goal_within_the_liveness_timeout(nodes, probe):
    rig = ServoRig(nodes, probe)
    handle = rig.send(1.0)
    probe.wait_for(lambda: rig.settled_near(1.0, 0.8), 30, 'the goal moving the servo')
    rig.sim.kill()
    killed = time.monotonic()
    assert rig.result(handle, timeout=30) == ('ABORTED', False)
    ended = time.monotonic() - killed
    # the server writes its line after the goal's end (off the control thread)
    probe.wait_for(lambda: 'liveness_timeout' in rig.server.output(), 5, "the server's liveness line")
    line = next(line for line in rig.server.output().splitlines() if 'liveness_timeout' in line)
    print('simulator killed: goal ended after %.2f wall s at the test: %s' % (ended, line))
    measured = float(re.search(r'for ([\d.]+) wall s', line).group(1))
    assert 2.0 <= measured <= 2.0 + 0.1 + 0.5       # the timeout, the poll, a loaded machine's stall
    assert ended >= 2.0 - 0.3
    probe.wait_for(lambda: rig.heard(rig.commands)[-1][2].data == 0.0, 5, 'the safe command last')


def test_the_server_killed_mid_goal_leaves_the_servo_stopped_by_the_watchdog(nodes, probe):
    timeout = 0.2
    rig = ServoRig(nodes, probe, rtf=2.0, sim=[('command_timeout', timeout)])
    rig.send(1.0)    # below the command's limit: every step's command differs, the last one shows as a plateau
    probe.wait_for(lambda: rig.heard(rig.errors) and rig.heard(rig.errors)[-1][2].y > 0.3, 30, 'the servo moving')
    rig.server.kill()
    killed_at = rig.sim_now()
    probe.wait_for(lambda: rig.sim_now() > killed_at + timeout + 1.0, 30, 'the watchdog to have fired')
    heard = [(ns(m.header.stamp) * 1e-9, m.position[0], m.velocity[0]) for _, _, m in rig.heard(rig.encoder)]
    found = stop_after_last_command(heard)
    assert found is not None, heard[-40:]
    plateau, speed, stopped_at, _ = found
    print('last command %.3f rad/s held from %.3f s, at rest %.3f s later' % (speed, plateau, stopped_at - plateau))
    assert abs(speed) > 0.05                    # it was moving when the server died
    assert timeout - 0.02 <= stopped_at - plateau <= timeout + 0.025
    assert all(abs(r[2]) < 1e-3 for r in heard if r[0] >= stopped_at)
    probe.wait_for(lambda: '(~command_timeout)' in rig.sim.output(), 10, "the simulator's watchdog warning")


def _set(probe, node_name, name, value):
    client = probe.node.create_client(SetParameters, '/%s/set_parameters' % node_name)
    assert client.wait_for_service(timeout_sec=10)
    request = SetParameters.Request(parameters=[Parameter(name=name, value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE, double_value=value))])
    future = client.call_async(request)
    probe.wait_for(future.done, 10, 'set_parameters')
    return future.result().results[0]


def test_the_gains_change_live_without_a_bump(nodes, probe):
    rig = ServoRig(nodes, probe)   # the product's defaults: real time, a 1 kHz /clock
    first = len(rig.heard(rig.commands))   # the goal's first command: the warm-up's are all in
    rig.send(1.0)
    probe.wait_for(lambda: rig.settled_near(1.0, 0.85), 30, 'mid-rise')
    before = len(rig.heard(rig.commands))
    error = rig.heard(rig.errors)[-1][2].z
    accepted = _set(probe, 'TutorialServer', 'kp', 4.5)
    assert accepted.successful, accepted.reason
    probe.wait_for(lambda: 'gains kp 4.5 ki 0.1 kd 0' in rig.server.output(), 10, 'the gains line')
    refused = _set(probe, 'TutorialServer', 'kp', -1.0)     # the spec's range: refused, the gains stay
    assert not refused.successful and 'kp' in refused.reason, refused.reason
    probe.wait_for(lambda: len(rig.heard(rig.commands)) > before + 100, 30, '1 s of steps after the change')
    # from one step to the next: pairs of consecutive writes only (a history-1 writer replaces a command the
    # probe has not taken yet, and two commands heard around a lost one differ by two steps' change)
    commands = probe.numbered('/motor/servo')[max(first, before - 20):before + 100]
    jumps = [abs(b.data - a.data) for (n, _, a), (m, _, b) in zip(commands, commands[1:]) if m == n + 1]
    assert len(jumps) >= 0.8 * (len(commands) - 1), (len(jumps), len(commands))
    bump = 3.0 * abs(error)     # what kp 1.5 -> 4.5 at that error would add at once
    print('largest command change from one step to the next around the gain change: %.4f rad/s (a bump: %.3f)'
          % (max(jumps), bump))
    assert bump > 1.0 and max(jumps) < 0.25 * bump
    assert 'gains kp -1' not in rig.server.output()
