"""The term library: fuzzylite 6.0's linguistic terms, from their definitions (pure, no rospy).

One class per FLL term class, with fuzzylite's formulas, tolerant comparisons and order of operations,
grouped as fuzzylite groups them: ``basic`` (Triangle, Trapezoid, Rectangle, Discrete), ``extended``
(Bell, Cosine, Gaussian, GaussianProduct, PiShape, SigmoidDifference, SigmoidProduct, Spike), ``edge``
(Binary, Concave, Ramp, Sigmoid, SShape, ZShape) and ``takagi_sugeno`` (Constant, Linear, Function);
``base`` has what they share (``Term``; see its docstring for the methods).

``make_term(kind, name, text, variable_names)`` builds one from its FLL parameters (``text``: the numbers
after the class name, or the formula of a ``Function``); ValueError names the problem.
"""
import math

from tutorial_controller.fuzzy.terms.basic import Discrete, Rectangle, Trapezoid, Triangle
from tutorial_controller.fuzzy.terms.edge import Binary, Concave, Ramp, Sigmoid, SShape, ZShape
from tutorial_controller.fuzzy.terms.extended import (Bell, Cosine, Gaussian, GaussianProduct, PiShape,
                                                      SigmoidDifference, SigmoidProduct, Spike)
from tutorial_controller.fuzzy.terms.takagi_sugeno import Constant, Function, Linear

TAKAGI_SUGENO = (Constant, Linear, Function)
TERM_CLASSES = {cls.__name__: cls for cls in (
    Triangle, Trapezoid, Rectangle, Discrete, Bell, Cosine, Gaussian, GaussianProduct, PiShape, SigmoidDifference,
    SigmoidProduct, Spike, Binary, Concave, Ramp, Sigmoid, SShape, ZShape, Constant, Linear, Function)}


def make_term(kind, name, text, variable_names):
    """The term ``kind`` named ``name`` from its FLL parameter text; ValueError says what is wrong.
    ``variable_names``: the variables a Function may read (those defined before its variable)."""
    cls = TERM_CLASSES.get(kind)
    if cls is None:
        raise ValueError('term class %r is not supported (supported: %s)' % (kind, ', '.join(sorted(TERM_CLASSES))))
    if cls is Function:
        return Function(name, text.strip(), variable_names)
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        raise ValueError('term %s %s: parameters must be numbers, got %r' % (name, kind, text))
    if not all(math.isfinite(v) for v in values) and cls is not Triangle and cls is not Trapezoid:
        raise ValueError('term %s %s: parameters must be finite, got %r' % (name, kind, text))
    if cls is Discrete:
        if len(values) < 2:
            raise ValueError('term %s Discrete: needs pairs x y, got %r' % (name, text))
        height = values.pop() if len(values) % 2 else 1.0
        if any(b < a for a, b in zip(values[0::2], values[2::2])):
            raise ValueError('term %s Discrete: x values must be ascending, got %r' % (name, text))
        return Discrete(name, values, height)
    if cls is Linear:
        return Linear(name, values)
    if cls is Constant:
        if len(values) != 1:
            raise ValueError('term %s Constant: takes 1 value, got %d' % (name, len(values)))
        return Constant(name, values)
    if len(values) not in (cls.arity, cls.arity + 1):
        raise ValueError('term %s %s: takes %d parameters (and an optional height), got %d'
                         % (name, kind, cls.arity, len(values)))
    if not all(math.isfinite(v) for v in values[cls.arity:]):
        raise ValueError('term %s %s: the height must be finite, got %r' % (name, kind, text))
    height = values[cls.arity] if len(values) > cls.arity else 1.0
    return cls(name, values[:cls.arity], height)
