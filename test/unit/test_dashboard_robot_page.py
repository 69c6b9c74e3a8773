"""A dashboard side and its panels (pure): what a page gets when it connects and at each frame, from the
real models (frame buffer, goal log, step record, unrolled path), with no ROS."""
import math
import threading

from tutorial_controller.dashboard.frames import FRAME_RATE_HZ, FrameBuffer
from tutorial_controller.dashboard.model import GoalLog, StepRecord, UnrolledPath
from tutorial_controller.dashboard.panels import (EVERY_SECOND, METRICS_EVERY, Feedback, Gains, Goals, Latest, Path,
                                                  StepFigures)
from tutorial_controller.dashboard.robot_page import RESTART_TEXT, Request, RobotPage, Subscription


class Reported(object):
    """What a gains source holds (as ``links.GainsLink`` does once its client is connected)."""

    def __init__(self):
        self.reported, self.ranges, self.changed = {'kp': 1.5}, {'kp': (0.0, 100.0)}, threading.Event()


def goals_panel(up=True):
    log, changed = GoalLog(), threading.Event()
    return Goals(log, changed, lambda: up), log, changed


def types(messages):
    return [m['type'] for m in messages]


def test_opening_says_hello_then_the_history_then_each_panel():
    samples = FrameBuffer(('setpoint', 'position'))
    samples.add((1.0, 0.5, 0.1))
    samples.take()
    goals, log, _ = goals_panel()
    log.on_goal('g1', 1.0, 0.5)
    side = RobotPage({'page': 'servo', 'limits': (-1, 1)}, samples, [goals, Gains(Reported())], {})
    messages = side.opening()
    assert types(messages) == ['hello', 'history', 'goals', 'gains']
    assert messages[0] == {'type': 'hello', 'page': 'servo', 'limits': (-1, 1)}
    assert messages[1] == {'type': 'history', 't': [1.0], 'setpoint': [0.5], 'position': [0.1]}
    assert messages[2]['goals'][0]['id'] == 'g1' and messages[2]['server_up'] is True
    assert messages[3] == {'type': 'gains', 'reported': {'kp': 1.5}, 'ranges': {'kp': (0.0, 100.0)}}


def test_a_frame_sends_new_samples_and_nothing_when_there_are_none():
    samples = FrameBuffer(('v',))
    side = RobotPage({}, samples, [], {})
    assert side.frame(1) == []
    samples.add((1.0, 2.0))
    samples.add((1.1, 3.0))
    assert side.frame(2) == [{'type': 'samples', 't': [1.0, 1.1], 'v': [2.0, 3.0]}]
    assert side.frame(3) == []


def test_a_jump_back_of_ros_time_resets_the_page_then_its_path():
    samples, path = FrameBuffer(('v',)), UnrolledPath(7.5)
    side = RobotPage({}, samples, [Path(path)], {})
    samples.add((5.0, 0.0))
    path.add(7.5, 0.0, 0.0)
    assert types(side.frame(1)) == ['samples', 'path']
    assert types(side.frame(2)) == []
    samples.add((0.5, 1.0))   # the simulator restarted: its clock from 0
    messages = side.frame(3)
    assert messages[0] == {'type': 'reset', 'why': RESTART_TEXT}
    assert messages[1]['type'] == 'samples' and messages[1]['t'] == [0.5]
    assert messages[2] == {'type': 'path', 'points': [], 'reset': True}
    assert path.snapshot() == []


def test_the_path_whole_at_opening_then_its_new_points():
    path = UnrolledPath(7.5, min_step=0.002)
    panel = Path(path)
    path.add(7.5, 0.0, 0.0)
    assert panel.opening() == [{'type': 'path', 'points': path.snapshot(), 'reset': True}]
    assert panel.frame(1, False)[0]['points'] == path.snapshot()
    path.add(7.5, 0.0, 0.0005)   # less than min_step: not a new point
    assert panel.frame(2, False) == []
    path.add(7.5, 0.0, 0.01)
    assert panel.frame(3, False) == [{'type': 'path', 'points': [path.snapshot()[-1]], 'reset': False}]


def test_goals_go_when_changed_and_once_a_second():
    panel, log, changed = goals_panel(up=False)
    assert EVERY_SECOND == int(FRAME_RATE_HZ)
    assert panel.frame(1, False) == []
    log.on_goal('g1', 1.0, 0.5)
    changed.set()
    message, = panel.frame(2, False)
    assert message['goals'][0]['target'] == 0.5 and message['server_up'] is False
    assert not changed.is_set() and panel.frame(3, False) == []
    assert types(panel.frame(EVERY_SECOND, False)) == ['goals']   # a server going silent shows within a second
    assert panel.frame(EVERY_SECOND + 1, False) == []


def test_gains_go_when_the_server_reports():
    source = Reported()
    panel = Gains(source)
    assert panel.frame(1, False) == []
    source.reported = {'kp': 2.25}
    source.changed.set()
    assert panel.frame(2, False) == [{'type': 'gains', 'reported': {'kp': 2.25}, 'ranges': {'kp': (0.0, 100.0)}}]
    assert panel.frame(3, False) == []


def test_step_figures_every_second_while_samples_come():
    record = StepRecord()
    panel = StepFigures(record)
    assert panel.frame(METRICS_EVERY, False) == [{'type': 'metrics', 'figures': None}]   # not two samples yet
    for k in range(50):
        record.add(k * 0.1, 1.0, min(1.0, k * 0.05))
    assert panel.frame(METRICS_EVERY + 1, False) == []   # not a metrics frame
    message, = panel.frame(2 * METRICS_EVERY, False)
    assert message['figures']['setpoint'] == 1.0 and message['figures']['rise_time'] > 0
    assert panel.frame(3 * METRICS_EVERY, False) == []   # nothing new recorded


def test_step_figures_json_has_no_nan():
    record = StepRecord()
    panel = StepFigures(record, every=1)
    record.add(0.0, 1.0, 0.0)
    record.add(0.1, 1.0, 0.0)
    figures = panel.frame(1, False)[0]['figures']
    assert figures['rise_time'] is None and all(not (isinstance(v, float) and math.isnan(v)) for v in figures.values())


def test_feedback_the_newest_once():
    latest = Latest()
    panel = Feedback(latest)
    assert panel.frame(1, False) == []
    latest.put({'mode': 'linear', 'phase': 'driving'})
    latest.put({'mode': 'angular', 'phase': 'driving'})
    assert panel.frame(2, False) == [{'type': 'feedback', 'mode': 'angular', 'phase': 'driving'}]
    assert panel.frame(3, False) == []


def test_subscriptions_are_held_from_start_to_stop_and_work_runs_before_each_frame():
    calls = []

    class Held(object):
        def start(self):
            calls.append('start')

        def stop(self):
            calls.append('stop')

    class Counting(RobotPage):
        def before_frame(self, count):
            calls.append(count)

    side = Counting({}, FrameBuffer(('v',)), [], {}, Held())
    side.start()
    side.frame(7)
    side.stop()
    assert calls == ['start', 7, 'stop']
    RobotPage({}, FrameBuffer(('v',)), [], {}).start()   # holding nothing is fine


def test_the_interface_types():
    assert Subscription('t', object, print, 5).tcp_nodelay is True
    request = Request(print)
    assert request.limit is None and request.blocking is False
