"""MATLAB's FIS (Fuzzy Logic Toolbox, Octave's fuzzy-logic-toolkit), read as fuzzylite 6.0's importer
reads it, and written (pure, no rospy).

``load_fis(path)``/``read_fis(text, source)`` give a FuzzyDefinition. [System] sets every rule block's
AndMethod, OrMethod, ImpMethod and every output's AggMethod and DefuzzMethod (min prod bounded_difference
drastic_product einstein_product hamacher_product nilpotent_minimum; max probor bounded_sum
normalized_sum drastic_sum einstein_sum hamacher_sum nilpotent_maximum sum; centroid bisector lom mom som
wtaver wtsum; the integral ones at fuzzylite's default resolution, 100). Membership functions map to the
term library (trimf trapmf gaussmf gauss2mf gbellmf sigmf dsigmf psigmf smf zmf pimf constant linear
function, and fuzzylite's rampmf rectmf concavemf cosinemf spikemf discretemf), MATLAB's parameter order
turned into fuzzylite's; a parameter past the shape's is its height. Rules are index rows ("1 2, 3 (1) : 1"):
0 leaves a variable out, a negative index is ``not``, the fractions .01 .05 .2 .3 .4 .99 are seldom,
somewhat, very, extremely, very very and any (a row without input codes, which fuzzylite's own FIS
export writes for a chained rule, is skipped, as fuzzylite skips it, and named in ``definition.notes``);
the weight is rounded to 3 decimals as fuzzylite writes it
into the rule. fuzzylite's extensions Enabled, Default, LockPrevious and LockRange are read too; an
output without Default defaults to NaN. Anything else is refused naming the file line and the feature.

``to_fis(definition)`` writes an engine FIS expresses: one set of methods for every block and output,
rules of input propositions joined by one connective, each input at most once; ``fis_losses`` lists what
the text does not carry (an integral defuzzifier's resolution, the law's defaults).
"""
import math

from tutorial_controller.fuzzy.formats.common import to_scalar, valid_name
from tutorial_controller.fuzzy.formats.fll import definition_at_lines, new_block, new_variable

TNORMS = {'min': 'Minimum', 'prod': 'AlgebraicProduct', 'bounded_difference': 'BoundedDifference',
          'drastic_product': 'DrasticProduct', 'einstein_product': 'EinsteinProduct',
          'hamacher_product': 'HamacherProduct', 'nilpotent_minimum': 'NilpotentMinimum'}
SNORMS = {'max': 'Maximum', 'probor': 'AlgebraicSum', 'bounded_sum': 'BoundedSum', 'normalized_sum': 'NormalizedSum',
          'drastic_sum': 'DrasticSum', 'einstein_sum': 'EinsteinSum', 'hamacher_sum': 'HamacherSum',
          'nilpotent_maximum': 'NilpotentMaximum', 'sum': 'UnboundedSum'}
DEFUZZIFIERS = {'centroid': 'Centroid', 'bisector': 'Bisector', 'lom': 'LargestOfMaximum', 'mom': 'MeanOfMaximum',
                'som': 'SmallestOfMaximum', 'wtaver': 'WeightedAverage', 'wtsum': 'WeightedSum'}
