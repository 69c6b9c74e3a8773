"""The FIS writer: ``to_fis(definition)``, an engine FIS expresses as MATLAB's FIS text, as fuzzylite 6.0's
FIS exporter writes it (pure, no rospy).

One set of methods for every block and output, rules of input propositions joined by one connective,
each input at most once; ``fis_losses`` lists what the text does not carry (an integral defuzzifier's
resolution, the law's defaults). The codes and names are the reader's (``fis_reader``).
"""
from tutorial_controller.fuzzy.formats.fis_reader import CLASSES, DEFUZZIFIERS, ORDER, SNORMS, TNORMS
from tutorial_controller.fuzzy.rules import Proposition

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
    engine = definition.engine
    if len(engine.blocks) > 1:
        raise ValueError('FIS has one rule block, %s has %d' % (engine.name, len(engine.blocks)))
    block = engine.blocks[0] if engine.blocks else None
    if block is not None and block.activation.name != 'General':
        raise ValueError('FIS has no activation method: %s has %s' % (engine.name, block.activation.text))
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
