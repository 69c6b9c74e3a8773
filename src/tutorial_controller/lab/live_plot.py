"""Command live_plot: plots numeric fields of ROS topics against ROS time, as the chapter's rqt_plot does
(Debian 12 packages no rqt).

    rosrun tutorial_controller live_plot /control/error/x /control/error/y /control/error/z
    rosrun tutorial_controller live_plot --png error.png --duration 10 /control/error/x /control/error/y

A field is a topic followed by the path of a numeric field in its message (``/air2/odom/twist/twist/linear/x``;
an index selects an array element: ``/sensor/encoder/servo/position/0``). With a display it opens a window
that scrolls over the last ``--window`` seconds (matplotlib's TkAgg: Debian's python3-tk, ``make viz-setup``);
with ``--png`` it records ``--duration`` seconds of ROS time, writes the plot and exits, no display needed.
With ``--bag`` it plots a recorded run instead (a ROS 1 bag or a rosbag2 folder, ``lab.bag_runs``; no ROS
running): the fields' samples timed by the bag (their receipt in ROS time, as live), from ``--start`` (ROS
time s; default: the first of them) over ``--duration`` s (default: to the end)::

    rosrun tutorial_controller live_plot --bag ~/.ros/tutorial_pid.bag --png error.png /control/error/x /control/error/y
"""
import argparse
import collections
import sys
import threading

WINDOW_S = 10.0


def split_field(spec, topics):
    """(topic, path) for ``spec``: the longest published topic that is a prefix of it, and the field path
    after it (a list of names and indices). ValueError if no topic matches or no field is named."""
    spec = '/' + spec.strip('/')
    matches = [t for t in topics if spec.startswith(t.rstrip('/') + '/')]
    if not matches:
        raise ValueError('%s: no published topic is a prefix of it' % spec)
    topic = max(matches, key=len)
    path = [int(part) if part.isdigit() else part for part in spec[len(topic):].strip('/').split('/')]
    return topic, path


def field_value(msg, path):
    """The number at ``path`` in ``msg``; ValueError when it is missing or not a number."""
    value = msg
    try:
        for part in path:
            value = value[part] if isinstance(part, int) else getattr(value, part)
    except (AttributeError, IndexError, TypeError):
        raise ValueError('no field %s' % '/'.join(str(p) for p in path))
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError('%s is not a number (%r)' % ('/'.join(str(p) for p in path), value))
    return float(value)


class Series(object):
    """(time, value) samples of one field, the last ``window`` seconds (all of them when window is None)."""

    def __init__(self, label, window=None):
        self.label, self.window = label, window
        self._samples = collections.deque()
        self._lock = threading.Lock()

    def add(self, t, value):
        with self._lock:
            self._samples.append((t, value))
            if self.window is not None:
                while self._samples and self._samples[0][0] < t - self.window:
                    self._samples.popleft()

    def snapshot(self):
        with self._lock:
            return list(self._samples)


class TopicFields(object):
    """Subscribes the topics of ``specs`` and fills one Series per field (the callbacks only hand over)."""

    def __init__(self, specs, window=None):
        import rospy
        import rostopic
        topics = [name for name, _ in rospy.get_published_topics()]
        self.series, self._subs = [], []
        by_topic = collections.OrderedDict()
        for spec in specs:
            topic, path = split_field(spec, topics)
            series = Series(spec, window)
            self.series.append(series)
            by_topic.setdefault(topic, []).append((path, series))
        for topic, fields in by_topic.items():
            msg_class, _, _ = rostopic.get_topic_class(topic)
            self._subs.append(rospy.Subscriber(topic, msg_class, self._on_msg, callback_args=fields,
                                               queue_size=100))

    @staticmethod
    def _on_msg(msg, fields):
        import rospy
        t = rospy.get_time()
        for path, series in fields:
            try:
                series.add(t, field_value(msg, path))
            except ValueError as error:
                rospy.logwarn_throttle(5.0, 'live_plot: %s: %s' % (series.label, error))

    def close(self):
        for sub in self._subs:
            sub.unregister()


def draw(axes, series_list, start=None, end=None):
    axes.clear()
    for series in series_list:
        samples = [s for s in series.snapshot()
                   if (start is None or s[0] >= start) and (end is None or s[0] <= end)]
        axes.plot([s[0] for s in samples], [s[1] for s in samples], label=series.label)
    axes.set_xlabel('ROS time (s)')
    axes.grid(True)
    axes.legend(loc='upper left')


