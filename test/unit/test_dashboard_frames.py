"""The dashboard's decimation (pure): a fast topic reaches the browser as ~30 frames a second of a few
points each, the newest kept; a time jump back starts the record afresh."""
import pytest

from tutorial_controller.dashboard.frames import BatchTimes, FRAME_RATE_HZ, POINTS_PER_FRAME, FrameBuffer, decimate


def test_decimate_keeps_first_and_last_evenly():
    samples = list(range(100))
    assert decimate(samples, 4) == [0, 33, 66, 99]
    assert decimate(samples[:3], 4) == [0, 1, 2]
    assert decimate(samples, 1) == [99]
    assert decimate([], 4) == []


def test_a_1khz_topic_becomes_30_frames_of_a_few_points():
    buffer = FrameBuffer(('value',))
    frames = []
    rate = 1000
    for k in range(rate):                       # one second of a 1 kHz topic ...
        buffer.add((k / rate, float(k)))
        if k % int(rate / FRAME_RATE_HZ) == 0:  # ... taken at the frame rate
            frames.append(buffer.take()[0])
    frames.append(buffer.take()[0])
    sent = [sample for frame in frames for sample in frame]
    assert len(frames) <= FRAME_RATE_HZ + 2
    assert all(len(frame) <= POINTS_PER_FRAME for frame in frames)
    assert len(sent) <= (FRAME_RATE_HZ + 2) * POINTS_PER_FRAME
    assert sent[-1] == (0.999, 999.0)           # the newest sample always goes out
    assert buffer.snapshot() == sent            # what was sent is what a new tab gets


def test_a_100hz_topic_comes_through_whole():
    buffer = FrameBuffer(('value',))
    sent = []
    for k in range(100):
        buffer.add((k / 100.0, float(k)))
        if k % 3 == 2:
            sent += buffer.take()[0]
    sent += buffer.take()[0]
    assert [v for _, v in sent] == [float(k) for k in range(100)]


def test_a_100hz_topic_read_in_batches_of_4_comes_through_whole():
    # the node's /control/error: 25 batches a second against 30 frames; a frame late by a few ms (the web
    # server's loop was busy) gets two batches
    buffer = FrameBuffer(('value',))
    sent = []
    for k in range(100):
        buffer.add((k / 100.0, float(k)))
        if k % 8 == 7:
            sent += buffer.take()[0]
    sent += buffer.take()[0]
    assert [v for _, v in sent] == [float(k) for k in range(100)]


def test_time_jump_back_restarts_the_history():
    buffer = FrameBuffer(('value',))
    for t in (10.0, 10.1, 10.2):
        buffer.add((t, t))
    frame, restarted = buffer.take()
    assert len(frame) == 3 and not restarted
    buffer.add((10.3, 1.0))
    buffer.add((0.1, 2.0))   # simulator restarted
    frame, restarted = buffer.take()
    assert restarted
    assert frame == [(0.1, 2.0)]
    assert buffer.snapshot() == [(0.1, 2.0)]
    assert buffer.take() == ([], False)


def test_columns():
    buffer = FrameBuffer(('a', 'b'))
    assert buffer.columns([(0.0, 1.0, 2.0), (0.1, 3.0, 4.0)]) == {'t': [0.0, 0.1], 'a': [1.0, 3.0], 'b': [2.0, 4.0]}


# --- BatchTimes: samples read in batches, timed back from the batch's arrival ---------------------------
def read_batches(batches, period=0.01):
    """``batches``: (arrival, number of samples); each batch's callbacks 10 µs apart, 5 ms between batches."""
    times = BatchTimes(period)
    out, wall, k = [], 0.0, 0
    for arrival, n in batches:
        wall += 0.005
        for _ in range(n):
            out += times.add(arrival, (k,), wall)
            k += 1
            wall += 1e-5
    out += times.flush(wall + 0.01)
    return out


def test_a_batch_is_timed_back_at_the_period_from_its_arrival():
    out = read_batches([(1.03, 4), (1.07, 4)])
    assert [s[1] for s in out] == list(range(8))
    assert [round(s[0], 6) for s in out] == [1.0, 1.01, 1.02, 1.03, 1.04, 1.05, 1.06, 1.07]


def test_a_batch_that_does_not_fit_after_the_last_is_spread_over_the_time_since():
    # the publisher sent 6 in 30 ms (it caught up after a stall): never before the previous batch's labels
    out = read_batches([(1.03, 4), (1.06, 6)])
    times = [s[0] for s in out]
    assert times == sorted(times) and len(set(times)) == len(times)
    assert abs(times[4] - 1.035) < 1e-9 and times[-1] == 1.06


def test_an_open_batch_waits_for_its_last_sample_and_is_flushed_after_the_gap():
    times = BatchTimes(0.01)
    assert times.add(2.0, (1,), 10.0) == [] and times.add(2.0, (2,), 10.00001) == []
    assert times.flush(10.001) == []                 # less than the 2 ms gap: more may follow
    assert [s[1] for s in times.flush(10.01)] == [1, 2]
    assert times.flush(10.02) == []


def test_a_jump_back_is_not_clamped_onto_the_old_world():
    out = read_batches([(5.0, 3), (0.02, 3)])
    assert [round(s[0], 6) for s in out[3:]] == [0.0, 0.01, 0.02]


def test_batch_times_needs_a_positive_period():
    for bad in (0.0, -0.01, float('nan')):
        with pytest.raises(ValueError):
            BatchTimes(bad)
