"""A rosbag2 folder written on a thread of its own (pure: rosbags, no middleware).

``put`` is what a subscription callback calls: it appends the message to a bounded queue under a short
lock and returns; no file I/O, no wait on the disk or on another process. The writer thread takes the
queue in batches and writes them through rosbags (MCAP storage by default, format version 9). A queue
that reaches ``capacity`` (the disk stalled for long) drops the newest message and counts it instead of
growing without bound.

What came in is counted per topic and per publisher (its gid): the first and last publication sequence
number heard and how many messages, so that ``gaps`` (messages a publisher sent between its first and
last one heard that never arrived) and ``dropped`` say what the bag misses. ``close`` writes these counts
into the bag's metadata (custom data ``RECEIVED_KEY``, YAML) and ends the bag.
"""
import collections
import threading

import yaml
from rosbags.rosbag2 import StoragePlugin, Writer

RECEIVED_KEY = 'tutorial_controller.received'
STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
BAG_VERSION = 9


class Publisher(object):
    __slots__ = ('first', 'last', 'count')

    def __init__(self, number):
        self.first = self.last = number
        self.count = 0


class BagWriter(object):
    """One bag at ``path`` (a folder that must not exist yet: FileExistsError)."""

    def __init__(self, path, storage='mcap', capacity=200000):
        if storage not in STORAGES:
            raise ValueError('storage must be one of %s, not %r' % (', '.join(STORAGES), storage))
        self.path, self.capacity = path, capacity
        self._writer = Writer(path, version=BAG_VERSION, storage_plugin=STORAGES[storage])
        self._writer.open()   # FileExistsError when the folder is there
        self._lock = threading.Lock()
        self._ready = threading.Condition(self._lock)
        self._pending = collections.deque()
        self._closing = False
        self._connections = {}   # topic -> rosbags Connection (the writer thread's)
        self.publishers = {}     # topic -> {gid: Publisher}
        self.received = collections.Counter()
        self.dropped = collections.Counter()
        self.written = collections.Counter()
        self._thread = threading.Thread(target=self._run, name='bag writer', daemon=True)
        self._thread.start()

    def add_topic(self, topic, typename, definition, type_hash='', qos_profiles=()):
        """A topic of the bag (before its messages are put)."""
        with self._ready:
            self._pending.append((None, (topic, typename, definition, type_hash, tuple(qos_profiles))))
            self._ready.notify()

    def put(self, topic, data, stamp_ns, number=None, gid=None):
        """One message (its serialized bytes) received at ``stamp_ns`` (ROS time); ``number``: its
        publication sequence number, ``gid``: its publisher, when the middleware tells them."""
        with self._ready:
            self.received[topic] += 1
            if number is not None:
                publishers = self.publishers.setdefault(topic, {})
                publisher = publishers.get(gid)
                if publisher is None:
                    publisher = publishers[gid] = Publisher(number)
                publisher.first, publisher.last = min(publisher.first, number), max(publisher.last, number)
                publisher.count += 1
            if len(self._pending) >= self.capacity:
                self.dropped[topic] += 1
                return
            self._pending.append((topic, (bytes(data), int(stamp_ns))))
            self._ready.notify()

    def _run(self):
        while True:
            with self._ready:
                self._ready.wait_for(lambda: self._pending or self._closing)
                batch, self._pending = self._pending, collections.deque()
                closing = self._closing
            for topic, item in batch:
                if topic is None:
                    name, typename, definition, type_hash, qos_profiles = item
                    self._connections[name] = self._writer.add_connection(
                        name, typename, msgdef=definition, rihs01=type_hash or None,
                        offered_qos_profiles=qos_profiles)
                else:
                    self._writer.write(self._connections[topic], item[1], item[0])
                    self.written[topic] += 1
            if closing and not batch:
                return

    def gaps(self):
        """topic -> messages its publishers sent between their first and last one heard, not heard."""
        with self._lock:
            return {topic: sum(p.last - p.first + 1 - p.count for p in publishers.values())
                    for topic, publishers in self.publishers.items()}

    def counts(self):
        """What the bag's metadata says of the recording (``RECEIVED_KEY``): per topic, messages received,
        written, dropped, and each publisher's first and last sequence number with its count."""
        with self._lock:
            return {topic: {'received': self.received[topic], 'written': self.written[topic],
                            'dropped': self.dropped[topic],
                            'publishers': [{'first': p.first, 'last': p.last, 'count': p.count}
                                           for p in self.publishers.get(topic, {}).values()]}
                    for topic in sorted(set(self.received) | set(self._connections))}

    def close(self, timeout=None):
        """Writes what is queued, the counts, and ends the bag."""
        with self._ready:
            self._closing = True
            self._ready.notify()
        self._thread.join(timeout)
        self._writer.set_custom_data(RECEIVED_KEY, yaml.safe_dump(self.counts(), default_flow_style=True))
        self._writer.close()
