"""The dashboard's model (pure): the goal log as an action server's topics tell it, the step record and
its figures (the package's step_metrics), AIR-2's unrolled path."""
import math

from tutorial_controller.dashboard.model import GoalLog, StepRecord, UnrolledPath, json_figures
from tutorial_controller.dashboard.step_metrics import step_metrics


def test_goal_log_follows_goal_status_result():
    log = GoalLog(keep=3)
    assert log.on_goal('a', 1.0, 1.0)
    assert log.on_status([('a', 'ACTIVE', 'accepted')])
    assert not log.on_status([('a', 'ACTIVE', 'accepted')])   # nothing new
    assert log.active()['id'] == 'a'
    log.on_goal('b', 2.0, -0.5)
    assert log.on_result('a', 'PREEMPTED', 'preempted by a new goal')
    # a status array sent before the result, arriving after it, does not bring the goal back
    assert not log.on_status([('a', 'ACTIVE', 'accepted')])
    assert log.on_status([('a', 'ACTIVE', 'accepted'), ('b', 'ACTIVE', 'accepted')])   # b changed
    goals = log.snapshot()
    assert [g['id'] for g in goals] == ['b', 'a']
    assert goals[1]['state'] == 'PREEMPTED' and goals[1]['text'] == 'preempted by a new goal'
    assert goals[0]['target'] == -0.5 and goals[0]['state'] == 'ACTIVE'
    assert log.active()['id'] == 'b'


def test_goal_log_keeps_the_last_few_and_skips_old_finished_ones():
    log = GoalLog(keep=2)
    for name in 'abc':
        log.on_goal(name, 0.0, 0.0)
    assert [g['id'] for g in log.snapshot()] == ['c', 'b']
    # a goal heard of only through status: added while active, not when long finished
    assert not log.on_status([('old', 'SUCCEEDED', 'done')])
    assert log.on_status([('other', 'ACTIVE', '')])
    assert log.snapshot()[0] == {'id': 'other', 'target': None, 'stamp': None, 'state': 'ACTIVE', 'text': ''}
    log.forget()
    assert log.snapshot() == [] and log.active() is None


def first_order(setpoint, start, tau, times):
    return [setpoint + (start - setpoint) * math.exp(-t / tau) for t in times]


def test_step_record_figures_are_step_metrics_of_the_last_step():
    record = StepRecord()
    assert record.figures() is None
    times = [k * 0.01 for k in range(500)]
    for t, y in zip(times, first_order(0.0, 0.0, 0.2, times)):
        record.add(t, 0.0, y)
    later = [5.0 + t for t in times]
    response = first_order(1.0, 0.0, 0.3, times)
    for t, y in zip(later, response):
        record.add(t, 1.0, y)
    figures = record.figures()
    expected = step_metrics(later, response, start=0.0, setpoint=1.0)
    for key in ('rise_time', 'overshoot_pct', 'settling_time', 'steady_state_error'):
        assert figures[key] == expected[key]
    assert abs(figures['rise_time'] - 0.3 * math.log(9)) < 0.02
    assert abs(figures['duration'] - 4.99) < 1e-9


def test_step_record_starts_afresh_when_time_jumps_back_and_stays_bounded():
    record = StepRecord(max_samples=100)
    for k in range(300):
        record.add(10 + k * 0.01, 1.0, 0.5)
    assert len(record._times) <= 100
    version = record.version
    record.add(0.0, 1.0, 0.2)   # the simulator restarted: same setpoint, a new world
    assert record.version != version
    record.add(0.01, 1.0, 0.2)
    figures = record.figures()
    assert figures['start'] == 0.2 and figures['duration'] == 0.01


def test_unrolled_path_grows_by_steps_and_takes_new_points():
    path = UnrolledPath(7.5, min_step=0.009)
    radius = 7.55
    added = 0
    for k in range(101):   # 0.5 m of the unrolled map up a meridian, in steps of 5 mm
        latitude = k * 0.005 / 7.5
        added += path.add(radius * math.cos(latitude), 0.0, radius * math.sin(latitude))
    points = path.snapshot()
    assert added == len(points) == 51   # every other step: 10 mm >= 9 mm
    assert abs(points[-1][1] - 0.5) < 1e-4 and abs(points[-1][0]) < 1e-9
    assert path.take() == points
    assert path.take() == []
    path.clear()
    assert path.snapshot() == []


def test_json_figures_have_no_nan():
    assert json_figures({'a': float('nan'), 'b': None, 'c': 1.5}) == {'a': None, 'b': None, 'c': 1.5}
    assert json_figures(None) is None
