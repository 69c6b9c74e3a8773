"""The YAML writer: ``to_yaml(definition)``, a definition the package's YAML format expresses as that
format's text (``yaml_reader`` reads it back as the same definition) (pure, no rospy).

The format is the chapter's Mamdani controller (see ``yaml_reader``): Triangle and Trapezoid terms of
height 1 within their variable's range, one output, one rule block of complete rows (each input once,
in order, no hedges, weight 1) with Minimum or AlgebraicProduct, Minimum implication, Maximum
aggregation, Centroid, activation General, every input with the same lock-range. Anything else raises
ValueError naming what YAML cannot express.
"""
import math

from tutorial_controller.fuzzy.formats.yaml_reader import AND_OPERATORS, SHAPES
from tutorial_controller.fuzzy.rules import and_chain

_AND = {v: k for k, v in AND_OPERATORS.items()}
_SHAPE = {kind: shape for shape, (kind, _) in SHAPES.items()}


def _number(value):
    value = float(value)   # integers as YAML is written by hand; -0.0 keeps its sign (the digest's repr)
    if value.is_integer() and abs(value) < 1e15 and (value != 0.0 or math.copysign(1.0, value) > 0):
        return repr(int(value))
    return repr(value)


def _refuse(definition, what):
    raise ValueError('YAML cannot express %s of %s' % (what, definition.name))


def _variable(definition, variable, output):
    lines = ['  name: %s' % variable.name, '  range: [%s, %s]' % (_number(variable.low), _number(variable.high))]
    if output:
        lines.append('  default: %s' % _number(variable.default))
    lines.append('  terms:')
    for name, term in variable.terms.items():
        if term.kind not in _SHAPE or term.height != 1.0:
            _refuse(definition, 'the term %s %s (Triangles and Trapezoids of height 1 only)' % (name, term.kind))
        if term.params[0] < variable.low or term.params[-1] > variable.high:
            _refuse(definition, 'the term %s beyond its range' % name)
        lines.append('    %s: [%s, %s]' % (name, _SHAPE[term.kind], ', '.join(_number(v) for v in term.params)))
    return lines


def to_yaml(definition):
    """The YAML text of ``definition``; ValueError naming what YAML cannot express."""
    engine = definition.engine
    if len(engine.outputs) != 1 or len(engine.blocks) != 1:
        _refuse(definition, 'more than one output or rule block')
    output, block = engine.outputs[0], engine.blocks[0]
    locks = {v.lock_range for v in engine.inputs}
    if len(locks) > 1:
        _refuse(definition, 'inputs with and without lock-range')
    if (output.aggregation, output.defuzzifier[0], block.implication, block.activation.name) != \
            ('Maximum', 'Centroid', 'Minimum', 'General') or output.lock_previous or output.lock_range:
        _refuse(definition, 'an engine other than Maximum, Centroid, Minimum implication, General activation')
    if len(engine.inputs) > 1 and block.conjunction not in _AND or not math.isfinite(output.default):
        _refuse(definition, 'the conjunction %s or the default %r' % (block.conjunction, output.default))
    if not all(v.enabled for v in engine.inputs + engine.outputs) or not block.enabled:
        _refuse(definition, 'a disabled variable or rule block')
    rows = []
    for rule in block.rules:
        chain = and_chain(rule.antecedent)
        if chain is None or len(chain) != len(engine.inputs) or rule.weight != 1.0 or len(rule.conclusions) != 1 \
                or any(p.output or p.hedges or p.term is None or p.index != i for i, p in enumerate(chain)) \
                or rule.conclusions[0].hedges:
            _refuse(definition, 'the rule %r (rows: one term per input, in order, then the output term)' % rule.text)
        rows.append('  - [%s]' % ', '.join([p.term for p in chain] + [rule.conclusions[0].term]))
    lines = ['name: %s' % definition.name]
    description = engine.description.split('law:')[0].strip()
    if description:
        lines.append('description: %s' % description)
    lines.append('inputs:')
    for variable in engine.inputs:
        variable_lines = _variable(definition, variable, False)
        lines += ['  -' + variable_lines[0][1:]] + ['  ' + line for line in variable_lines[1:]]
    lines += ['output:'] + _variable(definition, output, True)
    lines += ['rules:'] + rows
    lines += ['and: %s' % _AND.get(block.conjunction, 'min'), 'implication: min', 'aggregation: max',
              'defuzzifier: centroid', 'resolution: %d' % output.defuzzifier[1],
              'out_of_range: %s' % ('clamp' if locks == {True} else 'zero')]
    law = definition.law
    if law:
        parts = (['gain: %r' % float(law['gain'])] if 'gain' in law else []) + \
                (['limits: [%r, %r]' % tuple(float(v) for v in law['limits'])] if 'limits' in law else [])
        lines.append('law: {%s}' % ', '.join(parts))
    return '\n'.join(lines) + '\n'
