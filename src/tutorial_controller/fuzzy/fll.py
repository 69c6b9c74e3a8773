"""Export a fuzzy definition to fuzzylite's FLL text (what QtFuzzyLite and the fuzzylite CLI read).

``out_of_range: zero`` is fuzzylite's native behaviour (terms lie within their range, so a value outside
fires nothing and the output takes its default); ``clamp`` becomes ``lock-range: true`` on the inputs,
which makes fuzzylite bound the value to the range. Numbers are written with full precision (repr).
"""
import os
import shutil
import subprocess
import tempfile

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


def run_fuzzylite(definition, points, program=None, decimals=12):
    """Evaluates ``definition`` at ``points`` (tuples of input values) with the fuzzylite CLI.

    Runs ``fuzzylite -i x.fll -of fld -d inputs.fld -o out.fld`` (Debian package ``fuzzylite``) on the
    exported FLL; returns the output values in the order of ``points``. The independent cross-check.
    """
    program = program or shutil.which('fuzzylite')
    if program is None:
        raise RuntimeError('the fuzzylite command is not installed (Debian package fuzzylite)')
    names = [v.name for v in definition.inputs]
    with tempfile.TemporaryDirectory(prefix='fll_') as folder:
        fll, inputs, outputs = (os.path.join(folder, name) for name in ('x.fll', 'inputs.fld', 'out.fld'))
        with open(fll, 'w') as stream:
            stream.write(to_fll(definition))
        with open(inputs, 'w') as stream:
            stream.write(' '.join(names) + '\n')
            stream.writelines(' '.join(repr(float(v)) for v in point) + '\n' for point in points)
        subprocess.run([program, '-i', fll, '-of', 'fld', '-d', inputs, '-o', outputs,
                        '-decimals', str(decimals)], check=True, capture_output=True, timeout=120)
        with open(outputs) as stream:
            rows = [line.split() for line in stream if line.strip()]
    if rows[0] != names + [definition.output.name] or len(rows) != len(points) + 1:
        raise RuntimeError('unexpected fuzzylite output: header %r, %d rows for %d points'
                           % (rows[0], len(rows) - 1, len(points)))
    return [float(row[-1]) for row in rows[1:]]
