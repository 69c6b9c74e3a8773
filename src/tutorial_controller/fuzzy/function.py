"""fuzzylite's ``Function`` formulas: parsed to a tree, evaluated by closures; never Python's eval (pure).

The grammar is fuzzylite 6.0's FunctionFactory, lowest precedence first: ``or``, ``and``, ``+ -``,
``* / %``, ``^`` (right associative), the prefix operators ``~`` (negation) and ``!`` (logical not), which
bind tighter than ``^`` (``~a^2`` is ``(-a)^2``); there is no unary ``-``. Operands are numbers (digits,
an optional point and an exponent without sign: fuzzylite splits ``1e-3`` at the ``-``, so it is
refused), variable names and calls of fuzzylite's functions. Logical results are 1.0 or 0.0, with
fuzzylite's tolerant equality.

``Formula(text, names)`` refuses (ValueError) an unknown name, function or a syntax error at once;
``formula.fast(values)`` evaluates on Python floats and may raise where C gives NaN or inf;
``formula.ieee(values)`` gives C's result (numpy float64): the evaluator calls it when ``fast`` raised.
"""
import math
import re

import numpy as np

from tutorial_controller.fuzzy.numeric import fl_max, fl_min, is_eq, is_ge, is_gt, is_le, is_lt


def _round(a, floor, ceil):
    return floor(a + 0.5) if a > 0.0 else ceil(a - 0.5)


def _flag(condition):
    return 1.0 if condition else 0.0


_COMPARISONS = {
    'eq': lambda a, b: _flag(is_eq(a, b)), 'neq': lambda a, b: _flag(not is_eq(a, b)),
    'lt': lambda a, b: _flag(is_lt(a, b)), 'le': lambda a, b: _flag(is_le(a, b)),
    'gt': lambda a, b: _flag(is_gt(a, b)), 'ge': lambda a, b: _flag(is_ge(a, b)),
    'min': fl_min, 'max': fl_max,
}
_UNARY_NAMES = ('acos', 'asin', 'atan', 'ceil', 'cos', 'cosh', 'exp', 'fabs', 'floor', 'log', 'log10', 'sin',
                'sinh', 'sqrt', 'tan', 'tanh', 'log1p', 'acosh', 'asinh', 'atanh')
_NUMPY_NAMES = {'acos': 'arccos', 'asin': 'arcsin', 'atan': 'arctan', 'acosh': 'arccosh', 'asinh': 'arcsinh',
                'atanh': 'arctanh'}

FAST = {name: (1, getattr(math, name)) for name in _UNARY_NAMES}
FAST.update({'abs': (1, abs), 'round': (1, lambda a: float(_round(a, math.floor, math.ceil))),
             'floor': (1, lambda a: float(math.floor(a))), 'ceil': (1, lambda a: float(math.ceil(a))),
             'pow': (2, math.pow), 'atan2': (2, math.atan2), 'fmod': (2, math.fmod)})
FAST.update((name, (2, function)) for name, function in _COMPARISONS.items())

IEEE = {name: (1, getattr(np, _NUMPY_NAMES.get(name, name))) for name in _UNARY_NAMES}
IEEE.update({'abs': (1, np.abs), 'round': (1, lambda a: _round(a, np.floor, np.ceil)),
             'pow': (2, np.power), 'atan2': (2, np.arctan2), 'fmod': (2, np.fmod)})
IEEE.update((name, (2, function)) for name, function in _COMPARISONS.items())
BUILTINS = frozenset(FAST) | {'and', 'or'}   # names a variable or term may not take

# binary operator -> (precedence, right associative, fast function, C function)
_LOGIC = {'or': lambda a, b: _flag(is_eq(a, 1.0) or is_eq(b, 1.0)),
          'and': lambda a, b: _flag(is_eq(a, 1.0) and is_eq(b, 1.0))}
_BINARY = {
    'or': (1, False, _LOGIC['or'], _LOGIC['or']), 'and': (2, False, _LOGIC['and'], _LOGIC['and']),
    '+': (3, False, lambda a, b: a + b, lambda a, b: np.float64(a) + b),
    '-': (3, False, lambda a, b: a - b, lambda a, b: np.float64(a) - b),
    '*': (4, False, lambda a, b: a * b, lambda a, b: np.float64(a) * b),
    '/': (4, False, lambda a, b: a / b, lambda a, b: np.float64(a) / b),
    '%': (4, False, math.fmod, np.fmod),
    '^': (5, True, math.pow, np.power),
}
_UNARY = {'~': lambda a: -a, '!': lambda a: _flag(not is_eq(a, 1.0))}
_SPLIT = re.compile(r'([()!~^*/%+,-])')
_NUMBER = re.compile(r'^(?:\d+\.?\d*|\.\d+)(?:[eE]\d+)?$|^(?:nan|inf)$')


