"""What the readers share: names as fuzzylite keeps them, numbers as it reads them, the blank variable and
rule block a reader fills in, and the model's problems turned into file lines (pure)."""
import math

from tutorial_controller.fuzzy.definition import FuzzyDefinition
from tutorial_controller.fuzzy.model import EngineError


def valid_name(name):
    """fuzzylite's Op::validName: the letters, digits, _ and . of a name ('unnamed' when blank)."""
    if not name.strip():
        return 'unnamed'
    return ''.join(c for c in name if c == '_' or c == '.' or (c.isascii() and c.isalnum()))


def definition_at_lines(spec, lines, source, law=None):
    """FuzzyDefinition(spec, law), an EngineError becoming 'source:line: reason' (every reader's)."""
    try:
        return FuzzyDefinition(spec, law)
    except EngineError as error:
        raise ValueError('%s:%s: %s' % (source, line_of(error.where, lines), error))


def line_of(where, lines):
    for length in range(len(where), -1, -1):
        if where[:length] in lines:
            return lines[where[:length]]
    return 1


def new_variable(name, output, position):
    variable = {'name': name, 'description': '', 'enabled': True, 'range': [0.0, 1.0], 'lock_range': False,
                'terms': [], 'position': position}
    if output:
        variable.update(aggregation=None, defuzzifier=None, default=math.nan, lock_previous=False)
    return variable


def new_block(name):
    return {'name': name, 'description': '', 'enabled': True, 'conjunction': None, 'disjunction': None,
            'implication': None, 'activation': 'General', 'rules': []}
