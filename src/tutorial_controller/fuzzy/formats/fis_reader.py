"""The FIS reader: MATLAB's FIS (Fuzzy Logic Toolbox, Octave's fuzzy-logic-toolkit), read as fuzzylite
6.0's importer reads it (pure, no rospy).

``load_fis(path)``/``read_fis(text, source)`` give a FuzzyDefinition. [System] sets every rule block's
AndMethod, OrMethod, ImpMethod and every output's AggMethod and DefuzzMethod (min prod bounded_difference
drastic_product einstein_product hamacher_product nilpotent_minimum; max probor bounded_sum
normalized_sum drastic_sum einstein_sum hamacher_sum nilpotent_maximum sum; centroid bisector lom mom som
wtaver wtsum; the integral ones at fuzzylite's default resolution, 100). Membership functions map to the
term library (trimf trapmf gaussmf gauss2mf gbellmf sigmf dsigmf psigmf smf zmf pimf constant linear
function, and fuzzylite's binarymf rampmf rectmf concavemf cosinemf spikemf discretemf), MATLAB's parameter order
turned into fuzzylite's; a parameter past the shape's is its height (binarymf is Binary). Rules are
index rows ("1 2, 3 (1) : 1"):
0 leaves a variable out, a negative index is ``not``, the fractions .01 .05 .2 .3 .4 .99 are seldom,
somewhat, very, extremely, very very and any (a row without input codes, which fuzzylite's own FIS
export writes for a chained rule, is skipped, as fuzzylite skips it, and named in ``definition.notes``);
the weight is rounded to 3 decimals as fuzzylite writes it
into the rule. fuzzylite's extensions Enabled, Default, LockPrevious and LockRange are read too; an
output without Default defaults to NaN. Anything else is refused naming the file line and the feature.
The writer is ``fis_writer.to_fis``.
"""
import math

from tutorial_controller.fuzzy.formats.common import definition_at_lines, new_block, new_variable, valid_name
from tutorial_controller.fuzzy.numeric import to_scalar

TNORMS = {'min': 'Minimum', 'prod': 'AlgebraicProduct', 'bounded_difference': 'BoundedDifference',
          'drastic_product': 'DrasticProduct', 'einstein_product': 'EinsteinProduct',
          'hamacher_product': 'HamacherProduct', 'nilpotent_minimum': 'NilpotentMinimum'}
SNORMS = {'max': 'Maximum', 'probor': 'AlgebraicSum', 'bounded_sum': 'BoundedSum', 'normalized_sum': 'NormalizedSum',
          'drastic_sum': 'DrasticSum', 'einstein_sum': 'EinsteinSum', 'hamacher_sum': 'HamacherSum',
          'nilpotent_maximum': 'NilpotentMaximum', 'sum': 'UnboundedSum'}
DEFUZZIFIERS = {'centroid': 'Centroid', 'bisector': 'Bisector', 'lom': 'LargestOfMaximum', 'mom': 'MeanOfMaximum',
                'som': 'SmallestOfMaximum', 'wtaver': 'WeightedAverage', 'wtsum': 'WeightedSum'}
CLASSES = {'binarymf': 'Binary', 'concavemf': 'Concave', 'constant': 'Constant', 'cosinemf': 'Cosine',
           'discretemf': 'Discrete', 'function': 'Function', 'gbellmf': 'Bell', 'gaussmf': 'Gaussian', 'gauss2mf': 'GaussianProduct',
           'linear': 'Linear', 'pimf': 'PiShape', 'rampmf': 'Ramp', 'rectmf': 'Rectangle', 'smf': 'SShape',
           'sigmf': 'Sigmoid', 'dsigmf': 'SigmoidDifference', 'psigmf': 'SigmoidProduct', 'spikemf': 'Spike',
           'trapmf': 'Trapezoid', 'trimf': 'Triangle', 'zmf': 'ZShape'}
# MATLAB's parameter order -> fuzzylite's (indices into the MATLAB list)
ORDER = {'gbellmf': (2, 0, 1), 'gaussmf': (1, 0), 'gauss2mf': (1, 0, 3, 2), 'sigmf': (1, 0), 'dsigmf': (1, 0, 2, 3),
         'psigmf': (1, 0, 2, 3)}
HEDGE_CODES = ((0.01, ['seldom']), (0.05, ['somewhat']), (0.2, ['very']), (0.3, ['extremely']),
               (0.4, ['very', 'very']), (0.99, ['any']))
_SYSTEM_KEYS = {'Name', 'AndMethod', 'OrMethod', 'ImpMethod', 'AggMethod', 'DefuzzMethod', 'Type', 'Version',
                'NumInputs', 'NumOutputs', 'NumRules', 'NumMFs'}


