"""The goal lifecycle (``control.lifecycle``), table-driven: every event sequence the servers' rostests drive
(goals, preemption, cancel, floods, stamp order, bad goals and readings, a law that raises, liveness, restarts,
shutdown) and more, through a real ``Readings`` and a recording controller, in milliseconds, with no master.

Each scenario is a list of steps: an event, then the actions it must produce, written compactly:
``cmd X`` (a command; ``safe`` is the controller's safe one), ``accept g``, ``fb g``, ``end g STATE: reason``,
``log: text``. Times are ms of ROS time (``t``) and wall time (``w``)."""
import collections

import pytest

from tutorial_controller.control.controller import Controller
from tutorial_controller.control.lifecycle import (Accept, Command, End, Feedback, GoalLifecycle, Log, Outcome,
                                                   Step)
from tutorial_controller.control.readings import Readings, Sensor

PERIOD_MS = 10
MS = 1000000
LIVENESS_S = 2.0
Goal = collections.namedtuple('Goal', 'name x')


class Wall(object):
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


class Recorder(Controller):
    """A controller whose hooks record their calls; a goal named 'bad' is refused, x 'raise' raises in
    update, 'raise-start' in starting, 'done' succeeds at its second step."""

    def __init__(self, wall):
        readings = Readings([Sensor('position', 'position reading', 'encoder')], wall=wall)
        Controller.__init__(self, readings, sensor_timeout=0.5, clock=None)
        self.calls = []
        self.steps = 0

    def validate(self, goal):
        return 'goal %s is bad' % goal.name if goal.name == 'bad' else None

    def starting(self, goal, measurement, restarted):
        self.calls.append(('starting', goal.name, measurement[0], restarted))
        if goal.x == 'raise-start':
            raise RuntimeError('no start')

    def update(self, goal, now, measurement, dt):
        self.calls.append(('update', goal.name, round(dt, 6)))
        if goal.x == 'raise':
            raise ValueError('boom')
        self.steps += 1
        if goal.x == 'done' and dt > 0:
            return Step(goal.name, {'position': measurement[0]}, Outcome.SUCCEEDED, 'settled')
        return Step(goal.name, {'position': measurement[0]})

    def stopping(self):
        return 'safe'


def text(action):
    kind = type(action)
    if kind is Command:
        return 'cmd %s' % action.payload
    if kind is Accept:
        return 'accept %s' % action.handle
    if kind is Feedback:
        return 'fb %s' % action.handle
    if kind is End:
        return 'end %s %s: %s' % (action.handle, action.outcome.name, action.reason)
    if kind is Log:
        return 'log: %s' % action.text
    raise AssertionError(action)


class Harness(object):
    def __init__(self):
        self.wall = Wall()
        self.controller = Recorder(self.wall)
        self.lifecycle = GoalLifecycle(self.controller, self.controller.readings, PERIOD_MS * MS, LIVENESS_S,
                                       describe=lambda g: g.name)
        self.stamps = {}

    def reading(self, t_ms, value=0.0):
        self.controller.readings.put('position', value, t_ms / 1000.0)

    def run(self, event, *args):
        lifecycle = self.lifecycle
        if event == 'goal':          # name, t ms (now), [stamp ms], [x]
            name, t = args[0], args[1]
            stamp = args[2] if len(args) > 2 else t
            x = args[3] if len(args) > 3 else 1.0
            actions = lifecycle.goal_received(name + '-id', name, Goal(name.split('-')[0] if name.startswith('bad')
                                                                      else name, x), stamp * MS, t * MS)
        elif event == 'cancel':
            actions = lifecycle.cancel_requested(args[0] + '-id')
        elif event == 'tick':        # t ms, [wall s]
            if len(args) > 1:
                self.wall.now = args[1]
            actions = lifecycle.tick(args[0] * MS, self.wall.now)
        elif event == 'jump':
            actions = lifecycle.clock_jumped(args[0] * MS)
        elif event == 'shutdown':
            actions = lifecycle.shutdown()
        else:
            raise AssertionError(event)
        return [text(a) for a in actions]


