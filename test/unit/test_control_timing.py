"""The control thread's pure rules, without a master: the step grid, the /clock batch size, the clock
period estimate, wall-clock liveness, silence counted over the steps actually run, the log budget and the
coalesced status."""
import pytest

from tutorial_controller.control.liveness import Liveness
from tutorial_controller.control.timing import TimeFactorMeter, ClockMessagePeriod, StepGrid, messages_until
from tutorial_controller.control.readings import Readings, Sensor

MS = 1000000


class FakeWall(object):
    def __init__(self, now=100.0):
        self.now = now

    def __call__(self):
        return self.now


# --- StepGrid ------------------------------------------------------------------------------------
def test_steps_on_a_grid_from_the_goals_first_step():
    schedule = StepGrid(10 * MS)
    assert schedule.due_ns is None and not schedule.is_due(0)
    schedule.start(1003 * MS)
    assert schedule.due_ns == 1013 * MS
    assert not schedule.is_due(1012 * MS) and schedule.is_due(1013 * MS)
    schedule.advance(1013 * MS)
    assert schedule.due_ns == 1023 * MS
    schedule.advance(1025 * MS)           # a late step keeps the grid
    assert schedule.due_ns == 1033 * MS


def test_steps_missed_while_behind_are_skipped_not_run_back_to_back():
    schedule = StepGrid(10 * MS)
    schedule.start(0)
    schedule.advance(57 * MS)             # woke 4.7 periods late
    assert schedule.due_ns == 60 * MS
    schedule.stop()
    assert schedule.due_ns is None and not schedule.is_due(10 ** 12)


def test_while_steps_run_the_wake_ups_are_the_steps():
    # the status heartbeat due first does not wake the control thread off the step grid (the /clock
    # receive thread would then wake a period late for the next step: a lost step in goal floods)
    schedule = StepGrid(10 * MS)
    assert schedule.wake_up_ns(1005 * MS) == 1005 * MS        # no steps: the status's
    assert schedule.wake_up_ns(None) is None
    schedule.start(1003 * MS)
    assert schedule.wake_up_ns(1005 * MS) == 1013 * MS        # the status is due first: still the step
    assert schedule.wake_up_ns(1020 * MS) == 1013 * MS
    assert schedule.wake_up_ns(None) == 1013 * MS
    schedule.stop()
    assert schedule.wake_up_ns(1020 * MS) == 1020 * MS


def test_a_schedule_needs_a_period():
    with pytest.raises(ValueError):
        StepGrid(0)


# --- messages_until -----------------------------------------------------------------------------------
def test_messages_until_the_next_step():
    assert messages_until(1010 * MS, 1000 * MS, 1 * MS, 10) == 10
    assert messages_until(1010 * MS, 1007 * MS, 1 * MS, 10) == 3
    assert messages_until(1010 * MS, 1007 * MS + 500000, 1 * MS, 10) == 3   # rounded up: never early
    assert messages_until(1010 * MS, 1010 * MS, 1 * MS, 10) == 1           # due: the next message
    assert messages_until(2000 * MS, 1000 * MS, 1 * MS, 10) == 10          # capped at one period
    assert messages_until(None, 1000 * MS, 1 * MS, 10) == 10               # no goal: one period
    assert messages_until(1010 * MS, 1000 * MS, None, 10) == 1             # period unknown: every message


# --- ClockMessagePeriod ----------------------------------------------------------------------------------------
def test_clock_period_from_times_and_bytes():
    period = ClockMessagePeriod(message_bytes=12)
    assert period.observe(1000 * MS, 100) is None
    assert period.observe(1010 * MS, 100 + 10 * 12) == 1 * MS     # ten messages in 10 ms
    assert period.observe(1030 * MS, 100 + 20 * 12) == 2 * MS     # a late batch: still per message
    assert period.observe(5 * MS, 20) is None                     # a jump back / a new connection


# --- Liveness ------------------------------------------------------------------------------------------
def test_liveness_ros_time_standing_still():
    liveness = Liveness(2.0)
    liveness.observe(10.0, 5 * 10 ** 9)
    assert liveness.problem(11.9, [('encoder', 11.5)]) is None
    liveness.observe(11.9, 5 * 10 ** 9)   # the same time: no progress
    problem = liveness.problem(12.1, [('encoder', 11.5)])
    assert problem.startswith('ROS time stood still at 5.000 s for 2.10 wall s') and '2 s' in problem


