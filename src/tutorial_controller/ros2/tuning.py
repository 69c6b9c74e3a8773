"""Every use of rclpy's private internals, behind one door: the rcl wait set and the take that let the
control thread read /clock and its sensors itself (``clock_feed``), on the rclpy versions they were read
against.

``~transport_tuning`` (``TUNING_PARAM``, default true) selects this path; false, or an rclpy this module
was not read against (``WHY_NOT`` says why, in one line at start), selects the plain path on public API
only (``clock_feed.ExecutorClockSource``), the same behaviour at more CPU.

Read against rclpy 9.1.2 (Kilted) and 7.1.x (Jazzy): ``rclpy.impl.implementation_singleton.rclpy_implementation``
has ``WaitSet(subscriptions, guard_conditions, timers, clients, services, events, context handle)`` with
``clear_entities``, ``add_subscription``, ``add_guard_condition``, ``wait(timeout ns)`` (the GIL released)
and ``is_ready``; a ``Subscription``'s ``handle`` has ``take_message(type, raw)``, which returns the message
and its info (``received_timestamp``: ns of the system clock, 0 when the middleware does not say), or
None; entities' handles pin
them with ``with``. These are the calls rclpy's own ``wait_for_message`` makes. ``rcl_wait`` empties the
entries that are not ready, so the set is cleared and filled again before every wait.
"""
from importlib import metadata

from rclpy.impl.implementation_singleton import rclpy_implementation


SERIES_READ = ('7.1.', '9.1.')   # Jazzy, Kilted


def rclpy_version():
    try:
        return metadata.version('rclpy')
    except metadata.PackageNotFoundError:   # an rclpy from apt: no distribution metadata
        return None


def _internals():
    """(the C extension, None) or (None, why this path is off)."""
    version = rclpy_version()
    if version is None or not version.startswith(SERIES_READ):
        return None, 'rclpy %s is not one of the versions read (%s)' % (
            version, ', '.join(series + 'x' for series in SERIES_READ))
    extension = rclpy_implementation
    for name, attributes in (('WaitSet', ('clear_entities', 'add_subscription', 'add_guard_condition', 'wait',
                                          'is_ready')), ('Subscription', ('take_message',))):
        missing = [a for a in attributes if not hasattr(getattr(extension, name, None), a)]
        if missing:
            return None, 'rclpy %s: _rclpy.%s has no %s' % (version, name, ', '.join(missing))
    return extension, None


EXTENSION, WHY_NOT = _internals()


class Taker(object):
    """The take of a subscription's messages, oldest first, from any thread under the caller's lock. No
    executor may spin the subscription's node (it would take them first)."""

    def __init__(self, subscription):
        self._subscription = subscription.handle
        self._msg_type, self._raw = subscription.msg_type, subscription.raw

    def take(self):
        """(message, received ns of the system clock or 0), or None when there is none."""
        with self._subscription:
            taken = self._subscription.take_message(self._msg_type, self._raw)
        if taken is None:
            return None
        message, info = taken
        return message, int(info.get('received_timestamp', 0) or 0)


class TakeWaitSet(object):
    """A wait set over one subscription (when a wait asks for it) and one guard condition, and the take of
    that subscription's newest message. ``wait`` is the control thread's; ``take`` may come from any thread
    under the caller's lock."""

    def __init__(self, context, subscription, guard):
        self._subscription, self._guard = subscription.handle, guard.handle
        self._taker = Taker(subscription)
        with context.handle:
            self._wait_set = EXTENSION.WaitSet(1, 1, 0, 0, 0, 0, context.handle)

    def wait(self, timeout_ns, for_message):
        wait_set = self._wait_set
        with self._subscription, self._guard:
            wait_set.clear_entities()
            if for_message:
                wait_set.add_subscription(self._subscription)
            wait_set.add_guard_condition(self._guard)
            wait_set.wait(int(timeout_ns))

    def take(self):
        """The newest message, or None."""
        taken = self._taker.take()
        return None if taken is None else taken[0]

    def destroy(self):
        self._wait_set.destroy_when_not_in_use()
