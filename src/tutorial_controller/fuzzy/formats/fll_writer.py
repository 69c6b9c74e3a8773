"""The FLL writer: ``to_fll(definition)``, the engine as fuzzylite's FLL text with the law's defaults in
its description (pure). The canonical text of a definition: ``definition.digest`` hashes it.
"""


def _number(value):
    return repr(float(value))


def law_description(law):
    """The engine description carrying the law's defaults ('' without any)."""
    if 'gain' not in law and 'limits' not in law:
        return ''
    text = 'law: gain %s' % _number(law.get('gain', 1.0))
    if 'limits' in law:
        text += ' limits %s %s' % tuple(_number(v) for v in law['limits'])
    return text


def _flag(value):
    return 'true' if value else 'false'


def to_fll(definition):
    """The FLL text of ``definition``'s engine, the law in its description."""
    engine = definition.engine
    description = engine.description
    law = law_description(definition.law)
    if law and law not in description:
        description = ' '.join(part for part in (description, law) if part)
    lines = ['Engine: %s' % engine.name] + (['description: %s' % description] if description else [])
    for variable in engine.order:
        lines.append('%s: %s' % ('OutputVariable' if variable.is_output else 'InputVariable', variable.name))
        if variable.description:
            lines.append('  description: %s' % variable.description)
        lines += ['  enabled: %s' % _flag(variable.enabled),
                  '  range: %s %s' % (_number(variable.low), _number(variable.high)),
                  '  lock-range: %s' % _flag(variable.lock_range)]
        if variable.is_output:
            kind, parameter = variable.defuzzifier
            lines += ['  aggregation: %s' % (variable.aggregation or 'none'),
                      '  defuzzifier: %s %s' % (kind, parameter),
                      '  default: %s' % _number(variable.default),
                      '  lock-previous: %s' % _flag(variable.lock_previous)]
        lines += ['  term: %s %s %s' % (name, term.kind, term.fll_parameters())
                  for name, term in variable.terms.items()]
    for block in engine.blocks:
        lines.append('RuleBlock: %s' % block.name)
        if block.description:
            lines.append('  description: %s' % block.description)
        lines += ['  enabled: %s' % _flag(block.enabled)]
        lines += ['  %s: %s' % (key, getattr(block, key) or 'none') for key in ('conjunction', 'disjunction',
                                                                                 'implication')]
        lines += ['  activation: %s' % block.activation.text]
        lines += ['  rule: %s' % rule.text for rule in block.rules]
    return '\n'.join(lines) + '\n'
