"""The FCL reader: IEC 61131-7 FCL, read as fuzzylite 6.0's importer reads it (pure, no rospy).

``load_fcl(path)``/``read_fcl(text, source)`` give a FuzzyDefinition. ``//`` and ``#`` start comments,
``;`` is dropped. FUNCTION_BLOCK name; VAR_INPUT/VAR_OUTPUT declare the variables ("name : REAL");
FUZZIFY: RANGE := (low .. high), ENABLED : TRUE|FALSE, TERM name := Class parameters (a number alone is a
Constant, "(x, y) (x, y) ..." a Discrete); DEFUZZIFY: the same plus METHOD : COG|COA|LM|RM|MM|COGS|COGSS
(Centroid, Bisector, SmallestOfMaximum, LargestOfMaximum, MeanOfMaximum, WeightedAverage, WeightedSum;
the integral ones at fuzzylite's default resolution, 100), ACCU : S-norm, DEFAULT := value [| NC]
(NC: lock-previous), LOCK : PREVIOUS | RANGE; RULEBLOCK: AND, OR, ACT (T-norm: the implication),
ENABLED, RULE n : fuzzylite's rule text. Norms: MIN PROD BDIF DPROD EPROD HPROD NMIN, MAX ASUM BSUM NSUM
DSUM ESUM HSUM NMAX, NONE, or a fuzzylite class name. Anything else is refused naming the file line.
The writer is ``fcl_writer.to_fcl``.
"""
from tutorial_controller.fuzzy.formats.common import definition_at_lines, new_block, new_variable, valid_name
from tutorial_controller.fuzzy.numeric import is_numeric, to_scalar

TNORMS = {'NONE': None, 'MIN': 'Minimum', 'PROD': 'AlgebraicProduct', 'BDIF': 'BoundedDifference',
          'DPROD': 'DrasticProduct', 'EPROD': 'EinsteinProduct', 'HPROD': 'HamacherProduct', 'NMIN': 'NilpotentMinimum'}
SNORMS = {'NONE': None, 'MAX': 'Maximum', 'ASUM': 'AlgebraicSum', 'BSUM': 'BoundedSum', 'NSUM': 'NormalizedSum',
          'DSUM': 'DrasticSum', 'ESUM': 'EinsteinSum', 'HSUM': 'HamacherSum', 'NMAX': 'NilpotentMaximum'}
DEFUZZIFIERS = {'NONE': None, 'COG': 'Centroid', 'COA': 'Bisector', 'LM': 'SmallestOfMaximum', 'RM': 'LargestOfMaximum',
                'MM': 'MeanOfMaximum', 'COGS': 'WeightedAverage', 'COGSS': 'WeightedSum'}
_BLOCKS = {'VAR_INPUT': 'END_VAR', 'VAR_OUTPUT': 'END_VAR', 'FUZZIFY': 'END_FUZZIFY', 'DEFUZZIFY': 'END_DEFUZZIFY',
           'RULEBLOCK': 'END_RULEBLOCK'}


def load_fcl(path):
    with open(path) as stream:
        return read_fcl(stream.read(), source=path)


def _fail(source, number, message):
    raise ValueError('%s:%d: %s' % (source, number, message))


def read_fcl(text, source='<fcl>'):
    """The FuzzyDefinition of the FCL ``text``; ValueError 'source:line: reason' on anything unsupported."""
    spec = {'name': 'fuzzy', 'description': '', 'inputs': [], 'outputs': [], 'rule_blocks': []}
    lines = {}
    tag, block = None, []
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.split('//', 1)[0].split('#', 1)[0].replace(';', '').strip()
        if not line or line.startswith('%'):
            continue
        first = line.split()[0]
        if first == 'FUNCTION_BLOCK':
            if len(line.split()) > 1:
                spec['name'] = ' '.join(line.split()[1:])
            continue
        if first == 'END_FUNCTION_BLOCK':
            break
        if tag is None:
            if first not in _BLOCKS:
                _fail(source, number, 'unknown block %r (known: FUNCTION_BLOCK, %s)' % (first, ', '.join(sorted(_BLOCKS))))
            tag, block = first, [(number, line)]
        elif first == _BLOCKS[tag]:
            _process(tag, block, spec, lines, source)
            tag = None
        elif first in _BLOCKS:
            _fail(source, number, 'expected %s before %s' % (_BLOCKS[tag], first))
        else:
            block.append((number, line))
    if tag is not None:
        _fail(source, block[0][0], 'expected %s for the block %s' % (_BLOCKS[tag], tag))
    return definition_at_lines(spec, lines, source)


def _value(line, separator, source, number):
    parts = line.split(separator)
    if len(parts) != 2:
        _fail(source, number, 'expected "key %s value", got %r' % (separator, line))
    return parts[1].strip()


def _table(line, table, what, source, number):
    name = _value(line, ':', source, number)
    if name in table:
        return table[name]
    return name   # a fuzzylite class name, checked by the model


def _find(spec, collection, name, source, number):
    for index, variable in enumerate(spec[collection]):
        if variable['name'] == name:
            return index, variable
    _fail(source, number, 'no %s variable %r declared (VAR_%s)' % (collection[:-1], name,
                                                                 'INPUT' if collection == 'inputs' else 'OUTPUT'))


