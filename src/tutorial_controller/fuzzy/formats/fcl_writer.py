"""The FCL writer: ``to_fcl(definition)``, an engine as IEC 61131-7 FCL text that fuzzylite 6.0's importer
(and ``fcl_reader``) reads back as the same engine (pure, no rospy).

Norms and defuzzifiers are written with FCL's codes where it has one (MIN, ASUM, COG, ...; the reader's
tables), else with fuzzylite's class name, which its importer takes too. FCL cannot express an input's
lock-range, an activation method other than General, or a weighted defuzzifier's TakagiSugeno type on
monotonic terms (FCL's COGS/COGSS are Automatic): those raise ValueError. ``fcl_losses`` lists what the
text does not carry (an integral defuzzifier's resolution: fuzzylite reads 100; the law's defaults).
"""
from tutorial_controller.fuzzy.formats.fcl_reader import DEFUZZIFIERS, SNORMS, TNORMS

_TO_TNORM = {v: k for k, v in TNORMS.items() if v}
_TO_SNORM = {v: k for k, v in SNORMS.items() if v}
_TO_DEFUZZIFIER = {v: k for k, v in DEFUZZIFIERS.items() if v}


def _number(value):
    return repr(float(value))


def _norm(name, table):
    return 'NONE' if name is None else table.get(name, name)


def to_fcl(definition):
    """The FCL text of ``definition``; ValueError naming what FCL cannot express."""
    engine = definition.engine
    lines = ['FUNCTION_BLOCK %s' % engine.name, '', 'VAR_INPUT']
    lines += ['  %s: REAL;' % v.name for v in engine.inputs]
    lines += ['END_VAR', '', 'VAR_OUTPUT']
    lines += ['  %s: REAL;' % v.name for v in engine.outputs]
    lines += ['END_VAR', '']
    for variable in engine.inputs:
        if variable.lock_range:
            raise ValueError('FCL has no lock-range for inputs (%s)' % variable.name)
        lines += ['FUZZIFY %s' % variable.name] + _common(variable) + ['END_FUZZIFY', '']
    for variable in engine.outputs:
        kind, parameter = variable.defuzzifier
        if parameter == 'TakagiSugeno' and any(t.monotonic for t in variable.terms.values()):
            raise ValueError('FCL has no TakagiSugeno type for the monotonic terms of output %s' % variable.name)
        lines += ['DEFUZZIFY %s' % variable.name] + _common(variable)
        lines += ['  METHOD : %s;' % _TO_DEFUZZIFIER[kind], '  ACCU : %s;' % _norm(variable.aggregation, _TO_SNORM),
                  '  DEFAULT := %s;' % _number(variable.default)]
        locks = [name for name, on in (('PREVIOUS', variable.lock_previous), ('RANGE', variable.lock_range)) if on]
        if locks:
            lines.append('  LOCK : %s;' % ' | '.join(locks))
        lines += ['END_DEFUZZIFY', '']
    for block in engine.blocks:
        if block.activation.name != 'General':
            raise ValueError('FCL has no activation method: rule block %r has %s' % (block.name, block.activation.text))
        lines += [('RULEBLOCK %s' % block.name).strip(), '  ENABLED : %s;' % ('TRUE' if block.enabled else 'FALSE'),
                  '  AND : %s;' % _norm(block.conjunction, _TO_TNORM),
                  '  OR : %s;' % _norm(block.disjunction, _TO_SNORM),
                  '  ACT : %s;' % _norm(block.implication, _TO_TNORM)]
        lines += ['  RULE %d : %s;' % (number, rule.text) for number, rule in enumerate(block.rules, 1)]
        lines += ['END_RULEBLOCK', '']
    lines.append('END_FUNCTION_BLOCK')
    return '\n'.join(lines) + '\n'


def _common(variable):
    lines = ['  ENABLED : %s;' % ('TRUE' if variable.enabled else 'FALSE'),
             '  RANGE := (%s .. %s);' % (_number(variable.low), _number(variable.high))]
    lines += ['  TERM %s := %s %s;' % (name, term.kind, term.fll_parameters()) for name, term in variable.terms.items()]
    return lines


def fcl_losses(definition):
    """What an FCL file of ``definition`` does not carry (its readers take fuzzylite's defaults instead)."""
    losses = ['output %s: resolution %d (FCL has none; fuzzylite reads 100)' % (o.name, o.defuzzifier[1])
              for o in definition.outputs if not isinstance(o.defuzzifier[1], str) and o.defuzzifier[1] != 100]
    if definition.law:
        losses.append('the law defaults %r (FCL has no description)' % (definition.law,))
    return losses
