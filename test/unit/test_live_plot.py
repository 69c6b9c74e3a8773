"""live_plot's field paths and sample window (no master)."""
import pytest
from geometry_msgs.msg import Vector3
from sensor_msgs.msg import JointState

from tutorial_controller.lab.live_plot import Series, field_value, split_field

TOPICS = ['/control/error', '/air2/odom', '/air2/odom_raw', '/sensor/encoder/servo']


def test_the_longest_published_topic_prefix_wins():
    assert split_field('/control/error/x', TOPICS) == ('/control/error', ['x'])
    assert split_field('air2/odom/twist/twist/linear/x', TOPICS) == ('/air2/odom', ['twist', 'twist', 'linear', 'x'])
    assert split_field('/sensor/encoder/servo/position/0', TOPICS) == ('/sensor/encoder/servo', ['position', 0])


def test_an_unknown_topic_or_a_missing_field_is_refused():
    with pytest.raises(ValueError):
        split_field('/nowhere/x', TOPICS)
    with pytest.raises(ValueError):
        split_field('/control/error', TOPICS)    # the topic alone names no field


def test_field_values():
    assert field_value(Vector3(1.0, 2.0, 3.0), ['z']) == 3.0
    state = JointState(name=['servo_joint'], position=[0.25])
    assert field_value(state, ['position', 0]) == 0.25
    for bad in (['position', 3], ['name', 0], ['nope'], ['header']):
        with pytest.raises(ValueError):
            field_value(state, bad)


def test_series_keeps_its_window():
    series = Series('x', window=1.0)
    for i in range(30):
        series.add(0.1 * i, float(i))
    samples = series.snapshot()
    assert samples[0][0] >= 2.9 - 1.0 - 1e-9 and samples[-1] == (pytest.approx(2.9), 29.0)
    everything = Series('x')
    for i in range(30):
        everything.add(0.1 * i, float(i))
    assert len(everything.snapshot()) == 30