def _tokens(text):
    return [token for token in _SPLIT.sub(r' \1 ', text).split()]


class Formula(object):
    """A parsed formula; ``names``: the variables it may use (besides nothing else)."""

    def __init__(self, text, names):
        self.text = text.strip()
        if not self.text:
            raise ValueError('empty formula')
        self.names = frozenset(names)
        self._tokens, self._index = _tokens(self.text), 0
        tree = self._expression(1)
        if self._index != len(self._tokens):
            raise ValueError('unexpected %r in %r' % (self._tokens[self._index], self.text))
        del self._tokens
        self.variables = frozenset(_names(tree))
        self.tree = tree
        self.fast = _compile(tree, FAST, 2, float)
        self.ieee = _compile(tree, IEEE, 3, np.float64)

    def inline(self, x, values, constant):
        """The formula as a Python expression computing what ``fast`` computes: ``x`` names the argument,
        ``values`` the {name: value} mapping; ``constant(function)`` gives the name a function is read by."""
        return _source(self.tree, x, values, constant)

    def _peek(self):
        return self._tokens[self._index] if self._index < len(self._tokens) else None

    def _take(self, expected=None):
        token = self._peek()
        if token is None or (expected is not None and token != expected):
            raise ValueError('expected %r in %r' % (expected or 'more', self.text))
        self._index += 1
        return token

    def _expression(self, minimum):
        left = self._unary()
        while True:
            token = self._peek()
            if token not in _BINARY or _BINARY[token][0] < minimum:
                return left
            precedence, right_associative = _BINARY[token][:2]
            self._take()
            right = self._expression(precedence if right_associative else precedence + 1)
            left = ('binary', token, left, right)

    def _unary(self):
        if self._peek() in _UNARY:
            operator = self._take()
            return ('unary', operator, self._unary())
        return self._primary()

    def _primary(self):
        token = self._take()
        if token == '(':
            inner = self._expression(1)
            self._take(')')
            return inner
        if _NUMBER.match(token):
            return ('number', float(token))
        if token in FAST:
            arity = FAST[token][0]
            self._take('(')
            arguments = [self._expression(1)]
            while self._peek() == ',':
                self._take()
                arguments.append(self._expression(1))
            self._take(')')
            if len(arguments) != arity:
                raise ValueError('%s takes %d arguments, got %d in %r' % (token, arity, len(arguments), self.text))
            return ('call', token, arguments)
        if token in self.names:
            return ('variable', token)
        if token in _BINARY or token in (')', ','):
            raise ValueError('unexpected %r in %r' % (token, self.text))
        raise ValueError('unknown variable %r in %r (known: %s)' % (token, self.text, ', '.join(sorted(self.names))))


def _names(tree):
    kind = tree[0]
    if kind == 'variable':
        return {tree[1]}
    if kind == 'unary':
        return _names(tree[2])
    if kind == 'binary':
        return _names(tree[2]) | _names(tree[3])
    if kind == 'call':
        return set().union(*(_names(argument) for argument in tree[2]))
    return set()


def _source(tree, x, values, constant):
    kind = tree[0]
    if kind == 'number':
        return '(%r)' % tree[1]
    if kind == 'variable':
        return x if tree[1] == 'x' else '%s[%r]' % (values, tree[1])
    if kind == 'unary':
        operand = _source(tree[2], x, values, constant)
        return '(-%s)' % operand if tree[1] == '~' else '%s(%s)' % (constant(_UNARY['!']), operand)
    if kind == 'binary':
        left, right = (_source(t, x, values, constant) for t in tree[2:])
        if tree[1] in ('+', '-', '*', '/'):
            return '(%s %s %s)' % (left, tree[1], right)
        return '%s(%s, %s)' % (constant(_BINARY[tree[1]][2]), left, right)
    arguments = ', '.join(_source(t, x, values, constant) for t in tree[2])
    return '%s(%s)' % (constant(FAST[tree[1]][1]), arguments)


def _compile(tree, functions, column, number):
    """Closures computing ``tree``; ``column`` picks the fast or the C operator function."""
    kind = tree[0]
    if kind == 'number':
        value = number(tree[1])
        return lambda values: value
    if kind == 'variable':
        name = tree[1]
        return lambda values: values[name]
    if kind == 'unary':
        function, operand = _UNARY[tree[1]], _compile(tree[2], functions, column, number)
        return lambda values: function(operand(values))
    if kind == 'binary':
        function = _BINARY[tree[1]][column]
        left, right = (_compile(t, functions, column, number) for t in tree[2:])
        return lambda values: function(left(values), right(values))
    function = functions[tree[1]][1]
    arguments = [_compile(t, functions, column, number) for t in tree[2]]
    if len(arguments) == 1:
        only = arguments[0]
        return lambda values: function(only(values))
    first, second = arguments
    return lambda values: function(first(values), second(values))
