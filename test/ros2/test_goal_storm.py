"""A goal storm on the ROS 2 PID server, on the product's defaults (1 kHz /clock, real time): three client
processes send 200 goals each as fast as rclpy sends them (every 20th a NaN), while /cmd_pos comes at
200 Hz to the chapter's client (``TutorialClient``), from before the clients send until after. Every goal is answered (accepted or REJECTED) and
every accepted one ends; the chapter's client keeps up (the burst's last set-point runs soon after it, by
the writers' own stamps); afterwards the server steps at its rate; a second storm leaves its memory flat."""
import json
import math
import os
import subprocess
import sys

from std_msgs.msg import Float64

from conftest import ROOT
from servo_rig import ServoRig

CLIENTS, GOALS, BAD_EVERY = 3, 200, 20
CMD_POS_RATE_HZ = 200.0
CMD_POS_TAIL = 100   # /cmd_pos messages after every client has sent its goals, before the last set-point
PATIENCE_S = 60.0
LAST_SETPOINT = 0.777
QUIET_S = 1.0         # wall s of steps after the last set-point's first one, all on it
KEEP_UP_S = 0.5        # wall s from the burst's last /cmd_pos to the server's first step on it, at most
STEPS_KEPT = 0.9       # of the 100 Hz steps, over 3 s of sim time from 1 s after the storm (its 600 ended goals
                       # still kept for their results; the bench measures steps kept under load)
RSS_GROWTH_MB = 2.0    # the server's, over the second storm


def rss_mb(pid):
    with open('/proc/%d/status' % pid) as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0


def storm(rig, cmd_pos):
    """One storm: the clients' goals while /cmd_pos comes at its rate, from before they send until after
    every one has sent, then ``CMD_POS_TAIL`` more and the last set-point. Returns the clients' reports."""
    script = os.path.join(ROOT, 'test', 'ros2', 'storm_client.py')
    clients = [subprocess.Popen([sys.executable, script, 'pid_control', str(GOALS), str(BAD_EVERY), str(PATIENCE_S)],
                                stdout=subprocess.PIPE, text=True) for _ in range(CLIENTS)]
    state = {'k': 0, 'tail': None, 'done': False}

    def publish():
        k = state['k']
        state['k'] += 1
        if state['tail'] is None:
            cmd_pos.publish(Float64(data=0.3 * math.sin(0.05 * k)))
        elif state['tail'] > 0:
            state['tail'] -= 1
            cmd_pos.publish(Float64(data=0.3 * math.sin(0.05 * k)))
        elif not state['done']:
            cmd_pos.publish(Float64(data=LAST_SETPOINT))
            state['done'] = True
            timer.cancel()   # on the executor's thread, which calls it
    timer = rig.probe.node.create_timer(1.0 / CMD_POS_RATE_HZ, publish)
    try:
        for process in clients:   # each says 'sent' once its goals are out
            line = process.stdout.readline()
            assert line.strip() == 'sent', line
        state['tail'] = CMD_POS_TAIL
        rig.probe.wait_for(lambda: state['done'], 30, 'the end of the /cmd_pos burst')
    finally:
        rig.probe.cancel(timer)
    reports = []
    for process in clients:   # read through the pipe's buffer, which 'sent' was read from
        assert process.wait(timeout=PATIENCE_S * 3) == 0
        out = process.stdout.read()
        reports.append(json.loads(out.strip().splitlines()[-1]))
    return reports, state['k']


def check_reports(reports):
    for report in reports:
        assert report['sent'] == GOALS, report
        assert report['answered'] == GOALS, report   # accepted or REJECTED, none left without an answer
        assert report['rejected'] == GOALS // BAD_EVERY, report
        assert sum(report['ended'].values()) == report['accepted'], report   # every accepted goal ended


def burst(rig, cmd_pos, count):
    """``count`` /cmd_pos messages at the storm's rate, the last one ``LAST_SETPOINT``."""
    state = {'k': 0}

    def publish():
        k = state['k']
        if k < count:
            cmd_pos.publish(Float64(data=LAST_SETPOINT if k == count - 1 else 0.3 * math.sin(0.05 * k)))
            state['k'] += 1
        else:
            timer.cancel()   # on the executor's thread, which calls it
    timer = rig.probe.node.create_timer(1.0 / CMD_POS_RATE_HZ, publish)
    rig.probe.wait_for(lambda: state['k'] >= count, count / CMD_POS_RATE_HZ * 10 + 30, 'the /cmd_pos burst')