# --- TimeFactorMeter -----------------------------------------------------------------------------------------
def test_clock_pace_needs_history_and_forward_time():
    pace = TimeFactorMeter(window_s=2.0, min_s=0.25)
    assert pace.pace() is None
    for k in range(6):                       # 5x: a message every 0.02 wall s, 0.1 ROS s apart
        pace.observe(0.02 * k, 100000000 * k)
    assert pace.pace() is None               # 0.1 wall s of history: too little
    for k in range(6, 51):
        pace.observe(0.02 * k, 100000000 * k)
    assert abs(pace.pace() - 5.0) < 1e-9
    pace.observe(1.02, 0)                    # ROS time went back (a restart): learnt afresh
    assert pace.pace() is None
    pace.observe(1.3, 300000000)             # 0.28 wall s, 0.3 ROS s
    assert abs(pace.pace() - 0.3 / 0.28) < 1e-9


def test_clock_pace_forgets_beyond_its_window():
    pace = TimeFactorMeter(window_s=2.0, min_s=0.25)
    pace.observe(0.0, 0)
    pace.observe(1.0, 0)                     # paused for a wall second
    pace.observe(3.0, 10 * 1000000000)       # then 10 ROS s in 2 wall s: the pause is out of the window
    assert abs(pace.pace() - 5.0) < 1e-9


def test_liveness_a_sensor_silent_on_the_wall_clock():
    liveness = Liveness(2.0)
    liveness.observe(10.0, 1)
    liveness.observe(12.0, 2)   # ROS time moves (the clock is alive), the encoder does not
    assert liveness.problem(12.0, [('encoder', 9.5)]) == 'encoder silent for 2.50 wall s (~liveness_timeout 2 s)'
    assert liveness.problem(12.0, [('encoder', 11.0), ('imu', None)]) is None


def test_liveness_a_paused_simulation_is_no_fault_until_the_timeout():
    liveness = Liveness(2.0)
    liveness.observe(10.0, 7)
    for wall in (10.5, 11.0, 11.9):
        liveness.observe(wall, 7)
        assert liveness.problem(wall, [('encoder', 10.0)]) is None


def test_liveness_needs_a_finite_positive_timeout():
    for bad in (0.0, -1.0, float('inf'), float('nan')):
        with pytest.raises(ValueError):
            Liveness(bad)


# --- Readings: silence over the steps actually run ------------------------------------------------------
def encoder_readings(wall=None):
    return Readings([Sensor('position', 'reading', 'encoder')], wall=wall or FakeWall())


def test_falling_behind_the_clock_is_not_silence():
    readings = encoder_readings()
    readings.put('position', 0.1, 10.00)
    readings.stepping(10.00, 0.02)
    assert readings.fresh(10.00, 0.5) == ([0.1], None)
    # the controller was descheduled: the clock ran 0.8 s ahead, the reading waits in its socket
    readings.stepping(10.80, 0.02)
    assert readings.fresh(10.80, 0.5) == ([0.1], None)
    readings.put('position', 0.2, 10.80)   # the reading that waited
    readings.stepping(10.81, 0.02)
    assert readings.fresh(10.81, 0.5) == ([0.2], None)


def test_a_reading_handed_over_before_the_clock_caught_up_is_not_silence():
    # the whole process was descheduled 0.5 s of ROS time: on waking the reader hands over a reading
    # that waited while ROS time still read 10.00, then the clock thread jumps to 10.52
    readings = encoder_readings()
    readings.put('position', 0.1, 10.00)
    readings.stepping(10.00, 0.02)
    readings.put('position', 0.2, 10.00)
    readings.stepping(10.52, 0.02)
    assert readings.fresh(10.52, 0.5) == ([0.2], None)
    # and silence after it still grows step by step to the timeout
    now = 10.52
    for _ in range(50):
        now += 0.01
        readings.stepping(now, 0.02)
    values, problem = readings.fresh(now, 0.5)
    assert values is None and problem.startswith('encoder silent for 0.5')


def test_a_silent_encoder_is_still_found_while_steps_run_on_time():
    readings = encoder_readings()
    readings.put('position', 0.1, 10.00)
    now = 10.00
    for _ in range(60):   # 0.6 s of steps at 100 Hz, no reading
        now += 0.01
        readings.stepping(now, 0.02)
    values, problem = readings.fresh(now, 0.5)
    assert values is None and problem.startswith('encoder silent for 0.6')


def test_without_steps_the_age_is_plain():
    readings = encoder_readings()
    readings.put('position', 0.1, 10.00)
    readings.stepping(10.0, 0.02)
    readings.stop_stepping()   # the goal ended; the next one starts from the plain age
    values, problem = readings.fresh(11.0, 0.5)
    assert values is None and 'silent for 1.000 s' in problem


