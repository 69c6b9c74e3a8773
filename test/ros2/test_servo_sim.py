"""The servo simulator on rclpy (``ros2.servo.sim_node``) on real Fast DDS, judged on its own stamps (the sim
time in its messages, and when it sent each, from DDS): /clock on its grid and paced, the encoder's rate,
stamps and delay, both command modes, the command watchdog, the bounded stop."""
import re
import signal
import time

import pytest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from conftest import ns
from tutorial_controller.lab.stop_trace import stop_after_last_command

SIM = 'tutorial_controller.ros2.servo.sim_node'
ENCODER = '/sensor/encoder/servo'
RTF = 2.0


def start_sim(nodes, probe, **params):
    probe.listen(Clock, '/clock')
    encoder = probe.listen(JointState, ENCODER)
    command = probe.publisher(Float64, '/motor/servo')
    node = nodes(SIM, [('use_sim_time', 'true'), ('real_time_factor', RTF)] + sorted(params.items()))
    probe.wait_for(lambda: len(encoder) > 5 and command.get_subscription_count() > 0, 60, 'the first readings')
    return node, encoder, command


def sim_now(encoder):
    """The latest reading's stamp, s: the sim time as far as the probe has heard."""
    return ns(encoder[-1][2].header.stamp) * 1e-9


def readings(probe):
    """(stamp s, position, velocity) of every reading heard."""
    return [(ns(m.header.stamp) * 1e-9, m.position[0], m.velocity[0]) for _, _, m in probe.messages(ENCODER)]