CLASSES = {'concavemf': 'Concave', 'constant': 'Constant', 'cosinemf': 'Cosine', 'discretemf': 'Discrete',
           'function': 'Function', 'gbellmf': 'Bell', 'gaussmf': 'Gaussian', 'gauss2mf': 'GaussianProduct',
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


# ---- writer ---------------------------------------------------------------------------------------------

_TO_TNORM = {v: k for k, v in TNORMS.items()}
_TO_SNORM = {v: k for k, v in SNORMS.items()}
_TO_DEFUZZIFIER = {v: k for k, v in DEFUZZIFIERS.items()}
_TO_CLASS = {v: k for k, v in CLASSES.items()}
_FROM_ORDER = {kind: tuple(order.index(i) for i in range(len(order))) for kind, order in ORDER.items()}
_HEDGE_FRACTIONS = {('seldom',): 0.01, ('somewhat',): 0.05, ('very',): 0.2, ('extremely',): 0.3,
                    ('very', 'very'): 0.4, ('any',): 0.99, (): 0.0}


def _fis_number(value):
    return repr(float(value))


def to_fis(definition):
    """The FIS text of ``definition``; ValueError naming what FIS cannot express."""
    from tutorial_controller.fuzzy.rules import Proposition
    engine = definition.engine
    if len(engine.blocks) > 1:
        raise ValueError('FIS has one rule block, %s has %d' % (engine.name, len(engine.blocks)))
    block = engine.blocks[0] if engine.blocks else None
    outputs = engine.outputs
    kinds = {(o.aggregation, o.defuzzifier[0]) for o in outputs}
    if len(kinds) != 1:
        raise ValueError('FIS has one aggregation and defuzzifier for every output, %s has %s' % (engine.name, kinds))
    aggregation, defuzzifier = kinds.pop()
    weighted = defuzzifier in ('WeightedAverage', 'WeightedSum')
    for output in outputs:   # FIS's weighted defuzzifiers are Automatic: Tsukamoto, as fuzzylite infers it
        if weighted and output.defuzzifier[1] == 'TakagiSugeno' and any(t.monotonic for t in output.terms.values()):
            raise ValueError('FIS has no TakagiSugeno type for the monotonic terms of output %s' % output.name)
    lines = ['[System]', "Name='%s'" % engine.name, "Type='%s'" % ('sugeno' if weighted else 'mamdani'),
             'Version=2.0', 'NumInputs=%d' % len(engine.inputs), 'NumOutputs=%d' % len(outputs),
             'NumRules=%d' % (len(block.rules) if block else 0)]
    for key, value, table in (('AndMethod', block and block.conjunction, _TO_TNORM),
                              ('OrMethod', block and block.disjunction, _TO_SNORM),
                              ('ImpMethod', block and block.implication, _TO_TNORM),
                              ('AggMethod', aggregation, _TO_SNORM),
                              ('DefuzzMethod', defuzzifier, _TO_DEFUZZIFIER)):
        lines.append("%s='%s'" % (key, table[value] if value else ''))
    for kind, variables in (('Input', engine.inputs), ('Output', outputs)):
        for number, variable in enumerate(variables, 1):
            lines += ['', '[%s%d]' % (kind, number), "Name='%s'" % variable.name,
                      'Range=[%s %s]' % (_fis_number(variable.low), _fis_number(variable.high)),
                      'NumMFs=%d' % len(variable.terms)]
            if not variable.enabled:
                lines.append('Enabled=0')
            if variable.is_output:
                lines += ['Default=%s' % _fis_number(variable.default),
                          'LockPrevious=%d' % variable.lock_previous, 'LockRange=%d' % variable.lock_range]
            elif variable.lock_range:
                raise ValueError('FIS has no lock-range for inputs (%s)' % variable.name)
            for index, (name, term) in enumerate(variable.terms.items(), 1):
                lines.append("MF%d='%s':'%s',[%s]" % (index, name, _TO_CLASS[term.kind], _fis_parameters(term)))
    lines += ['', '[Rules]']
    for rule in (block.rules if block else ()):
        operators = rule.operators
        if len(operators) > 1 or len(rule.conclusions) != len({p.index for p in rule.conclusions}):
            raise ValueError('FIS cannot express the rule %r' % rule.text)
        codes = [0.0] * len(engine.inputs)
        node, propositions = rule.antecedent, []
        stack = [node]
        while stack:
            node = stack.pop()
            if isinstance(node, Proposition):
                propositions.append(node)
            else:
                stack += [node[2], node[1]]
        for proposition in propositions:
            if proposition.output or codes[proposition.index]:
                raise ValueError('FIS cannot express the rule %r' % rule.text)
            codes[proposition.index] = _code(proposition, engine.inputs[proposition.index], rule)
        output_codes = [0.0] * len(outputs)
        for proposition in rule.conclusions:
            output_codes[proposition.index] = _code(proposition, outputs[proposition.index], rule)
        lines.append('%s, %s (%s) : %d' % (' '.join(_fis_number(c) for c in codes),
                                           ' '.join(_fis_number(c) for c in output_codes),
                                           _fis_number(rule.weight), 2 if operators == {'or'} else 1))
    return '\n'.join(lines) + '\n'


def fis_losses(definition):
    """What a FIS file of ``definition`` does not carry (its readers take fuzzylite's defaults instead)."""
    losses = ['output %s: resolution %d (FIS has none; fuzzylite reads 100)' % (o.name, o.defuzzifier[1])
              for o in definition.outputs if not isinstance(o.defuzzifier[1], str) and o.defuzzifier[1] != 100]
    if definition.law:
        losses.append('the law defaults %r (FIS has no description)' % (definition.law,))
    return losses


def _code(proposition, variable, rule):
    hedges = tuple(proposition.hedges)
    negative = hedges[:1] == ('not',)
    if negative:
        hedges = hedges[1:]
    if hedges not in _HEDGE_FRACTIONS:
        raise ValueError('FIS cannot express the hedges %s in %r' % (' '.join(proposition.hedges), rule.text))
    index = 0 if proposition.term is None else variable.term_names.index(proposition.term) + 1
    code = index + _HEDGE_FRACTIONS[hedges]
    return -code if negative else code


def _fis_parameters(term):
    if term.kind == 'Function':
        return term.fll_parameters()
    values = [float(v) for v in term.fll_parameters().split()]
    kind = _TO_CLASS[term.kind]
    order = _FROM_ORDER.get(kind)
    if order:
        values = [values[i] for i in order] + values[len(order):]
    return ' '.join(_fis_number(v) for v in values)
