"""The one JointState reader and writer (pure: the reader takes the message's arrays, the writer fills a
message of either middleware's class, whose fields are named alike).

``fill(msg, stamp, names, positions, velocities)`` fills a JointState (the stamp in the middleware's type).

``JointStateReader(joints).read(names, position=..., velocity=...)`` picks the named joints' values out
of a JointState's parallel arrays, in the order of ``joints``. A message is refused (``JointStateError``,
saying why) when a joint is not named, when an asked-for array is not as long as ``name`` (the message
definition requires it; a shorter or longer one is corrupt, not merely partial), or when a picked value
is not finite. The name index is cached while the names stay the same (the simulators always send them in
one order), so a reading costs a few list look-ups.
"""
import math


class JointStateError(ValueError):
    """A JointState that must be ignored; the text says why."""


class JointStateReader(object):
    def __init__(self, joints):
        self.joints = tuple(joints)
        self._names, self._index = None, None

    def read(self, names, **arrays):
        """{field: [value per joint]} for each array given by keyword (e.g. ``position=msg.position``)."""
        names = tuple(names)
        if names != self._names:
            lookup = {n: i for i, n in enumerate(names)}
            missing = [n for n in self.joints if n not in lookup]
            if missing:
                raise JointStateError('JointState lacks %s (names: %s)' % (', '.join(missing), list(names)))
            self._names, self._index = names, [lookup[n] for n in self.joints]
        wrong = ['%d %ss' % (len(values), field) for field, values in arrays.items() if len(values) != len(names)]
        if wrong:
            raise JointStateError('JointState has %d names but %s' % (len(names), ' and '.join(wrong)))
        picked = {}
        for field, values in arrays.items():
            picked[field] = [values[i] for i in self._index]
            if not all(math.isfinite(v) for v in picked[field]):
                raise JointStateError('JointState holds non-finite %ss %r' % (field, picked[field]))
        return picked


def read_joint(names, positions, joint_name, reader=None):
    """The position of one joint: (position, None), or (None, why the message is ignored)."""
    try:
        value = (reader or JointStateReader([joint_name])).read(names, position=positions)['position'][0]
    except JointStateError as error:
        return None, '%s: ignored' % error
    return value, None


def fill(msg, stamp, names, positions, velocities):
    msg.header.stamp = stamp
    msg.name = list(names)
    msg.position = [float(p) for p in positions]
    msg.velocity = [float(v) for v in velocities]
    return msg