def _process(tag, block, spec, lines, source):
    (head_number, head), body = block[0], block[1:]
    if tag in ('VAR_INPUT', 'VAR_OUTPUT'):
        for number, line in body:
            parts = line.split(':')
            if len(parts) != 2:
                _fail(source, number, 'expected "name : type", got %r' % line)
            output = tag == 'VAR_OUTPUT'
            collection = 'outputs' if output else 'inputs'
            lines[(collection, len(spec[collection]))] = number
            spec[collection].append(new_variable(valid_name(parts[0]), output,
                                                 len(spec['inputs']) + len(spec['outputs'])))
        return
    if tag == 'RULEBLOCK':
        rule_block = new_block(head.split()[-1] if len(head.split()) > 1 else '')
        path = ('rule_blocks', len(spec['rule_blocks']))
        spec['rule_blocks'].append(rule_block)
        lines[path] = head_number
        for number, line in body:
            first = line.split()[0]
            keys = {'AND': ('conjunction', TNORMS), 'OR': ('disjunction', SNORMS), 'ACT': ('implication', TNORMS)}
            if first in keys:
                key, table = keys[first]
                rule_block[key] = _table(line, table, first, source, number)
                lines[path + (key,)] = number
            elif first == 'ENABLED':
                rule_block['enabled'] = _boolean(line, source, number)
            elif first == 'RULE':
                start = line.find(':')
                text = line[(start if start >= 0 else 4) + 1:].strip()
                lines[path + ('rules', len(rule_block['rules']))] = number
                rule_block['rules'].append(text)
            else:
                _fail(source, number, 'keyword %r is not supported in RULEBLOCK' % first)
        return
    output = tag == 'DEFUZZIFY'
    if ' ' not in head:
        _fail(source, head_number, 'expected the variable name after %s' % tag)
    collection = 'outputs' if output else 'inputs'
    index, variable = _find(spec, collection, valid_name(head[head.find(' ') + 1:]), source, head_number)
    path = (collection, index)
    for number, line in body:
        first = line.split()[0]
        if first == 'RANGE':
            variable['range'] = _range(line, source, number)
        elif first == 'ENABLED':
            variable['enabled'] = _boolean(line, source, number)
        elif first == 'TERM':
            lines[path + ('terms', len(variable['terms']))] = number
            variable['terms'].append(_term(line, source, number))
        elif output and first == 'METHOD':
            kind = _table(line, DEFUZZIFIERS, 'METHOD', source, number)
            variable['defuzzifier'] = [kind, ''] if kind else None
            lines[path + ('defuzzifier',)] = number
        elif output and first == 'ACCU':
            variable['aggregation'] = _table(line, SNORMS, 'ACCU', source, number)
            lines[path + ('aggregation',)] = number
        elif output and first == 'DEFAULT':
            values = _value(line, ':=', source, number).split('|')
            try:
                variable['default'] = to_scalar(values[0])
            except ValueError:
                _fail(source, number, 'DEFAULT: expected a number, got %r' % values[0].strip())
            flag = values[1].strip() if len(values) == 2 else ''
            if flag not in ('', 'NC') or len(values) > 2:
                _fail(source, number, 'DEFAULT: expected "value | NC", got %r' % line)
            variable['lock_previous'] = variable['lock_previous'] or flag == 'NC'
        elif output and first == 'LOCK':
            flags = {f.strip() for f in line[line.find(':') + 1:].split('|')}
            if not flags or not flags <= {'PREVIOUS', 'RANGE'}:
                _fail(source, number, 'LOCK: expected PREVIOUS and/or RANGE, got %r' % line)
            variable['lock_previous'], variable['lock_range'] = 'PREVIOUS' in flags, 'RANGE' in flags
        else:
            _fail(source, number, 'keyword %r is not supported in %s' % (first, tag))


def _boolean(line, source, number):
    value = _value(line, ':', source, number)
    if value not in ('TRUE', 'FALSE'):
        _fail(source, number, 'expected TRUE or FALSE, got %r' % value)
    return value == 'TRUE'


def _range(line, source, number):
    text = ''.join(c for c in _value(line, ':=', source, number) if c not in '() ')
    bounds = text.split('..')
    if len(bounds) != 2:
        _fail(source, number, 'RANGE: expected "(low .. high)", got %r' % line)
    try:
        return [to_scalar(b) for b in bounds]
    except ValueError:
        _fail(source, number, 'RANGE: expected numbers, got %r' % line)


def _term(line, source, number):
    """[name, Class, parameters] of "TERM name := Class p1 p2 ..." (fuzzylite's tokenizer)."""
    spaced = ''
    for c in line:
        spaced += ' %s ' % c if c in '(),' else (' :' if c == ':' else ('= ' if c == '=' else c))
    state, name, kind, parameters = 'TERM', None, None, []
    for token in spaced.split():
        if state == 'TERM' and token == 'TERM':
            state = 'name'
        elif state == 'name':
            name, state = token, 'assign'
        elif state == 'assign' and token == ':=':
            state = 'class'
        elif state == 'class':
            if is_numeric(token):
                kind, parameters = 'Constant', [token]
            else:
                kind = 'Discrete' if token == '(' else token
            state = 'parameters'
        elif state == 'parameters':
            if kind != 'Function' and token in '(),':
                continue
            parameters.append(token.strip())
    if state != 'parameters':
        _fail(source, number, 'expected "TERM name := Class parameters", got %r' % line)
    return [valid_name(name), kind, ('' if kind == 'Function' else ' ').join(parameters)]
