"""Sensor freshness (readings.Readings): what makes a reading unfit to control with, in ROS seconds."""
from tutorial_controller.readings import Readings, Sensor


def two_sensors():
    return Readings([Sensor('odom', 'odom reading', 'odom'), Sensor('imu', 'imu reading', 'imu')])


def test_none_yet_then_fresh_in_sensor_order():
    r = two_sensors()
    assert r.fresh(1.0, 0.5) == (None, 'no odom reading yet')
    r.put('imu', 0.2, 1.0)
    assert r.fresh(1.0, 0.5) == (None, 'no odom reading yet')
    r.put('odom', 0.1, 1.0)
    assert r.fresh(1.2, 0.5) == ([0.1, 0.2], None)


def test_silent_beyond_the_timeout_and_not_before():
    r = two_sensors()
    r.put('odom', 0.1, 10.0)
    r.put('imu', 0.2, 10.4)
    assert r.fresh(10.5, 0.5) == ([0.1, 0.2], None)          # 0.5 s old: still fit
    values, problem = r.fresh(10.51, 0.5)
    assert values is None and problem == 'odom silent for 0.510 s (~sensor_timeout 0.500 s)'
    r.put('odom', 0.3, 10.5)
    assert r.fresh(10.6, 0.5)[1] is None
    assert r.latest('odom') == 0.3


def test_the_clock_is_read_after_the_readings():
    # a reading that comes in while the step reads the clock is not in this step's snapshot, so it cannot
    # look like one from after a jump back
    r = two_sensors()
    r.put('odom', 0.1, 10.0)
    r.put('imu', 0.2, 10.0)

    def clock():   # ROS time reads 10.01; a reading comes in just after, when the clock has moved on
        r.put('odom', 0.3, 10.02)
        return 10.01
    assert r.fresh(10.0, 0.5, clock=clock) == ([0.1, 0.2], None)   # read in the other order: "jumped back"
    assert r.fresh(10.01, 0.5, clock=lambda: 10.02) == ([0.3, 0.2], None)


def test_a_reading_from_after_now_is_the_old_worlds_unless_it_just_came_in():
    r = two_sensors()
    r.put('odom', 0.1, 50.0)
    r.put('imu', 0.2, 50.0)
    assert r.fresh(2.0, 0.5) == (None, 'no odom reading since ROS time jumped back')
    # taken a moment after ``now`` was read, and the clock has reached it since: fresh
    assert r.fresh(49.99, 0.5, clock=lambda: 50.0) == ([0.1, 0.2], None)
    assert sorted(r.drop_after(2.0)) == ['imu', 'odom']
    assert r.fresh(2.0, 0.5) == (None, 'no odom reading yet') and r.latest('odom') is None
