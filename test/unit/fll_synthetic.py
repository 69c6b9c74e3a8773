"""A synthetic FLL engine that exercises what the Debian examples do not: every T-norm and S-norm in every
role, every defuzzifier, every hedge, weights, heights, lock-range, lock-previous, a finite default, Linear
and Function terms (test_fll_engine runs it against the fuzzylite program)."""
from tutorial_controller.fuzzy.model import INTEGRAL_DEFUZZIFIERS
from tutorial_controller.fuzzy.norms import SNORMS, TNORMS

T = sorted(TNORMS)
S = sorted(SNORMS)


def synthetic_fll():
    lines = ['Engine: synthetic',
             'InputVariable: a', '  enabled: true', '  range: 0.000 1.000', '  lock-range: true',
             '  term: low Triangle 0.000 0.000 0.600', '  term: mid Gaussian 0.500 0.200',
             '  term: high Ramp 0.400 1.000 0.800',
             'InputVariable: b', '  enabled: true', '  range: 0.000 1.000', '  lock-range: false',
             '  term: low ZShape 0.000 0.700', '  term: high SShape 0.300 1.000 0.900']
    blocks = []
    for i, snorm in enumerate(S):
        name = 'o%d' % i
        lines += ['OutputVariable: %s' % name, '  enabled: true', '  range: 0.000 1.000',
                  '  lock-range: %s' % ('true' if i % 2 else 'false'), '  aggregation: %s' % snorm,
                  '  defuzzifier: %s 200' % INTEGRAL_DEFUZZIFIERS[i % len(INTEGRAL_DEFUZZIFIERS)],
                  '  default: %s' % ('0.250' if i % 3 else 'nan'), '  lock-previous: %s' % ('true' if i % 4 == 1 else 'false'),
                  '  term: s Triangle 0.000 0.200 0.500', '  term: m Bell 0.500 0.200 2.000',
                  '  term: l Trapezoid 0.400 0.700 1.000 1.000 0.700', '  term: r Rectangle 0.100 0.350',
                  '  term: c Cosine 0.600 0.400', '  term: d Discrete 0.0 0.0 0.3 1.0 0.5 0.2 1.0 0.6']
        blocks += ['RuleBlock: block%d' % i, '  enabled: true', '  conjunction: %s' % T[i % len(T)],
                   '  disjunction: %s' % S[(i + 3) % len(S)], '  implication: %s' % T[(i + 2) % len(T)],
                   '  activation: General',
                   '  rule: if a is low and b is very high then %s is s' % name,
                   '  rule: if a is somewhat mid or b is seldom low then %s is m with 0.7' % name,
                   '  rule: if (a is extremely high or b is not low) and a is not very low then %s is l with 0.9' % name,
                   '  rule: if a is any and b is high then %s is r with 0.4' % name,
                   '  rule: if b is low or a is high then %s is c' % name,
                   '  rule: if a is mid and b is high then %s is d with 0.6' % name]
    lines += ['OutputVariable: ts', '  enabled: true', '  range: -1.000 2.000', '  lock-range: false',
              '  aggregation: none', '  defuzzifier: WeightedAverage TakagiSugeno', '  default: nan',
              '  lock-previous: true', '  term: c Constant 0.300', '  term: lin Linear 0.500 -0.250 0.100',
              '  term: f Function 0.5 * a ^ 2 - fmod(b, 0.3) + sin(a * b) / (1 + b) - 2 * ~b',
              'OutputVariable: sum', '  enabled: true', '  range: 0.000 1.000', '  lock-range: false',
              '  aggregation: Maximum', '  defuzzifier: WeightedSum Tsukamoto', '  default: 0.000',
              '  lock-previous: false', '  term: ramp Ramp 0.100 0.900', '  term: sig Sigmoid 0.500 -12.000',
              '  term: ss SShape 0.200 0.800', '  term: zs ZShape 0.200 0.800', '  term: cc Concave 0.400 0.500']
    blocks += ['RuleBlock: sugeno', '  enabled: true', '  conjunction: Minimum', '  disjunction: Maximum',
               '  implication: none', '  activation: General',
               '  rule: if a is low and b is low then ts is c',
               '  rule: if b is high and a is low then ts is lin with 0.5',
               '  rule: if a is high and b is low then ts is f',
               '  rule: if a is low then sum is ramp and sum is ss',
               '  rule: if a is mid then sum is sig with 0.5',
               '  rule: if b is high then sum is zs and sum is very cc']
    return '\n'.join(lines + blocks) + '\n'
