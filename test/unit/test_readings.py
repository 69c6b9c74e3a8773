"""Sensor freshness (control.readings.Readings): what makes a reading unfit to control with, in ROS seconds."""
from tutorial_controller.control.readings import Readings, Sensor


def two_sensors(wall=lambda: 100.0):
    return Readings([Sensor('odom', 'odom reading', 'odom'), Sensor('imu', 'imu reading', 'imu')], wall=wall)


def test_none_yet_then_fresh_in_sensor_order():
    r = two_sensors()
    assert r.fresh(1.0, 0.5) == (None, 'no odom reading yet')
    r.put('imu', 0.2, 1.0)
    assert r.fresh(1.0, 0.5) == (None, 'no odom reading yet')
    r.put('odom', 0.1, 1.0)
    assert r.fresh(1.2, 0.5) == ([0.1, 0.2], None)


def test_silent_beyond_the_timeout_and_not_before():
    wall = [100.0]
    r = two_sensors(wall=lambda: wall[0])
    r.put('odom', 0.1, 10.0)
    r.put('imu', 0.2, 10.4)
    assert r.fresh(10.5, 0.5) == ([0.1, 0.2], None)          # 0.5 s old: still fit
    wall[0] = 100.1
    values, problem = r.fresh(10.51, 0.5)
    assert values is None and problem == ('odom silent for 0.510 s (~sensor_timeout 0.500 s; its last reading came '
                                   '0.100 wall s ago)')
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


def test_no_older_than_the_wall_clock_allows():
    # ROS time at 5x, as the clock measured it; the sensor spoke only once before (no history of its own)
    wall, pace = [1.0], [5.0]
    r = Readings([Sensor('enc', 'encoder reading', 'encoder')], wall=lambda: wall[0])
    r.pace_from(lambda: pace[0])
    # the process saw ROS time late: a reading 4 wall ms old, put at ROS 5.0 while the clock was at 5.6
    r.put('enc', 99, 5.0)
    wall[0] = 1.004
    assert r.fresh(5.6, 0.5) == ([99], None)          # 0.6 ROS s by the stamps; 4 wall ms at 5x: 0.04 s
    # a dead sensor is found as before: 0.2 wall s at 5x, 1 ROS s
    wall[0] = 1.2
    values, problem = r.fresh(6.0, 0.5)
    assert values is None and problem.startswith('encoder silent for 1.000 s'), problem
    # far on in ROS time it is the wall age that bounds it: 0.2 wall s x the pace 5 x the margin 2
    values, problem = r.fresh(10.0, 0.5)
    assert values is None and problem.startswith('encoder silent for 2.000 s'), problem
    # the bound holds at a goal's first step too (stepping from idle)
    wall[0] = 1.004
    r.stepping(5.6, 0.01)
    assert r.fresh(5.6, 0.5) == ([99], None)


def test_without_a_pace_the_age_is_the_ros_age():
    wall = [0.104]
    r = Readings([Sensor('enc', 'encoder reading', 'encoder')], wall=lambda: wall[0])
    r.put('enc', 2, 5.5)
    assert r.fresh(6.1, 0.5)[1].startswith('encoder silent for 0.600 s')   # no pace_from: unknown
    r.pace_from(lambda: None)                                                # the clock has too little history
    assert r.fresh(6.1, 0.5)[1].startswith('encoder silent for 0.600 s')