def test_clock_and_encoder_on_their_grids_paced_and_delayed(nodes, probe):
    rate, delay, clock_rate = 50.0, 0.05, 250.0
    node, encoder, _ = start_sim(nodes, probe, encoder_rate=rate, encoder_delay=delay, clock_rate=clock_rate)
    start = sim_now(encoder)
    clock = probe.heard['/clock']
    # both topics heard up to 3 s on (the probe's executor may be behind on one of them)
    probe.wait_for(lambda: sim_now(encoder) >= start + 3.0 and clock and ns(clock[-1][2].clock) * 1e-9 >= start + 3.0,
                   60, '3 s of sim time')
    numbered = probe.numbered('/clock')
    ticks = [(sent, ns(m.clock)) for _, sent, m in numbered]
    heard = probe.messages(ENCODER)[5:]     # the first repeat the first sample until ``delay`` has passed
    assert node.stop()[0] == 0
    overruns = int(re.search(r'(\d+) pacing overruns', node.output()).group(1))

    # /clock: every tick on its 4 ms grid, in order, none left out: between two ticks heard, as many ticks
    # of time as the writer sent messages (the probe may miss some when its executor falls behind)
    tick = int(1e9 / clock_rate)
    steps = [(b - a) - tick * (nb - na) for (na, _, ma), (nb, _, mb) in zip(numbered, numbered[1:])
             for a, b in [(ns(ma.clock), ns(mb.clock))]]
    assert steps.count(0) == len(steps) and len(steps) > 0.5 * 3.0 * clock_rate, sorted(set(steps))[:10]
    # paced: never ahead of the schedule ``real_time_factor`` sets (a tick sent late, by a busy machine,
    # only puts it behind); and on it, unless the simulator itself says it fell behind by more than its
    # 0.1 s of slack (its "pacing overruns": a machine too busy to keep the pace, at any factor)
    behind = [sent - t / RTF for sent, t in ticks]      # wall ns the tick was sent after its schedule
    early = min(behind[:len(behind) // 10]) - min(behind[len(behind) // 2:])
    (w0, t0), (w1, t1) = ticks[len(ticks) // 10], ticks[-1]
    rtf = (t1 - t0) / (w1 - w0)
    print('/clock: %d ticks, real-time factor %.3f, ahead of schedule by %.1f ms at most, %d pacing overruns'
          % (len(ticks), rtf, early / 1e6, overruns))
    assert early <= 20e6
    assert overruns > 0 or rtf >= 0.9 * RTF

    # the encoder: on one 20 ms grid, RATE readings a simulated second
    stamps = [ns(m.header.stamp) for _, _, m in heard]
    period = int(1e9 / rate)
    assert all(b - a == period for a, b in zip(stamps, stamps[1:])), stamps[:10]
    # each sent ``delay`` after it was sampled: the tick the simulator sent just before it is stamp + delay
    lags = []
    for sent, _, m in heard:
        if ticks[0][0] < sent < ticks[-1][0]:      # within the ticks heard (every one from the first on)
            lags.append([t for s, t in ticks if s <= sent][-1] - ns(m.header.stamp))
    lags.sort()
    print('encoder: %d of %d lags are %g s, the median %g s' % (lags.count(int(delay * 1e9)), len(lags), delay,
                                                                lags[len(lags) // 2] * 1e-9))
    # the median (on a machine busy enough to reorder the two topics' sends, some lags read wrong)
    assert len(lags) > 100 and lags[len(lags) // 2] == int(delay * 1e9)


def test_velocity_mode_follows_commands_and_the_watchdog_stops_the_servo(nodes, probe):
    timeout = 0.2
    _, encoder, command = start_sim(nodes, probe, command_mode='velocity', command_timeout=timeout)
    # a speed that changes with every command, so that the last one shows as the final plateau; 20 commands
    # below 0.7 rad/s, each held at most ``timeout`` (the watchdog stops the servo when the test is slow to
    # send the next), cannot reach the end stop at 3.5 rad
    for k in range(20):
        command.publish(Float64(data=0.5 + 0.01 * k))
        time.sleep(0.02)
    last = 0.5 + 0.01 * 19

    def settled():
        top = [r for r in readings(probe) if abs(r[2] - last) < 0.005]
        return top and sim_now(encoder) > top[-1][0] + timeout + 0.5
    probe.wait_for(settled, 60, 'the servo to run at the last command and stop')
    heard = readings(probe)
    found = stop_after_last_command(heard)
    assert found is not None, heard[-40:]
    plateau, speed, stopped_at, _ = found
    print('last command %.3f rad/s held from %.3f s, at rest %.3f s later' % (speed, plateau, stopped_at - plateau))
    assert speed == pytest.approx(last, abs=0.005), heard[-40:]
    assert max(r[2] for r in heard) == pytest.approx(last, abs=0.005) and max(r[1] for r in heard) < 3.4
    # the last command reached the servo within one encoder period before the plateau's first reading; the
    # watchdog stops it ``timeout`` after that command, to the step
    period = 0.01
    assert timeout - 2 * period <= stopped_at - plateau <= timeout + 2 * period + 0.005
    assert all(abs(r[2]) < 1e-3 for r in heard if r[0] >= stopped_at)


def test_position_mode_reaches_and_holds_the_target(nodes, probe):
    # without the watchdog (command_timeout 0): one command holds, whatever the test's own pace
    _, encoder, command = start_sim(nodes, probe, command_mode='position', initial_position=0.2,
                                    command_timeout=0.0)
    assert encoder[-1][2].position[0] == pytest.approx(0.2, abs=1e-6)
    command.publish(Float64(data=1.0))
    probe.wait_for(lambda: any(r[1] > 0.2 + 1e-3 for r in readings(probe)), 30, 'the servo to move')
    moved = next(r[0] for r in readings(probe) if r[1] > 0.2 + 1e-3)
    probe.wait_for(lambda: sim_now(encoder) >= moved + 2.0, 30, '2 s of sim time')
    heard = readings(probe)
    # a first-order servo at 8 /s: 90 % of the 0.8 rad step 0.29 s after it set off (0.35 s allowed for the
    # torque-limited start), within 0.01 rad after 0.7 s (0.003 expected), then held there at rest
    assert any(r[1] >= 0.92 for r in heard if r[0] <= moved + 0.35), [r for r in heard if r[0] <= moved + 0.4]
    reached = [r for r in heard if r[0] >= moved + 0.7]
    assert reached and all(abs(r[1] - 1.0) < 0.01 for r in reached), reached[:3]
    assert all(abs(r[1] - 1.0) < 1e-3 and abs(r[2]) < 0.01 for r in heard if r[0] >= moved + 1.5)


@pytest.mark.parametrize('signum', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_a_stop_signal_ends_the_node_in_time(nodes, probe, signum):
    """The node's own stop (its run summary said) within ``SHUTDOWN_DEADLINE`` of the signal, by the line's
    own stamp; the process gone within that and the teardown's bound, with status 0."""
    from tutorial_controller.ros2.node import SHUTDOWN_DEADLINE, TEARDOWN_DEADLINE
    node, _, _ = start_sim(nodes, probe)
    signalled = time.time()   # just before the signal: the stop's time is over-estimated, never under
    status, took = node.stop(signum)
    assert status == 0 and took < SHUTDOWN_DEADLINE + TEARDOWN_DEADLINE, (status, took, node.output()[-1000:])
    summary = re.search(r'\[INFO\] \[(\d+\.\d+)\] \[servo_sim\]: servo_sim: ran', node.output())
    assert summary, node.output()[-1000:]   # the run summary was still said
    assert float(summary.group(1)) - signalled < SHUTDOWN_DEADLINE, (float(summary.group(1)) - signalled)
