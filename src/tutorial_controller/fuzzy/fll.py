"""Export a fuzzy definition to fuzzylite's FLL text (what QtFuzzyLite and the fuzzylite CLI read).

``out_of_range: zero`` is fuzzylite's native behaviour (terms lie within their range, so a value outside
fires nothing and the output takes its default); ``clamp`` becomes ``lock-range: true`` on the inputs,
which makes fuzzylite bound the value to the range. Numbers are written with full precision (repr).
The incremental law's defaults go into the engine's description (``law: gain G limits LOW HIGH``, which
QtFuzzyLite keeps and ``fll_reader`` reads back), so export then import gives the identical definition.
A general definition (read from FLL beyond the YAML format) is written back from its engine description.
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


def law_description(law):
    """The engine description carrying the law's defaults ('' without any)."""
    if 'gain' not in law and 'limits' not in law:
        return ''
    text = 'law: gain %s' % _number(law.get('gain', 1.0))
    if 'limits' in law:
        text += ' limits %s %s' % tuple(_number(v) for v in law['limits'])
    return text


def to_fll(definition):
    """The FLL text of ``definition``."""
    raw = definition.to_dict()
    if definition.is_general:
        return _general_fll(raw['engine'], raw['law'])
    lock_inputs = 'true' if definition.out_of_range == 'clamp' else 'false'
    lines = ['Engine: %s' % definition.name.replace(' ', '_')]
    if law_description(raw['law']):
        lines.append('description: %s' % law_description(raw['law']))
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


def _flag(value):
    return 'true' if value else 'false'


def _description(item):
    return ['  description: %s' % item['description']] if item.get('description') else []


def _general_fll(spec, law):
    description = ' '.join(part for part in (spec.get('description', ''), law_description(law)) if part)
    if law_description(law) and law_description(law) in spec.get('description', ''):
        description = spec['description']
    lines = ['Engine: %s' % spec['name']] + (['description: %s' % description] if description else [])
    for key, section in (('inputs', 'InputVariable'), ('outputs', 'OutputVariable')):
        for variable in spec[key]:
            lines += ['%s: %s' % (section, variable['name'])] + _description(variable) + [
                      '  enabled: %s' % _flag(variable.get('enabled', True)),
                      '  range: %s %s' % tuple(_number(v) for v in variable['range']),
                      '  lock-range: %s' % _flag(variable.get('lock_range', False))]
            if key == 'outputs':
                defuzzifier = variable.get('defuzzifier')
                lines += ['  aggregation: %s' % (variable.get('aggregation') or 'none'),
                          '  defuzzifier: %s' % (' '.join(p for p in defuzzifier if p) if defuzzifier else 'none'),
                          '  default: %s' % _number(variable.get('default', float('nan'))),
                          '  lock-previous: %s' % _flag(variable.get('lock_previous', False))]
            lines += ['  term: %s %s %s' % tuple(term) for term in variable['terms']]
    for block in spec['rule_blocks']:
        lines += ['RuleBlock: %s' % block.get('name', '')] + _description(block) + [
            '  enabled: %s' % _flag(block.get('enabled', True))]
        lines += ['  %s: %s' % (key, block.get(key) or 'none') for key in ('conjunction', 'disjunction', 'implication')]
        lines += ['  activation: %s' % (block.get('activation') or 'none')]
        lines += ['  rule: %s' % rule for rule in block['rules']]
    return '\n'.join(lines) + '\n'


def run_fuzzylite(definition, points, program=None, decimals=12):
    """Evaluates ``definition`` at ``points`` (tuples of input values) with the fuzzylite CLI.

    Runs ``fuzzylite -i x.fll -of fld -d inputs.fld -o out.fld`` (Debian package ``fuzzylite``) on the
    exported FLL; returns the (first) output's values in the order of ``points``. The independent cross-check.
    """
    with tempfile.TemporaryDirectory(prefix='fll_') as folder:
        fll = os.path.join(folder, 'x.fll')
        with open(fll, 'w') as stream:
            stream.write(to_fll(definition))
        names = [v.name for v in definition.inputs]
        rows = run_fuzzylite_file(fll, names, [v.name for v in definition.outputs], points, program, decimals)
    return [row[0] for row in rows]


def run_fuzzylite_file(fll, input_names, output_names, points, program=None, decimals=12):
    """The fuzzylite CLI's outputs (one list per point, ``output_names`` order) for the FLL file ``fll``
    at ``points``, evaluated in that order by one engine (so lock-previous carries from point to point)."""
    program = program or shutil.which('fuzzylite')
    if program is None:
        raise RuntimeError('the fuzzylite command is not installed (Debian package fuzzylite)')
    with tempfile.TemporaryDirectory(prefix='fll_') as folder:
        inputs, outputs = (os.path.join(folder, name) for name in ('inputs.fld', 'out.fld'))
        with open(inputs, 'w') as stream:
            stream.write(' '.join(input_names) + '\n')
            stream.writelines(' '.join(repr(float(v)) for v in point) + '\n' for point in points)
        run = subprocess.run([program, '-i', fll, '-of', 'fld', '-d', inputs, '-o', outputs,
                              '-decimals', str(decimals)], check=True, capture_output=True, timeout=120)
        with open(outputs) as stream:
            rows = [line.split() for line in stream if line.strip()]
    if not rows:   # the program reports its errors on stdout and still exits 0
        raise RuntimeError('fuzzylite wrote nothing for %s: %s' % (fll, (run.stdout + run.stderr).decode().strip()))
    if rows[0] != list(input_names) + list(output_names) or len(rows) != len(points) + 1:
        raise RuntimeError('unexpected fuzzylite output: header %r, %d rows for %d points'
                           % (rows[0], len(rows) - 1, len(points)))
    return [[float(v) for v in row[len(input_names):]] for row in rows[1:]]
