"""What the FIS and FCL readers share with fuzzylite's importers: names as fuzzylite keeps them, numbers
as it reads them (pure)."""
import re

_C_NUMBER = re.compile(r'^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$')


def valid_name(name):
    """fuzzylite's Op::validName: the letters, digits, _ and . of a name ('unnamed' when blank)."""
    if not name.strip():
        return 'unnamed'
    return ''.join(c for c in name if c == '_' or c == '.' or (c.isascii() and c.isalnum()))


def to_scalar(text):
    """fuzzylite's Op::toScalar: a C number, nan, inf or -inf; ValueError otherwise."""
    text = text.strip()
    if _C_NUMBER.match(text):
        return float(text)
    if text in ('nan', 'inf', '-inf'):
        return float(text)
    raise ValueError('expected a number, got %r' % text)


def is_numeric(text):
    try:
        to_scalar(text)
        return True
    except ValueError:
        return False
