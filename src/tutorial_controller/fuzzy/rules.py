"""fuzzylite's rule text: ``if <antecedent> then <conclusions> [with <weight>]`` (pure, no rospy).

The antecedent: propositions ``variable is [hedge ...] term`` (or ``variable is [hedge ...] any``) joined
by ``and`` and ``or``, both left associative, ``and`` binding tighter, with parentheses; a proposition may
name an output variable (it reads that output's activation so far: chained rules). Conclusions:
``output is [hedge ...] term`` joined by ``and``. The weight is any number (fuzzylite multiplies the
activation by it).
"""
import re

from tutorial_controller.fuzzy.hedges import HEDGES

RULE_KEYWORDS = ('if', 'is', 'and', 'or', 'then', 'with')
_RULE = re.compile(r'^\s*if\s+(?P<antecedent>.+?)\s+then\s+(?P<consequent>.+?)(?:\s+with\s+(?P<weight>\S+))?\s*$')
_WEIGHT = re.compile(r'^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$|^-?(?:nan|inf)$')


class Proposition(object):
    """``variable is [hedges] term``: ``output`` says which list ``index`` is in; ``term`` None for 'any'."""

    def __init__(self, output, index, term, hedges):
        self.output, self.index, self.term, self.hedges = output, index, term, hedges


class Rule(object):
    """``antecedent``: a Proposition or (operator, left, right); ``conclusions``: Propositions."""

    def __init__(self, text, antecedent, conclusions, weight):
        self.text, self.antecedent, self.conclusions, self.weight = text, antecedent, conclusions, weight
        self.operators = _operators(antecedent)


def _operators(node):
    if isinstance(node, Proposition):
        return set()
    return {node[0]} | _operators(node[1]) | _operators(node[2])


def parse_rule(text, inputs, outputs):
    """The Rule of ``text`` over the engine's variables; ValueError saying what is wrong."""
    match = _RULE.match(text)
    if not match:
        raise ValueError('expected "if <antecedent> then <consequent> [with <weight>]"')
    weight = 1.0
    if match.group('weight') is not None:
        if not _WEIGHT.match(match.group('weight')):
            raise ValueError('weight %r is not a number' % match.group('weight'))
        weight = float(match.group('weight'))
    tokens = match.group('antecedent').replace('(', ' ( ').replace(')', ' ) ').split()
    position = [0]

    def peek():
        return tokens[position[0]] if position[0] < len(tokens) else None

    def take():
        position[0] += 1
        return tokens[position[0] - 1]

    def joined(operator, operand):
        def parse():
            node = operand()
            while peek() == operator:
                take()
                node = (operator, node, operand())
            return node
        return parse

    def primary():
        if peek() == '(':
            take()
            node = disjunction()
            if peek() != ')':
                raise ValueError('missing ")"')
            take()
            return node
        return _proposition(tokens, position, inputs + outputs, len(inputs), antecedent=True)

    disjunction = joined('or', joined('and', primary))
    antecedent = disjunction()
    if peek() is not None:
        raise ValueError('unexpected %r in the antecedent' % peek())
    conclusions = []
    words = match.group('consequent').split()
    place = [0]
    while True:
        conclusions.append(_proposition(words, place, outputs, 0, antecedent=False))
        if place[0] == len(words):
            break
        if words[place[0]] != 'and':
            raise ValueError('unexpected %r in the consequent (conclusions are joined by "and")' % words[place[0]])
        place[0] += 1
    return Rule(text.strip(), antecedent, conclusions, weight)


def _proposition(tokens, position, variables, input_count, antecedent):
    """Reads 'variable is [hedge...] term' at tokens[position[0]]; advances position."""
    def take(what):
        if position[0] >= len(tokens):
            raise ValueError('expected %s at the end' % what)
        position[0] += 1
        return tokens[position[0] - 1]
    name = take('a variable')
    lookup = {v.name: i for i, v in enumerate(variables)}
    if name not in lookup:
        raise ValueError('unknown %svariable %r (known: %s)' % ('' if antecedent else 'output ', name,
                                                                ', '.join(v.name for v in variables)))
    index = lookup[name]
    if take('"is"') != 'is':
        raise ValueError('expected "is" after %r' % name)
    hedges = []
    while position[0] < len(tokens) and tokens[position[0]] in HEDGES:
        hedges.append(take('a hedge'))
        if hedges[-1] == 'any':
            break
    variable = variables[index]
    term = None
    if not hedges or hedges[-1] != 'any':
        term = take('a term')
        if term not in variable.terms:
            raise ValueError('%s has no term %r (terms: %s)' % (name, term, ', '.join(variable.term_names)))
    elif not antecedent:
        raise ValueError('"any" cannot conclude a rule')
    is_output = index >= input_count
    return Proposition(is_output, index - input_count if is_output else index, term, tuple(hedges))


def propositions(node):
    """The propositions of an antecedent, left to right."""
    if isinstance(node, Proposition):
        return [node]
    return propositions(node[1]) + propositions(node[2])


def and_chain(node):
    """The propositions of an antecedent made of "and" alone, left to right, else None."""
    chain = []
    while not isinstance(node, Proposition):
        if node[0] != 'and' or not isinstance(node[2], Proposition):
            return None
        chain.append(node[2])
        node = node[1]
    chain.append(node)
    return chain[::-1]