def test_arrivals_on_the_wall_clock():
    wall = FakeWall(50.0)
    readings = encoder_readings(wall)
    assert readings.arrivals() == [('encoder', None)]
    readings.put('position', 0.1, 1.0)
    wall.now = 51.0
    assert readings.arrivals() == [('encoder', 50.0)]


# --- the log budget and the coalesced status (no master needed) -----------------------------------
def test_log_budget_one_line_per_period_with_the_count_left_out():
    from tutorial_controller.control.log_lines import LogBudget
    wall = FakeWall(0.0)
    budget = LogBudget(period=1.0, clock=wall)
    assert budget.take('preempt') == (True, 0)
    assert budget.take('preempt') == (False, None)
    assert budget.take('abort') == (True, 0)   # kinds are separate
    assert budget.take('preempt') == (False, None)
    wall.now = 1.0
    assert budget.take('preempt') == (True, 2)


def test_a_burst_of_refused_goals_says_every_reason_and_sums_up_each_under_its_own():
    """Seven bad goals in a burst, two distinct reasons: each reason's first line at once, and the rest of
    each reason summed up in one line under that reason a period later (none under the other's)."""
    import threading
    from tutorial_controller.control.log_lines import LogLines
    written, all_in = [], threading.Event()

    def write(error, text):
        written.append((error, text))
        if len(written) == 4:
            all_in.set()
    lines = LogLines('test_log', write, period=0.2)
    lines.start()
    finite = 'goal %s rejected: goal position %s is not a finite number'
    outside = 'goal %s rejected: goal position %s rad is outside ~position_limits [-3.14159, 3.14159]'
    burst = [finite % (v, v) for v in ('nan', 'inf', '-inf')] + [outside % (v, v) for v in ('1e+308', '-1e+308', '4', '-4')]
    for text in burst:
        lines.line('rejected', True, text)
    assert all_in.wait(5.0), written
    assert written[:2] == [(True, burst[0]), (True, burst[3])]
    assert sorted(written[2:]) == sorted([(True, burst[2] + ' (2 like it in the last 0.2 s)'),
                                          (True, burst[6] + ' (3 like it in the last 0.2 s)')])
    threading.Event().wait(0.3)   # a period and a half more: no other line comes
    assert len(written) == 4, written


def test_log_budget_lets_a_line_out_when_its_clock_went_back():
    """On ROS time (the action client's feedback lines), a simulator restart sends the clock back: the next
    line goes out at once, as rospy's throttle does, instead of waiting for the old time to come again."""
    from tutorial_controller.control.log_lines import LogBudget
    ros = FakeWall(50.0)
    budget = LogBudget(period=1.0, clock=ros)
    assert budget.take('feedback')[0]
    ros.now = 50.5
    assert not budget.take('feedback')[0]
    ros.now = 0.2                   # the restart
    assert budget.take('feedback')[0]
    ros.now = 0.7
    assert not budget.take('feedback')[0]
    ros.now = 1.2
    assert budget.take('feedback')[0]


def test_log_lines_are_written_in_order_by_their_own_thread():
    import threading
    from tutorial_controller.control.log_lines import LineWriter
    lines, writers, gate = [], set(), threading.Event()

    def log_line(fmt, *args):
        gate.wait(5.0)
        writers.add(threading.current_thread().name)
        lines.append(fmt % args)
    writer = LineWriter('test_log', most=3)
    for k in range(4):              # not started: they wait; the 4th is one too many
        writer.put(log_line, 'line %d', k)
    assert writer.dropped == 1 and lines == []
    writer.start()
    assert not writer.flush(0.05)    # the writer is held at its first line
    gate.set()
    assert writer.flush(5.0)
    assert lines == ['line 0', 'line 1', 'line 2'] and writers == {'test_log'}


def test_coalesced_status_holds_back_and_flushes():
    from tutorial_controller.ros1.action_status import CoalescedStatus
    sent, wall = [], FakeWall(0.0)
    status = CoalescedStatus(lambda: sent.append(wall.now), interval=0.01, wall=wall)
    status()
    status()                 # within the interval: held back
    assert sent == [0.0] and status.pending
    status.flush()           # still within: stays held
    assert sent == [0.0]
    wall.now = 0.02
    status.flush()
    assert sent == [0.0, 0.02] and not status.pending
    status.flush()           # nothing pending: nothing sent
    assert sent == [0.0, 0.02]