def load_fis(path):
    with open(path) as stream:
        return read_fis(stream.read(), source=path)


def _fail(source, number, message):
    raise ValueError('%s:%d: %s' % (source, number, message))


def _number(text, source, number, what):
    try:
        return to_scalar(text)
    except ValueError:
        _fail(source, number, '%s: expected a number, got %r' % (what, text))


def read_fis(text, source='<fis>'):
    """The FuzzyDefinition of the FIS ``text``; ValueError 'source:line: reason' on anything unsupported."""
    sections = []
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.split('//', 1)[0].split('#', 1)[0].strip()
        if not line or line.startswith('%'):
            continue
        line = line.replace("'", '')
        if line.startswith(('[System]', '[Input', '[Output', '[Rules]')):
            sections.append((line, number, []))
        elif not sections:
            _fail(source, number, '%r does not belong to any section' % line)
        else:
            sections[-1][2].append((number, line))
    spec = {'name': '', 'description': '', 'inputs': [], 'outputs': [], 'rule_blocks': []}
    lines = {}
    methods = {}
    rule_sections, notes = [], []
    for head, number, body in sections:
        if head.startswith('[System]'):
            for line_number, line in body:
                key, _, value = line.partition('=')
                key, value = key.strip(), value.strip()
                if key not in _SYSTEM_KEYS:
                    _fail(source, line_number, '[System] key %r is not supported' % key)
                if key == 'Name':
                    spec['name'] = value
                elif key.endswith('Method'):
                    methods[key] = (value, line_number)
        elif head.startswith(('[Input', '[Output')):
            output = head.startswith('[Output')
            collection = 'outputs' if output else 'inputs'
            variable = new_variable('', output, len(spec['inputs']) + len(spec['outputs']))
            path = (collection, len(spec[collection]))
            spec[collection].append(variable)
            lines[path] = number
            _variable(variable, body, output, path, lines, source)
        else:
            rule_sections.append((number, body))
    spec['name'] = spec['name'] or 'fuzzy'
    if rule_sections:
        block = new_block('')
        spec['rule_blocks'].append(block)
        lines[('rule_blocks', 0)] = rule_sections[0][0]
        for _, body in rule_sections:
            for line_number, line in body:
                rule = _rule(line, spec, source, line_number)
                if rule is None:
                    notes.append('%s:%d: a rule without input codes is skipped (fuzzylite cannot load it either)'
                                 % (source, line_number))
                    continue
                lines[('rule_blocks', 0, 'rules', len(block['rules']))] = line_number
                block['rules'].append(rule)
    _configure(spec, methods, source, lines)
    definition = definition_at_lines(spec, lines, source)
    definition.notes = notes
    return definition


def _variable(variable, body, output, path, lines, source):
    for number, line in body:
        parts = line.split('=')
        if len(parts) != 2:
            _fail(source, number, "expected 'key=value', got %r" % line)
        key, value = parts[0].strip(), parts[1].strip()
        if key == 'Name':
            variable['name'] = valid_name(value)
        elif key == 'Enabled':
            variable['enabled'] = abs(_number(value, source, number, key) - 1.0) < 1e-6
        elif key == 'Range':
            bounds = value.split()
            if len(bounds) != 2 or not bounds[0].startswith('[') or not bounds[1].endswith(']'):
                _fail(source, number, "Range: expected '[low high]', got %r" % value)
            variable['range'] = [_number(bounds[0][1:], source, number, key), _number(bounds[1][:-1], source, number, key)]
        elif key.startswith('MF'):
            lines[path + ('terms', len(variable['terms']))] = number
            variable['terms'].append(_term(value, source, number))
        elif key == 'NumMFs':
            pass
        elif output and key == 'Default':
            variable['default'] = _number(value, source, number, key)
        elif output and key in ('LockPrevious', 'LockRange'):
            flag = abs(_number(value, source, number, key) - 1.0) < 1e-6
            variable['lock_previous' if key == 'LockPrevious' else 'lock_range'] = flag
        else:
            _fail(source, number, 'key %r is not supported' % key)


def _term(text, source, number):
    """[name, Class, parameters] of "name:class,[p1 p2 ...]"."""
    line = text.replace('[', '').replace(']', '')
    name_class = line.split(':')
    if len(name_class) != 2 or len(name_class[1].split(',')) != 2:
        _fail(source, number, "expected a term 'name':'class',[parameters], got %r" % text)
    name, (kind, parameters) = name_class[0].strip(), name_class[1].split(',')
    kind, parameters = kind.strip(), [p.strip() for p in parameters.split()]
    if kind not in CLASSES:
        _fail(source, number, 'membership function %r is not supported (supported: %s)'
              % (kind, ', '.join(sorted(CLASSES))))
    order = ORDER.get(kind)
    if order and len(parameters) >= len(order):
        parameters = [parameters[i] for i in order] + parameters[len(order):]
    separator = '' if kind == 'function' else ' '
    return [valid_name(name), CLASSES[kind], separator.join(parameters)]


