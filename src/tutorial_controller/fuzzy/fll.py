"""Export a fuzzy definition to fuzzylite's FLL text (what QtFuzzyLite and the fuzzylite CLI read).

``out_of_range: zero`` is fuzzylite's native behaviour (terms lie within their range, so a value outside
fires nothing and the output takes its default); ``clamp`` becomes ``lock-range: true`` on the inputs,
which makes fuzzylite bound the value to the range. Numbers are written with full precision (repr).
"""
from tutorial_controller.fuzzy.membership import SHAPES

_FLL_SHAPES = {'triangle': 'Triangle', 'trapezoid': 'Trapezoid'}
_FLL_AND = {'min': 'Minimum', 'product': 'AlgebraicProduct'}
assert set(_FLL_SHAPES) == set(SHAPES)


def _number(value):
    return repr(float(value))


def _variable_lines(variable):
    lines = ['  enabled: true', '  range: %s %s' % (_number(variable.low), _number(variable.high))]
    terms = ['  term: %s %s %s' % (name, _FLL_SHAPES[shape.kind], ' '.join(_number(v) for v in shape.vertices))
             for name, shape in variable.terms.items()]
    return lines, terms


def to_fll(definition):
    """The FLL text of ``definition``."""
    lock_inputs = 'true' if definition.out_of_range == 'clamp' else 'false'
    lines = ['Engine: %s' % definition.name.replace(' ', '_')]
    for variable in definition.inputs:
        head, terms = _variable_lines(variable)
        lines += ['InputVariable: %s' % variable.name] + head + ['  lock-range: %s' % lock_inputs] + terms
    output = definition.output
    head, terms = _variable_lines(output)
    lines += ['OutputVariable: %s' % output.name] + head + [
        '  lock-range: false',
        '  aggregation: Maximum',
        '  defuzzifier: Centroid %d' % definition.resolution,
        '  default: %s' % _number(definition.default),
        '  lock-previous: false'] + terms
    lines += ['RuleBlock: rules', '  enabled: true',
              '  conjunction: %s' % _FLL_AND[definition.and_operator],
              '  disjunction: Maximum', '  implication: Minimum', '  activation: General']
    output_names = output.term_names
    for antecedent, consequent in definition.rules:
        conditions = ' and '.join('%s is %s' % (variable.name, variable.term_names[index])
                                  for variable, index in zip(definition.inputs, antecedent))
        lines.append('  rule: if %s then %s is %s' % (conditions, output.name, output_names[consequent]))
    return '\n'.join(lines) + '\n'