class BagFields(object):
    """The fields of ``specs`` from a recorded bag, one Series each, as ``TopicFields`` fills them live."""

    def __init__(self, bag, specs):
        from tutorial_controller.lab import bag_runs
        self.series, by_topic = [], collections.OrderedDict()
        for spec in specs:
            topic, path = split_field(spec, bag_runs.topics(bag))
            series = Series(spec)
            self.series.append(series)
            by_topic.setdefault(topic, []).append((path, series))
        self.problems = []
        for topic, t, msg in bag_runs.messages(bag, list(by_topic)):
            for path, series in by_topic[topic]:
                try:
                    series.add(t, field_value(msg, path))
                except ValueError as error:
                    self.problems.append('%s: %s' % (series.label, error))

    def close(self):
        pass


def write_png(fields, path, start, end):
    """The plot of ``fields``' samples in [start, end] (ROS time s) to ``path``; the samples per field in it."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(10, 5))
    draw(axes, fields.series, start, end)
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return [len([t for t, _ in s.snapshot() if start is not None and start <= t <= end]) for s in fields.series]


def bag_png(fields, path, start=None, duration=None):
    """``write_png`` over ``duration`` s from ``start`` (defaults: the first sample, the last); returns the
    counts and the span, as ``record_png``."""
    times = [t for s in fields.series for t, _ in s.snapshot()]
    if not times:
        return [0 for _ in fields.series], None, None
    start = min(times) if start is None else start
    end = max(times) if duration is None else start + duration
    return write_png(fields, path, start, end), start, end


def record_png(fields, path, duration):
    """Records ``duration`` s of ROS time from the first tick of the clock, stops listening, writes the
    plot to ``path``; returns the samples per field in that span, and the span (start, end) in ROS time s."""
    import rospy
    start, rate = None, rospy.Rate(20.0)
    while not rospy.is_shutdown():
        now = rospy.get_time()   # 0 on sim time until the first /clock
        if start is None and now > 0:
            start = now
        if start is not None and now >= start + duration:
            break
        rate.sleep()
    fields.close()
    end = start + duration if start is not None else None
    return write_png(fields, path, start, end), start, end


def show_window(fields, window):
    import matplotlib
    if matplotlib.get_backend().lower() == 'agg':
        try:
            matplotlib.use('TkAgg')
        except Exception:
            sys.exit('live_plot: no GUI backend for matplotlib (make viz-setup installs python3-tk), '
                     'or use --png FILE')
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation
    figure, axes = plt.subplots(figsize=(10, 5))
    figure.canvas.manager.set_window_title('live_plot')

    def update(_):
        draw(axes, fields.series)
        samples = [s.snapshot() for s in fields.series]
        last = max((s[-1][0] for s in samples if s), default=None)
        if last is not None:
            axes.set_xlim(last - window, last)
    animation = FuncAnimation(figure, update, interval=100, cache_frame_data=False)
    plt.show()
    return animation


def report(png, fields, counts, start, end):
    span = ' over ROS time %.3f to %.3f s' % (start, end) if start is not None else ''
    print('live_plot: %s written (%s samples%s)' % (
        png, ', '.join('%s %d' % (s.label, n) for s, n in zip(fields.series, counts)), span))


def main(argv=None):
    import rospy
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('fields', nargs='+', help='topic/field/path, e.g. /control/error/x')
    parser.add_argument('--window', type=float, default=WINDOW_S, help='seconds shown (window mode)')
    parser.add_argument('--png', help='record, write this PNG and exit (no display)')
    parser.add_argument('--duration', type=float, default=None,
                        help='seconds of ROS time recorded with --png (10; from a bag: to its end)')
    parser.add_argument('--bag', help='plot a recorded run (ROS 1 bag or rosbag2 folder) instead; needs --png')
    parser.add_argument('--start', type=float, default=None, help='with --bag: ROS time s to start from')
    args = parser.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    if not args.window > 0 or not (args.duration is None or args.duration > 0):
        parser.error('--window and --duration must be > 0')
    if args.bag:
        if not args.png:
            parser.error('--bag needs --png')
        try:
            fields = BagFields(args.bag, args.fields)
        except (ValueError, OSError) as error:
            parser.error(str(error))
        counts, start, end = bag_png(fields, args.png, args.start, args.duration)
        report(args.png, fields, counts, start, end)
        return
    args.duration = 10.0 if args.duration is None else args.duration
    rospy.init_node('live_plot', anonymous=True)
    try:
        fields = TopicFields(args.fields, window=None if args.png else args.window)
    except ValueError as error:
        parser.error(str(error))
    if args.png:
        counts, start, end = record_png(fields, args.png, args.duration)
        report(args.png, fields, counts, start, end)
    else:
        show_window(fields, args.window)
        fields.close()