def play(script):
    """Runs a scenario: ('reading', t[, value]) puts a reading; any other step is (event, args..., [actions])."""
    h = Harness()
    for line in script:
        if line[0] == 'reading':
            h.reading(*line[1:])
            continue
        *call, expected = line
        assert h.run(*call) == expected, call
    return h


SCENARIOS = {
    'a goal from idle: taken at once, its first command and feedback in the same event': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
    ],
    'steps on the grid; a late thread skips the steps it missed': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('tick', 14, []),
        ('reading', 14),
        ('tick', 15, ['cmd g1', 'fb g1']),
        ('reading', 40),
        ('tick', 47, ['cmd g1', 'fb g1']),      # 25, 35, 45 were due: one step, then on to 55
        ('tick', 54, []),
        ('tick', 55, ['cmd g1', 'fb g1']),
    ],
    'a new goal preempts: the old one PREEMPTED without a safe command, the new first command at once': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('reading', 20),
        ('goal', 'g2', 21, ['end g1 PREEMPTED: preempted by a new goal', 'accept g2', 'cmd g2', 'fb g2',
                            'log: goal g1 preempted by a new goal g2']),
        ('tick', 30, []),
        ('tick', 31, ['cmd g2', 'fb g2']),
    ],
    'a cancel: the safe command, then the terminal state, then the log line': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('cancel', 'g1', ['cmd safe', 'end g1 CANCELED: canceled by a client', 'log: goal g1 preempted: canceled by a client']),
        ('tick', 15, []),
        ('cancel', 'g1', []),                   # ended already
        ('cancel', 'nobody', []),
    ],
    'a flood: a goal within a period of the last one waits for the next step of the grid, the newest wins': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('goal', 'g2', 8, []),
        ('goal', 'g3', 9, ['end g2 PREEMPTED: canceled because another goal was received']),
        ('tick', 12, []),
        ('tick', 15, ['end g1 PREEMPTED: preempted by a new goal', 'accept g3', 'cmd g3', 'fb g3',
                      'log: goal g1 preempted by a new goal g3']),
        ('goal', 'g4', 26, ['end g3 PREEMPTED: preempted by a new goal', 'accept g4', 'cmd g4', 'fb g4',
                            'log: goal g3 preempted by a new goal g4']),
    ],
    'a waiting goal canceled before it started: it ends, the running goal runs on': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('goal', 'g2', 8, []),
        ('cancel', 'g2', ['end g2 CANCELED: canceled before it started']),
        ('tick', 15, ['cmd g1', 'fb g1']),
    ],
    'the goal it was to replace ended first: the waiting goal is taken at the next tick': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('goal', 'g2', 8, []),
        ('cancel', 'g1', ['cmd safe', 'end g1 CANCELED: canceled by a client', 'log: goal g1 preempted: canceled by a client']),
        ('tick', 9, ['accept g2', 'cmd g2', 'fb g2']),
    ],
    'stamp order: a goal stamped before the one held is canceled on arrival, an equal stamp is taken': [
        ('reading', 0),
        ('goal', 'g1', 50, 40, ['accept g1', 'cmd g1', 'fb g1']),
        ('goal', 'g2', 70, 39, ['end g2 PREEMPTED: canceled because another goal was received']),
        ('goal', 'g3', 71, 40, ['end g1 PREEMPTED: preempted by a new goal', 'accept g3', 'cmd g3', 'fb g3',
                                'log: goal g1 preempted by a new goal g3']),
    ],
    'a bad goal: ABORTED with its reason and the actuator safe; the server takes the next one': [
        ('reading', 0),
        ('goal', 'bad', 5, ['accept bad', 'cmd safe', 'end bad ABORTED: goal bad is bad', 'log: goal bad aborted: goal bad is bad']),
        ('goal', 'g2', 30, ['accept g2', 'cmd g2', 'fb g2']),
    ],
    'no reading yet: the goal ends ABORTED saying so': [
        ('goal', 'g1', 5, ['accept g1', 'cmd safe', 'end g1 ABORTED: no position reading yet',
                           'log: goal g1 aborted: no position reading yet']),
    ],
    'a law that raises ends its goal ABORTED; the server goes on': [
        ('reading', 0),
        ('goal', 'g1', 5, 5, 'raise', ['accept g1', 'cmd safe', 'end g1 ABORTED: control law failed: boom',
                                       'log: goal g1 aborted: control law failed: boom']),
        ('goal', 'g2', 30, 30, 'raise-start', ['accept g2', 'cmd safe', 'end g2 ABORTED: control law failed: no start',
                                                'log: goal g2 aborted: control law failed: no start']),
        ('goal', 'g3', 40, ['accept g3', 'cmd g3', 'fb g3']),
    ],
    'a law that says the goal is done: its command, then the safe one and SUCCEEDED': [
        ('reading', 0),
        ('goal', 'g1', 5, 5, 'done', ['accept g1', 'cmd g1', 'fb g1']),
        ('tick', 15, ['cmd g1', 'fb g1', 'cmd safe', 'end g1 SUCCEEDED: settled', 'log: goal g1 succeeded: settled']),
        ('tick', 25, []),
    ],
    'liveness: ROS time that stands still for the timeout, on the wall clock, aborts the goal': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('tick', 5, 0.1, []),
        ('tick', 5, 1.0, []),
        ('tick', 5, 2.2, ['cmd safe', 'end g1 ABORTED: ROS time stood still at 0.005 s for 2.10 wall s (~liveness_timeout 2 s)',
                          'log: goal g1 aborted: ROS time stood still at 0.005 s for 2.10 wall s (~liveness_timeout 2 s)']),
    ],
    'liveness: a sensor silent on the wall clock aborts the goal while ROS time runs': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('tick', 6, 2.5, ['cmd safe', 'end g1 ABORTED: encoder silent for 2.50 wall s (~liveness_timeout 2 s)',
                          'log: goal g1 aborted: encoder silent for 2.50 wall s (~liveness_timeout 2 s)']),
    ],
    'a jump back: the goal ABORTED, the old readings dropped, the next goal waits for the new world': [
        ('reading', 5000),
        ('goal', 'g1', 5005, ['accept g1', 'cmd g1', 'fb g1']),
        ('jump', 2, ['cmd safe', 'end g1 ABORTED: ROS time jumped back to 0.002 s (simulator restart?): goal ended',
                     'log: goal g1 aborted: ROS time jumped back to 0.002 s (simulator restart?): goal ended']),
        ('goal', 'g2', 3, ['accept g2', 'cmd safe', 'end g2 ABORTED: no position reading yet',
                           'log: goal g2 aborted: no position reading yet']),
        ('reading', 4),
        ('goal', 'g3', 5, ['accept g3', 'cmd g3', 'fb g3']),
    ],
    'a jump back without a goal: the safe command; a waiting goal from the old world is aborted': [
        ('jump', 2, ['cmd safe']),
        ('reading', 3),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('goal', 'g2', 8, []),
        ('jump', 1, ['cmd safe', 'end g1 ABORTED: ROS time jumped back to 0.001 s (simulator restart?): goal ended',
                     'log: goal g1 aborted: ROS time jumped back to 0.001 s (simulator restart?): goal ended',
                     'accept g2', 'end g2 ABORTED: ROS time jumped back to 0.001 s (simulator restart?): goal ended',
                     'log: goal g2 aborted: ROS time jumped back to 0.001 s (simulator restart?): goal ended']),
    ],
    'a jump back forgets the old goals stamps: a goal stamped before them is taken': [
        ('reading', 9000),
        ('goal', 'g1', 9000, ['accept g1', 'cmd g1', 'fb g1']),
        ('jump', 10, ['cmd safe', 'end g1 ABORTED: ROS time jumped back to 0.010 s (simulator restart?): goal ended',
                      'log: goal g1 aborted: ROS time jumped back to 0.010 s (simulator restart?): goal ended']),
        ('reading', 11),
        ('goal', 'g2', 12, ['accept g2', 'cmd g2', 'fb g2']),
    ],
    'shutdown: the running goal ABORTED and the actuator safe; every later goal too': [
        ('reading', 0),
        ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1']),
        ('shutdown', ['cmd safe', 'end g1 ABORTED: server shutting down', 'log: goal g1 aborted: server shutting down']),
        ('tick', 15, []),
        ('goal', 'g2', 20, ['accept g2', 'end g2 ABORTED: server shutting down', 'log: goal g2 aborted: server shutting down']),
    ],
}


