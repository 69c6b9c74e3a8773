"""A recorded run read back, as the lab's live recorders see a run (``demo``'s metrics, ``live_plot --png``,
the step traces of ``step_compare``): a ROS 1 bag (a ``.bag`` file, ``record:=true`` of the launch files,
read through the ``rosbag`` Python API of the ROS 1 environment) or a rosbag2 folder (``metadata.yaml`` and
its MCAP, the ROS 2 launcher's ``record:=true``, read through rosbags with the recorder's own typestore,
``record.definitions``).

A message's time is the bag's: when the recorder received it, in ROS time (the simulator's /clock under
``use_sim_time``), which is how the live recorders time /control/error (a Vector3 has no stamp); stamped
messages (the encoder's JointState, a ROS 1 action feedback) carry their own.
"""
import os

ERROR_TOPIC = '/control/error'
ENCODER_TOPIC = '/sensor/encoder/servo'


def is_rosbag2(path):
    return os.path.isdir(path) and os.path.isfile(os.path.join(path, 'metadata.yaml'))


def messages(path, topics=None):
    """(topic, ROS time s of its receipt, message) of the bag's messages on ``topics`` (None: all), in
    time order. ROS 1 messages are genpy's, ROS 2 ones rosbags' (the same field names)."""
    if is_rosbag2(path):
        yield from _rosbag2_messages(path, topics)
    else:
        yield from _rosbag_messages(path, topics)


def _rosbag_messages(path, topics):
    import rosbag
    with rosbag.Bag(path) as bag:
        for topic, msg, t in bag.read_messages(topics=list(topics) if topics is not None else None):
            yield topic, t.to_sec(), msg


def _rosbag2_messages(path, topics):
    # rosbags' rosbag2 reader with the typestore the recorder wrote by (``record.definitions``: the
    # standard messages and the package's action types)
    from rosbags.rosbag2 import Reader
    from tutorial_controller.record.definitions import typestore
    store = typestore()
    with Reader(path) as reader:
        connections = [c for c in reader.connections if topics is None or c.topic in topics]
        for connection, stamp_ns, raw in reader.messages(connections=connections):
            yield connection.topic, stamp_ns / 1e9, store.deserialize_cdr(raw, connection.msgtype)


def topics(path):
    """The bag's topics."""
    if is_rosbag2(path):
        from rosbags.rosbag2 import Reader
        with Reader(path) as reader:
            return sorted({c.topic for c in reader.connections})
    import rosbag
    with rosbag.Bag(path) as bag:
        return sorted(bag.get_type_and_topic_info().topics)


def error_samples(path):
    """/control/error as ``demo.ErrorRecorder`` records it live: (ROS time s, setpoint, position, error)."""
    return [(t, msg.x, msg.y, msg.z) for _, t, msg in messages(path, [ERROR_TOPIC])]


def stamp_s(stamp):
    """A header stamp (genpy's Time or a ROS 2 Time) in s."""
    if hasattr(stamp, 'to_sec'):
        return stamp.to_sec()
    return stamp.sec + 1e-9 * stamp.nanosec


def step_trace(path, setpoints, hold_s, launch_file, real_time_factor=None):
    """The trace of ``step_compare`` from a bag: the encoder's readings by their stamps, /control/error by
    receipt, each step's start: on ROS 1 the stamp of the server's first feedback of the step's goal (as
    ``step_trace`` records it live), on ROS 2 (whose action feedback has no stamp) the receipt of the first
    /control/error with the step's set-point."""
    setpoints = list(setpoints)
    encoder, errors, firsts, goals = [], [], {}, {}
    ros2 = is_rosbag2(path)
    for topic, t, msg in messages(path):
        if topic == ENCODER_TOPIC:
            encoder.append((stamp_s(msg.header.stamp), float(msg.position[0])))
        elif topic == ERROR_TOPIC:
            errors.append((t, msg.x, msg.y, msg.z))
        elif not ros2 and topic.endswith('/feedback'):
            firsts.setdefault(msg.status.goal_id.id, stamp_s(msg.header.stamp))
        elif not ros2 and topic.endswith('/goal'):
            goals[msg.goal_id.id] = msg.goal.position
    if ros2:
        starts, last = [], None
        for t, x, _, _ in errors:   # the steps' goals, the warm-up's left out
            if x != last and x in setpoints:
                starts.append(t)
                last = x
    else:
        starts = sorted(stamp for goal, stamp in firsts.items() if goals.get(goal) in setpoints)
    return {'middleware': 'ROS 2' if ros2 else 'ROS 1', 'launch': launch_file, 'setpoints': setpoints,
            'hold_s': hold_s, 'real_time_factor': real_time_factor, 'encoder': encoder, 'starts': starts,
            'errors': errors, 'bag': os.path.abspath(path)}