def last_setpoint_lag(rig, sent, sent_before):
    """Wall s from the last /cmd_pos message's send to the server's first step on it (both writers' own
    stamps), and the set-points the server stepped on in the ``QUIET_S`` after that step (only the last
    one, when no stale goal came after it)."""
    count = len(sent_before)

    def heard_last():
        return [s for s, _, m in rig.heard(sent)[count:] if m.data == LAST_SETPOINT]
    rig.probe.wait_for(heard_last, 30, 'the last /cmd_pos message, as the probe heard it')
    last_sent = heard_last()[-1]

    def on_it():
        return [s for s, _, m in rig.heard(rig.errors) if m.x == LAST_SETPOINT and s >= last_sent]
    rig.probe.wait_for(on_it, PATIENCE_S, "the burst's last set-point's first step")
    first = min(on_it())
    rig.probe.wait_for(lambda: rig.heard(rig.errors)[-1][0] - first >= QUIET_S * 1e9, 30, 'the steps after it')
    later = {m.x for s, _, m in rig.heard(rig.errors) if s >= first}
    return (first - last_sent) / 1e9, later


def test_a_goal_storm_is_answered_whole_and_the_server_keeps_its_pace(nodes, probe):
    rig = ServoRig(nodes, probe)
    chapter_client = nodes('tutorial_controller.ros2.servo.client', args=['pid'])
    probe.wait_for(lambda: 'Got a Server' in chapter_client.output(), 60, "the chapter's client's server")
    sent = probe.listen(Float64, '/cmd_pos')
    cmd_pos = probe.publisher(Float64, '/cmd_pos')
    probe.wait_for(lambda: cmd_pos.get_subscription_count() >= 2, 30, 'the /cmd_pos readers')

    # the chapter's client alone under a 200 Hz burst: it keeps up, skipping to the newest set-point
    before = rig.heard(sent)
    burst(rig, cmd_pos, int(CMD_POS_RATE_HZ * 2))
    lag, later = last_setpoint_lag(rig, sent, before)
    print("a 2 s /cmd_pos burst at %g Hz: the last set-point stepped %.1f ms after it was sent"
          % (CMD_POS_RATE_HZ, lag * 1e3))
    assert lag <= KEEP_UP_S
    assert later == {LAST_SETPOINT}, later   # nothing stale after it

    before = rig.heard(sent)
    first, published = storm(rig, cmd_pos)
    print('storm 1: %d /cmd_pos messages; clients: %s' % (published, first))
    check_reports(first)
    # the chapter's client sent no stale set-point: once the last one runs, nothing else does
    lag, later = last_setpoint_lag(rig, sent, before)
    print("storm 1: the last set-point stepped %.1f ms after it was sent (behind the storm's goals)" % (lag * 1e3))
    assert later == {LAST_SETPOINT}, later

    # the server at its pace: its steps over 3 s of sim time, counted by the writer's sequence numbers
    settle = rig.sim_now()
    probe.wait_for(lambda: rig.sim_now() - settle >= 1.0, 30, '1 s of sim time')
    start_sim, start_written = rig.sim_now(), probe.written('/control/error')
    probe.wait_for(lambda: rig.sim_now() - start_sim >= 3.0, 30, '3 s of sim time')
    steps = probe.written('/control/error') - start_written
    span = rig.sim_now() - start_sim
    print('after the storm: %d steps in %.3f s of sim time' % (steps, span))
    assert steps >= STEPS_KEPT * 100.0 * span

    before = rss_mb(rig.server.process.pid)
    second, published = storm(rig, cmd_pos)
    print('storm 2: %d /cmd_pos messages; clients: %s' % (published, second))
    check_reports(second)
    after = rss_mb(rig.server.process.pid)
    print('server RSS %.1f MB before the second storm, %.1f MB after' % (before, after))
    assert after - before <= RSS_GROWTH_MB