def _proposition(code, variable, source, number):
    index = int(math.floor(abs(code))) - 1
    fraction = math.fmod(abs(code), 1.0)
    if index >= len(variable['terms']):
        _fail(source, number, 'the code %r refers to a term variable %s does not have' % (code, variable['name']))
    words = ['not'] if code < 0 else []
    for value, hedges in HEDGE_CODES:
        if abs(fraction - value) < 1e-6:
            words += hedges
            break
    else:
        if abs(fraction) >= 1e-6:
            _fail(source, number, 'no hedge is defined in FIS for the fraction %g' % fraction)
    if index >= 0:
        words.append(variable['terms'][index][0])
    elif 'any' not in words:
        _fail(source, number, 'the code %r names no term (0.99 is any)' % code)
    return '%s is %s' % (variable['name'], ' '.join(words))


def _rule(line, spec, source, number):
    inputs_rest = line.split(',')
    if len(inputs_rest) != 2 or len(inputs_rest[1].split(':')) != 2:
        _fail(source, number, "expected a rule 'inputs, outputs (weight) : connective', got %r" % line)
    outputs_rest, connective = inputs_rest[1].split(':')
    input_codes, output_codes = inputs_rest[0].split(), outputs_rest.split()
    weight = output_codes.pop() if output_codes else ''
    if len(input_codes) != len(spec['inputs']) or len(output_codes) != len(spec['outputs']):
        _fail(source, number, 'expected %d input and %d output codes, got %r'
              % (len(spec['inputs']), len(spec['outputs']), line))
    antecedent = [_proposition(_number(c, source, number, 'code'), v, source, number)
                  for c, v in zip(input_codes, spec['inputs']) if abs(_number(c, source, number, 'code')) >= 1e-6]
    consequent = [_proposition(_number(c, source, number, 'code'), v, source, number)
                  for c, v in zip(output_codes, spec['outputs']) if abs(_number(c, source, number, 'code')) >= 1e-6]
    connective = connective.strip()
    if connective not in ('1', '2'):
        _fail(source, number, 'connective %r is neither 1 (and) nor 2 (or)' % connective)
    if not antecedent:   # fuzzylite's FIS export of a chained rule: fuzzylite cannot load it, it never fires
        return None
    if not consequent:
        _fail(source, number, 'a rule needs at least one output code (got %r)' % line)
    text = 'if %s then %s' % ((' and ' if connective == '1' else ' or ').join(antecedent), ' and '.join(consequent))
    weight = _number(weight.replace('(', '').replace(')', ''), source, number, 'weight')
    if abs(weight - 1.0) >= 1e-6:
        text += ' with %.3f' % weight   # fuzzylite writes the weight with its 3 decimals
    return text


def _configure(spec, methods, source, lines):
    """fuzzylite's Engine::configure with the [System] methods."""
    def translate(key, table, kind):
        if key not in methods or not methods[key][0]:
            return None
        value, number = methods[key]
        if value not in table:
            _fail(source, number, '%s %r is not supported (supported: %s)' % (kind, value, ', '.join(sorted(table))))
        return table[value]
    conjunction = translate('AndMethod', TNORMS, 'AndMethod')
    disjunction = translate('OrMethod', SNORMS, 'OrMethod')
    implication = translate('ImpMethod', TNORMS, 'ImpMethod')
    aggregation = translate('AggMethod', SNORMS, 'AggMethod')
    defuzzifier = translate('DefuzzMethod', DEFUZZIFIERS, 'DefuzzMethod')
    for block in spec['rule_blocks']:
        block.update(conjunction=conjunction, disjunction=disjunction, implication=implication)
    for output in spec['outputs']:
        output['aggregation'] = aggregation
        output['defuzzifier'] = [defuzzifier, ''] if defuzzifier else None
    for key in ('DefuzzMethod', 'AggMethod'):
        if key in methods:
            for index in range(len(spec['outputs'])):
                lines.setdefault(('outputs', index, 'defuzzifier' if key == 'DefuzzMethod' else 'aggregation'),
                                 methods[key][1])
    for key in ('AndMethod', 'OrMethod', 'ImpMethod'):
        if key in methods and spec['rule_blocks']:
            lines.setdefault(('rule_blocks', 0, {'AndMethod': 'conjunction', 'OrMethod': 'disjunction',
                                                 'ImpMethod': 'implication'}[key]), methods[key][1])
