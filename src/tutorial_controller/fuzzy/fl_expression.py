"""A safe evaluator for fuzzylite ``Function`` formulas: a tokenizer and a precedence-climbing parser that
build closures; nothing is handed to Python's eval or compile (pure, no rospy).

Grammar (fuzzylite's FunctionFactory, lowest precedence first): ``or``, ``and``, ``+ -``, ``* / %``,
``^`` (right associative), the unary ``~`` (negation; fuzzylite has no unary ``-``) and ``!`` (logical
not); numbers; variable
names; calls of fuzzylite's functions (``sin(x)``, ``pow(x, 2)``, ``fabs(a - b)``, ...). Logical results
are 1.0 or 0.0, with fuzzylite's tolerant equality. ``parse(text, names)`` returns ``f(variables) ->
float`` and raises ValueError (unknown name, function or syntax) at parse time, never at evaluation.
"""
import math
import re

from tutorial_controller.fuzzy.fl_ops import is_eq, is_ge, is_gt, is_le, is_lt


def _c_fmod(a, b):
    return math.fmod(a, b) if b != 0.0 else math.nan


def _c_div(a, b):
    if b == 0.0:
        return math.nan if a == 0.0 or a != a else math.copysign(math.inf, a) * math.copysign(1.0, b)
    return a / b


def _c_log(a):
    return -math.inf if a == 0.0 else (math.log(a) if a > 0.0 else math.nan)


def _guard(function):
    """C semantics: a domain error is NaN, not an exception."""
    def guarded(*args):
        try:
            return float(function(*args))
        except (ValueError, OverflowError):
            return math.nan
    return guarded


def _flag(condition):
    return 1.0 if condition else 0.0


FUNCTIONS = {name: (1, _guard(getattr(math, name))) for name in (
    'acos', 'asin', 'atan', 'ceil', 'cos', 'cosh', 'exp', 'fabs', 'floor', 'sin', 'sinh', 'sqrt', 'tan',
    'tanh', 'log10', 'log1p', 'expm1', 'acosh', 'asinh', 'atanh')}
FUNCTIONS.update({
    'abs': (1, abs), 'log': (1, _c_log), 'round': (1, _guard(lambda a: math.floor(a + 0.5) if a >= 0 else
                                                               math.ceil(a - 0.5))),
    'pow': (2, _guard(math.pow)), 'atan2': (2, math.atan2), 'fmod': (2, _c_fmod),
    'eq': (2, lambda a, b: _flag(is_eq(a, b))), 'neq': (2, lambda a, b: _flag(not is_eq(a, b))),
    'lt': (2, lambda a, b: _flag(is_lt(a, b))), 'le': (2, lambda a, b: _flag(is_le(a, b))),
    'gt': (2, lambda a, b: _flag(is_gt(a, b))), 'ge': (2, lambda a, b: _flag(is_ge(a, b))),
})

# binary operator -> (precedence, right associative, function)
_BINARY = {
    'or': (1, False, lambda a, b: _flag(is_eq(a, 1.0) or is_eq(b, 1.0))),
    'and': (2, False, lambda a, b: _flag(is_eq(a, 1.0) and is_eq(b, 1.0))),
    '+': (3, False, lambda a, b: a + b), '-': (3, False, lambda a, b: a - b),
    '*': (4, False, lambda a, b: a * b), '/': (4, False, _c_div), '%': (4, False, _c_fmod),
    '^': (5, True, _guard(math.pow)),
}
_UNARY = {'~': lambda a: -a, '!': lambda a: _flag(not is_eq(a, 1.0))}   # '-' is binary only, as in fuzzylite
_TOKEN = re.compile(r'\s*(?:(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_.]*)'
                    r'|(?P<op>[-+*/%^~!(),]))')


def _tokens(text):
    position, tokens = 0, []
    text = text.rstrip()
    while position < len(text):
        match = _TOKEN.match(text, position)
        if not match:
            raise ValueError('unexpected %r at column %d of %r' % (text[position:].strip()[:10], position + 1, text))
        position = match.end()
        kind = match.lastgroup
        value = match.group(kind)
        if kind == 'name' and value in ('and', 'or'):
            kind = 'op'
        tokens.append((kind, value))
    return tokens


class _Parser(object):
    def __init__(self, text, names):
        self.text, self.names, self.tokens, self.index = text, names, _tokens(text), 0

    def peek(self):
        return self.tokens[self.index] if self.index < len(self.tokens) else (None, None)

    def take(self, value=None):
        token = self.peek()
        if token[0] is None or (value is not None and token[1] != value):
            raise ValueError('expected %r in %r' % (value or 'more', self.text))
        self.index += 1
        return token

    def expression(self, minimum=1):
        left = self.unary()
        while True:
            kind, value = self.peek()
            if kind != 'op' or value not in _BINARY or _BINARY[value][0] < minimum:
                return left
            precedence, right_associative, function = _BINARY[value]
            self.take()
            right = self.expression(precedence if right_associative else precedence + 1)
            left = (lambda f, l, r: lambda v: f(l(v), r(v)))(function, left, right)

    def unary(self):
        kind, value = self.peek()
        if kind == 'op' and value in _UNARY:
            self.take()
            operand = self.power_operand()
            function = _UNARY[value]
            return lambda v: function(operand(v))
        return self.primary()

    def power_operand(self):
        """The operand of a unary operator: a primary, with a following ^ binding tighter (-x^2 = -(x^2))."""
        base = self.unary()
        kind, value = self.peek()
        if kind == 'op' and value == '^':
            self.take()
            exponent = self.expression(_BINARY['^'][0])
            power = _BINARY['^'][2]
            return lambda v: power(base(v), exponent(v))
        return base

    def primary(self):
        kind, value = self.take()
        if kind == 'number':
            number = float(value)
            return lambda v: number
        if kind == 'op' and value == '(':
            inner = self.expression()
            self.take(')')
            return inner
        if kind == 'name':
            if self.peek() == ('op', '('):
                if value not in FUNCTIONS:
                    raise ValueError('unknown function %r in %r (known: %s)'
                                     % (value, self.text, ', '.join(sorted(FUNCTIONS))))
                arity, function = FUNCTIONS[value]
                self.take('(')
                arguments = [self.expression()]
                while self.peek() == ('op', ','):
                    self.take()
                    arguments.append(self.expression())
                self.take(')')
                if len(arguments) != arity:
                    raise ValueError('%s takes %d arguments, got %d in %r' % (value, arity, len(arguments), self.text))
                if arity == 1:
                    only = arguments[0]
                    return lambda v: function(only(v))
                first, second = arguments
                return lambda v: function(first(v), second(v))
            if value not in self.names:
                raise ValueError('unknown variable %r in %r (known: %s)'
                                 % (value, self.text, ', '.join(sorted(self.names))))
            return lambda v: v[value]
        raise ValueError('unexpected %r in %r' % (value, self.text))


def parse(text, names):
    """``f(variables)`` for the formula ``text``; ``names``: the variable names it may use."""
    if not text.strip():
        raise ValueError('empty formula')
    parser = _Parser(text, set(names))
    function = parser.expression()
    if parser.peek()[0] is not None:
        raise ValueError('unexpected %r after the formula in %r' % (parser.peek()[1], text))
    return function