@pytest.mark.parametrize('name', sorted(SCENARIOS))
def test_scenario(name):
    play(SCENARIOS[name])


def test_the_step_sees_the_time_since_the_last_step_and_starts_with_none():
    h = play(SCENARIOS['steps on the grid; a late thread skips the steps it missed'])
    assert [c for c in h.controller.calls if c[0] == 'update'] == [
        ('update', 'g1', 0.0), ('update', 'g1', 0.01), ('update', 'g1', 0.032), ('update', 'g1', 0.008)]


def test_a_new_world_starts_the_next_goal_afresh_once():
    h = play(SCENARIOS['a jump back: the goal ABORTED, the old readings dropped, the next goal waits for the new world'])
    starts = [c for c in h.controller.calls if c[0] == 'starting']
    assert starts == [('starting', 'g1', 0.0, False), ('starting', 'g3', 0.0, True)]
    h.reading(16)
    h.run('goal', 'g4', 17)
    assert [c for c in h.controller.calls if c[0] == 'starting'][-1] == ('starting', 'g4', 0.0, False)


def test_preempting_keeps_the_readings_stepping_and_liveness_of_the_running_goal():
    """From idle the sensor ages restart; a goal taken over from another keeps counting silence."""
    h = play([('reading', 0), ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1'])])
    h.wall.now = 1.5
    h.run('goal', 'g2', 16)
    assert h.run('tick', 26, 2.1)[:2] == ['cmd safe', 'end g2 ABORTED: encoder silent for 2.10 wall s '
                                          '(~liveness_timeout 2 s)']


def test_a_controller_whose_safe_command_raises_still_ends_the_goal():
    h = Harness()
    h.reading(0)
    h.run('goal', 'g1', 5)

    def broken():
        raise RuntimeError('no angle')
    h.controller.stopping = broken
    assert h.run('cancel', 'g1') == ['end g1 CANCELED: canceled by a client', 'log: goal g1 preempted: canceled by a client']


def test_a_silent_sensor_aborts_at_the_step_its_silence_passes_the_timeout():
    """Silence grows only over the steps the server runs (falling behind the clock is not silence)."""
    h = play([('reading', 0), ('goal', 'g1', 5, ['accept g1', 'cmd g1', 'fb g1'])])
    assert h.run('tick', 900) == ['cmd g1', 'fb g1']   # 0.9 s since the reading, but one step: 0.025 s
    for t in range(905, 1385, 10):            # then 10 ms more per step: 0.030 s at 905 ... 0.500 s at 1375
        assert h.run('tick', t) == ['cmd g1', 'fb g1'], t
    assert h.run('tick', 1385)[:2] == ['cmd safe', 'end g1 ABORTED: encoder silent for 0.510 s (~sensor_timeout '
                                       '0.500 s; its last reading came 0.000 wall s ago)']


def test_when_to_wake():
    h = Harness()
    assert h.lifecycle.wake_up_ns() is None and not h.lifecycle.waiting_for_step()
    assert h.lifecycle.wake_up_ns(7 * MS) == 7 * MS   # idle: the status heartbeat's
    h.reading(0)
    h.run('goal', 'g1', 5)
    assert h.lifecycle.wake_up_ns(7 * MS) == 15 * MS   # a goal's wake-ups are its steps only
    h.run('goal', 'g2', 8)
    assert h.lifecycle.waiting_for_step()
    h.run('tick', 15)
    assert not h.lifecycle.waiting_for_step() and h.lifecycle.wake_up_ns() == 25 * MS
    h.run('cancel', 'g2')
    assert h.lifecycle.wake_up_ns() is None
