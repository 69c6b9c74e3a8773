"""The dashboard's decimation (pure): a fast topic reaches the browser as ~30 frames a second of a few
points each, the newest kept; a time jump back starts the record afresh."""
from tutorial_controller.dashboard.frames import FRAME_RATE_HZ, POINTS_PER_FRAME, FrameBuffer, decimate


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
