"""Goals that wait under the flood rule on the rclpy PID server, as ROS 1's pid_flood and the lifecycle's rule:
a goal within one control period of the last goal taken waits for the next step of the grid, a newer one
replaces it, and a client may cancel it before it starts. Five clients (five rclpy action clients) each
send one goal of a burst within one period: every client gets its goal's end; the goal taken at once
(it takes over the running one, which ends ABORTED) is replaced at the next step of the grid by the newest
(ABORTED); the waiting goals a newer one replaced end ABORTED (ROS 2: preempted goals abort), the one
canceled while it waited CANCELED; none of them ever got a step. Judged on the server's own messages: its
per-step errors with their publication sequence numbers (which step followed which) and the goals' results.

The server runs at 2 Hz here (its default is 100 Hz; /clock and the real time factor are the product's):
the rule is the same at any rate, and a burst of goals each sent once the one before was answered, and a
cancel, fit within a 500 ms period on a busy 2-core machine (the probe's executor, a Python thread that also
takes the 1 kHz /clock, answers each goal in tens of ms), where they never would within 10 ms."""
from servo_rig import ServoRig

RATE = 2.0
BURST = [('takes over', -0.31), ('replaced', 0.32), ('canceled', -0.33), ('replaced', 0.34), ('newest', -0.35)]


def test_waiting_goals_replaced_or_canceled_each_get_their_end(nodes, probe):
    from rclpy.action import ActionClient
    rig = ServoRig(nodes, probe, server=[('rate', RATE)])
    clients = [ActionClient(probe.node, rig.action_type, 'pid_control') for _ in BURST]
    probe.wait_for(lambda: all(c.server_is_ready() for c in clients), 30, 'the clients matched')
    running = rig.send(0.3)
    probe.wait_for(lambda: sum(m.x == 0.3 for _, _, m in rig.heard(rig.errors)) >= 4, 10, 'a goal running')

    handles = []
    for client, (role, setpoint) in zip(clients, BURST):
        rig.client = client     # rig.send's client
        handle = rig.send(setpoint)
        assert handle.accepted, role
        handles.append(handle)
        if role == 'canceled':   # canceled while it waits, before the next goal comes
            rig.cancel(handle)
    probe.wait_for(lambda: any(m.x == BURST[-1][1] for _, _, m in rig.heard(rig.errors)), 10, 'the newest stepping')
    rig.cancel(handles[-1])
    ends = [rig.result(h) for h in handles]
    print('burst: %s' % ', '.join('%s %g: %s' % (role, s, end[0]) for (role, s), end in zip(BURST, ends)))
    # the burst fell within one period: the goal taken at once had one step only, and the very next step of
    # the server was the newest goal's, taken at the grid's step (no goal of the burst stepped in between)
    steps = [(n, m.x) for n, _, m in probe.numbered('/control/error')]
    first = [n for n, x in steps if x == BURST[0][1]]
    assert len(first) == 1, 'the goal taken at once stepped %d times: the burst took over one period' % len(first)
    newest = next(n for n, x in steps if x == BURST[-1][1])
    assert newest == first[0] + 1, (first, newest)
    for (role, setpoint) in BURST[1:-1]:
        assert not any(x == setpoint for _, x in steps), '%s goal %g got a step' % (role, setpoint)

    assert rig.result(running) == ('ABORTED', False)          # taken over by the burst's first goal
    assert ends[0] == ('ABORTED', False)                      # replaced at the grid's step by the newest
    assert ends[1] == ('ABORTED', False) and ends[3] == ('ABORTED', False)   # replaced while waiting
    assert ends[2] == ('CANCELED', False)                     # canceled while waiting
    assert ends[4] == ('CANCELED', False)                     # the newest ran until this test canceled it
    # the two take-overs' lines (the second within 1 s of the first: its reason's log budget writes it a
    # period later, with a count)
    for line in ('goal 0.3 preempted by a new goal -0.31', 'goal -0.31 preempted by a new goal -0.35',
                 'goal -0.35 preempted: canceled by a client'):
        probe.wait_for(lambda: line in rig.server.output(), 5, 'the line %r' % line)
