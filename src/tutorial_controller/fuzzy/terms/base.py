"""The base of the term library: ``Term``, and the tolerant comparisons its shapes' templates are written
with (pure, no rospy).

* ``membership(x)``: the terms that depend on x alone (``static``);
* ``value(x, state)``: every term; ``state`` = (input values in order, {variable name: value}), what
  Linear and Function read from the engine;
* ``tsukamoto(w, low, high, state)``: the x at which the membership is w for the monotonic terms (Ramp,
  Sigmoid, SShape, ZShape, Concave), ``value(w)`` for the others, as fuzzylite's Term::tsukamoto;
* ``ieee()``: a twin computing on numpy float64 with C's functions (what C gives where Python raises).

Most membership functions are one Python expression (``EXPRESSION``, of x, the parameters ``PARAMETERS``
and h, the height), fuzzylite's formula with its tolerant comparisons written out (x < a by more than
MACHEPS, ...): each class's ``membership`` is compiled from it (``codegen.term_method``), and the
generated engines inline it with the parameters as literals (``inline``), so both compute the same
operations, to the bit.
"""
import copy
import re

from tutorial_controller.fuzzy import codegen
from tutorial_controller.fuzzy.numeric import as_ieee

NAN_TEST = 'nan if x != x else '   # how an EXPRESSION starts that gives NaN for NaN, as fuzzylite's terms


# fuzzylite's tolerant comparisons, written out for an x that is not NaN (the expressions test NaN first):
# x < a: x < a by MACHEPS or more; x <= a: x <= a or within MACHEPS above it; and so on.
def less(x, a):
    return '(%s < %s and %s - %s >= EPS)' % (x, a, a, x)


def greater(x, a):
    return '(%s > %s and %s - %s >= EPS)' % (x, a, x, a)


def at_most(x, a):
    return '(%s <= %s or %s - %s < EPS)' % (x, a, x, a)


def at_least(x, a):
    return '(%s >= %s or %s - %s < EPS)' % (x, a, a, x)


def equal(x, a):
    return '(%s == %s or abs(%s - %s) < EPS)' % (x, a, x, a)


def square(e):
    """e squared as a product: what C's pow(e, 2) computes (compilers fold it so), without a call."""
    return '((%s) * (%s))' % (e, e)


class Term(object):
    """Base: ``name``, ``kind`` (the FLL class name), ``params`` (FLL numbers, height excluded)."""

    static = True        # membership depends on x alone (a Mamdani output can be sampled once)
    monotonic = False
    arity = 0            # required parameters (the optional height follows them)
    EXPRESSION = None    # the membership as one expression of x, PARAMETERS and h (see the module doc)
    TSUKAMOTO = None     # a monotonic term's inverse as one expression of w, low, high and LETS
    LETS = ()            # (name, expression) computed before TSUKAMOTO; MU(v) in them: the membership at v
    PARAMETERS = ()

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.__dict__.get('EXPRESSION'):
            cls.membership = codegen.term_method(cls.EXPRESSION, cls.PARAMETERS, ieee=False)
            cls.ieee_membership = codegen.term_method(cls.EXPRESSION, cls.PARAMETERS, ieee=True)
        if cls.__dict__.get('TSUKAMOTO'):
            lets, inverse = cls.tsukamoto_source({})
            cls.tsukamoto = codegen.term_method(inverse, cls.PARAMETERS, False, 'w, low, high, state', lets)
            cls.ieee_tsukamoto = codegen.term_method(inverse, cls.PARAMETERS, True, 'w, low, high, state', lets)

    @classmethod
    def tsukamoto_source(cls, renames):
        """(lets, expression) of the inverse with MU(v) written out; ``renames`` maps names (parameters,
        w, low, high, the lets) to what the caller writes for them."""
        def written(template):
            expanded = re.sub(r'MU\((\w+)\)',
                              lambda m: '(%s)' % codegen.substitute(cls.EXPRESSION, {'x': m.group(1)}), template)
            return codegen.substitute(expanded, renames)
        return [(renames.get(name, name), written(value)) for name, value in cls.LETS], written(cls.TSUKAMOTO)

    def __init__(self, name, params, height=1.0):
        self.name, self.params, self.height = name, tuple(params), float(height)
        self._values = self.params + (self.height,)
        self.setup(*self.params)

    def setup(self, *params):
        pass

    def _literals(self):
        return dict(zip(self.PARAMETERS + ('h',), ('(%r)' % float(v) for v in self._values)))

    def inline(self, x, number=False):
        """The membership at the variable named ``x`` as a Python expression (parameters as literals), or
        None for a term without EXPRESSION; evaluate it in codegen.PYTHON_NAMES. ``number``: x is known
        not to be NaN (the expression's own test of it is left out)."""
        if self.EXPRESSION is None:
            return None
        expression = self.EXPRESSION
        if number and expression.startswith(NAN_TEST):
            expression = expression[len(NAN_TEST):]
        return codegen.folded(codegen.substitute(expression, dict(self._literals(), x=x)))

    def inline_tsukamoto(self, w, low, high, prefix):
        """The inverse at the variable named ``w``: (statements, expression), as ``inline`` (its lets named
        with ``prefix``); None without TSUKAMOTO."""
        if self.TSUKAMOTO is None:
            return None
        literals = dict(self._literals(), w=w, low='(%r)' % float(low), high='(%r)' % float(high))
        literals.update((name, prefix + name) for name, _ in self.LETS)
        lets, expression = self.tsukamoto_source(literals)
        return ['%s = %s' % (name, codegen.folded(value)) for name, value in lets], codegen.folded(expression)

    def value(self, x, state):
        return self.membership(x)

    def tsukamoto(self, w, low, high, state):
        return self.value(w, state)

    def ieee(self):
        twin = self.__dict__.get('_twin')
        if twin is None:
            twin = copy.copy(self)
            for key, item in list(vars(twin).items()):
                setattr(twin, key, as_ieee(item))
            if self.EXPRESSION:
                twin.membership = type(self).ieee_membership.__get__(twin)
            if self.TSUKAMOTO:
                twin.tsukamoto = type(self).ieee_tsukamoto.__get__(twin)
            twin.make_ieee()
            self._twin = twin
        return twin

    def make_ieee(self):
        """Called on a new IEEE twin: what else a subclass switches to numpy."""

    def fll_parameters(self):
        numbers = list(self.params) + ([self.height] if self.height != 1.0 else [])
        return ' '.join(repr(float(v)) for v in numbers)

    @property
    def kind(self):
        return type(self).__name__
