"""The switch of the transport tuning and its one missing-feature path.

``Tuning(enabled)`` is a node's ``~transport_tuning``, read once. Every function of this folder that touches a
private attribute is a ``feature``: while the tuning is on and the feature works it runs; when the tuning is
off, or once the feature's internals were found missing (another rospy or actionlib), its plain path runs
instead (the ``fallback``). A missing internal is said once, in one error line naming the feature and the
attribute, and the feature stays off for the rest of the run: never an exception out of this folder.

To measure what one feature buys, the environment variable ``FEATURES_OFF_ENV`` (feature names, comma
separated) switches features off one by one in a process (the benches use it).
"""
import functools
import os

import rospy

from tutorial_controller.params import TUNING_PARAM  # noqa: F401 (the switch's spec, as every tuned node reads it)
from tutorial_controller.ros1.tuning.internals import ACTIONLIB_CHECKED, ROSPY_CHECKED


FEATURES_OFF_ENV = 'TUTORIAL_CONTROLLER_TUNING_OFF'
# every feature of the tuning: its name (as in FEATURES_OFF_ENV and the error line) and what it does
FEATURES = {
    'sync-publishers': 'synchronous publishers with TCP_NODELAY and a stall guard',
    'sync-results': "actionlib's feedback and results written synchronously",
    'status-timer': "the control thread sends the action status in place of actionlib's timer",
    'status-list': 'action status messages bounded under a goal flood',
    'last-cancel': 'a cancel-all from before a jump back of ROS time forgotten',
    'clock-batching': 'one wake-up per control step on /clock',
    'clock-take-over': "the simulator's own clock",
    'batched-reads': 'batched reads of a fast topic',
    'raw-reads': 'raw reads of a topic (AnyMsg bytes)',
    'client-feedback': 'an action client without feedback',
}


class Tuning(object):
    """A node's transport tuning: ``enabled`` (``~transport_tuning``) and the features found missing."""

    def __init__(self, enabled=True, log_error=None):
        self.enabled = bool(enabled)
        self._off = {name.strip() for name in os.environ.get(FEATURES_OFF_ENV, '').split(',') if name.strip()}
        self._log_error = log_error

    def is_on(self, name):
        return self.enabled and name not in self._off

    def missing(self, name, error):
        """The feature ``name`` lacks an internal (``error``): off from now on, said once."""
        if name in self._off:
            return
        self._off.add(name)
        text = ('transport tuning "%s" (%s) is off: rospy/actionlib internals not as expected (%s; checked against '
                'rospy %s, actionlib %s); running on the public API' % (name, FEATURES.get(name, name), error,
                                                                        ROSPY_CHECKED, ACTIONLIB_CHECKED))
        if self._log_error is not None:
            self._log_error(text)
        else:
            rospy.logerr('%s: %s', rospy.get_name(), text)


def feature(name, fallback=None):
    """Decorates a function of the door whose first argument is the ``Tuning`` or an object holding it as
    ``tuning``: it runs while the feature is on; else, or when it meets a missing attribute, the result is
    ``fallback(*args)`` (a callable: the plain path) or ``fallback`` itself."""
    def decorate(function):
        @functools.wraps(function)
        def run(owner, *args, **kwargs):
            tuning = owner if isinstance(owner, Tuning) else owner.tuning
            if tuning.is_on(name):
                try:
                    return function(owner, *args, **kwargs)
                except AttributeError as error:   # what a private attribute that is gone raises
                    tuning.missing(name, error)
            return fallback(owner, *args, **kwargs) if callable(fallback) else fallback
        run.feature = name
        return run
    return decorate
