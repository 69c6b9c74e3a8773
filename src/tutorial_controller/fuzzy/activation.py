"""fuzzylite 6.0's activation methods: which rules of a rule block fire, and in what order (pure, no rospy).

Each method computes a rule's degree (weight * antecedent) and fires the rule (its conclusions, when the
degree is > 0 by fuzzylite's tolerant comparison) as fuzzylite 6.0 does:

* ``General``: every rule in order, each fired as soon as its degree is known;
* ``First n t`` / ``Last n t``: in order (from the last rule for Last), the first n rules whose degree
  is >= t (defaults 1 and 0.0);
* ``Threshold op v``: in order, the rules whose degree compares to v by op (< <= == != >= >; default >= 0.0);
* ``Highest n`` / ``Lowest n``: every degree first, then the n highest (lowest) fired, highest (lowest)
  first, ties broken as fuzzylite's ``std::priority_queue`` breaks them (``heap_order``);
* ``Proportional``: every degree first, then each divided by their sum and the rule fired in order.

The first four fire a rule before the next one's degree is computed (a proposition on an output reads
what fired before it); the last three compute every degree of the block first.
"""
import math

from tutorial_controller.fuzzy.numeric import is_eq, is_ge, is_gt, is_le, is_lt, to_scalar

ACTIVATIONS = ('General', 'First', 'Last', 'Threshold', 'Highest', 'Lowest', 'Proportional')
INTERLEAVED = ('General', 'First', 'Last', 'Threshold')   # each rule fired before the next one's degree
COMPARISONS = {'<': is_lt, '<=': is_le, '==': is_eq, '!=': lambda a, b: not is_eq(a, b), '>=': is_ge, '>': is_gt}


class Activation(object):
    """``name``; ``count`` (First, Last, Highest, Lowest), ``threshold`` (First, Last, Threshold) and
    ``comparison`` (Threshold), the parameters fuzzylite reads; ``text``: how FLL writes it."""

    def __init__(self, name, count=None, threshold=None, comparison=None):
        self.name, self.count, self.threshold, self.comparison = name, count, threshold, comparison

    @property
    def interleaved(self):
        return self.name in INTERLEAVED

    @property
    def text(self):
        if self.name in ('First', 'Last'):
            return '%s %d %r' % (self.name, self.count, self.threshold)
        if self.name in ('Highest', 'Lowest'):
            return '%s %d' % (self.name, self.count)
        if self.name == 'Threshold':
            return 'Threshold %s %r' % (self.comparison, self.threshold)
        return self.name

    def fires(self, degree):
        """Threshold's test of a degree (fuzzylite's Threshold::activatesWith)."""
        return COMPARISONS[self.comparison](degree, self.threshold)


def _count(text):
    """fuzzylite's ``(int) Op::toScalar(text)``: a C number truncated toward zero."""
    value = to_scalar(text)
    if not math.isfinite(value) or abs(value) >= 2.0 ** 31:
        raise ValueError('the number of rules must be a finite int, got %r' % text)
    return int(value)


def parse_activation(text):
    """The Activation of an FLL ``activation:`` value (None or '' is General); ValueError otherwise."""
    words = (text or 'General').split()
    name, parameters = words[0], words[1:]
    if name not in ACTIVATIONS:
        raise ValueError('activation %r is not one of fuzzylite\'s (%s)' % (name, ', '.join(ACTIVATIONS)))
    if name in ('First', 'Last'):
        if not parameters:
            return Activation(name, 1, 0.0)
        if len(parameters) < 2:
            raise ValueError('activation %s takes "rules threshold", got %r' % (name, text))
        return Activation(name, _count(parameters[0]), to_scalar(parameters[1]))
    if name in ('Highest', 'Lowest'):   # fuzzylite reads every word after the name as one number
        return Activation(name, _count(' '.join(parameters)))
    if name == 'Threshold':
        if not parameters:
            return Activation(name, threshold=0.0, comparison='>=')
        if len(parameters) < 2 or parameters[0] not in COMPARISONS:
            raise ValueError('activation Threshold takes "comparison value" (comparison one of %s), got %r'
                             % (' '.join(COMPARISONS), text))
        return Activation(name, threshold=to_scalar(parameters[1]), comparison=parameters[0])
    return Activation(name)


def heap_order(degrees, count, highest):
    """The (rule index, degree) pairs of ``degrees`` (the rules above 0, in rule order) that Highest
    (``highest``) or Lowest fires, in firing order: libstdc++'s push_heap into a priority_queue, then at
    most ``count`` pops, so equal degrees come out in the order fuzzylite's program fires them."""
    if highest:
        def before(a, b):   # the comparator: a sorts below b in the heap
            return a[1] < b[1]
    else:
        def before(a, b):
            return a[1] > b[1]
    heap = []
    for item in degrees:
        heap.append(item)
        _sift_up(heap, len(heap) - 1, 0, item, before)
    order = []
    while heap and len(order) < count:
        order.append(heap[0])
        last = heap.pop()
        if heap:
            _adjust(heap, 0, len(heap), last, before)
    return order


def _sift_up(heap, hole, top, value, before):
    """libstdc++'s __push_heap."""
    parent = (hole - 1) // 2
    while hole > top and before(heap[parent], value):
        heap[hole] = heap[parent]
        hole = parent
        parent = (hole - 1) // 2
    heap[hole] = value


def _adjust(heap, hole, length, value, before):
    """libstdc++'s __adjust_heap: the hole at the top moved down to a leaf, then ``value`` pushed up."""
    top = hole
    child = hole
    while child < (length - 1) // 2:
        child = 2 * (child + 1)
        if before(heap[child], heap[child - 1]):
            child -= 1
        heap[hole] = heap[child]
        hole = child
    if length % 2 == 0 and child == (length - 2) // 2:
        child = 2 * (child + 1)
        heap[hole] = heap[child - 1]
        hole = child - 1
    _sift_up(heap, hole, top, value, before)
