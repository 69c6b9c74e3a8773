"""Random valid fuzzylite engines as FLL text (hypothesis strategies) for the differential test: every
term class, hedge, norm in every role, defuzzifier and resolution, weights, or, parentheses, several
blocks and outputs, propositions on outputs, lock-range, lock-previous, disabled variables and blocks,
Linear and Function terms; a quarter of the engines have the fast path's shape (Triangle/Trapezoid
partitions, complete rule tables, Minimum or AlgebraicProduct, Centroid)."""
from hypothesis import strategies as st

from tutorial_controller.fuzzy.hedges import HEDGES
from tutorial_controller.fuzzy.norms import SNORMS, TNORMS

TNORM_NAMES, SNORM_NAMES = sorted(TNORMS), sorted(SNORMS)
HEDGE_NAMES = sorted(h for h in HEDGES if h != 'any')
INTEGRAL = ('Centroid', 'Bisector', 'MeanOfMaximum', 'SmallestOfMaximum', 'LargestOfMaximum')
STATIC = ('Triangle', 'Trapezoid', 'Rectangle', 'Ramp', 'Gaussian', 'GaussianProduct', 'Bell', 'Sigmoid',
          'SigmoidDifference', 'SigmoidProduct', 'SShape', 'ZShape', 'PiShape', 'Cosine', 'Concave', 'Spike',
          'Discrete')
MONOTONIC = ('Ramp', 'Sigmoid', 'SShape', 'ZShape', 'Concave')


def number(value):
    return repr(float(value))


@st.composite
def points_in(draw, low, high, count, ordered=True):
    """``count`` quarter-step values of [low, high] (a little beyond, at times)."""
    span = high - low
    steps = draw(st.lists(st.integers(-1, 9), min_size=count, max_size=count))
    values = [low + span * s / 8.0 for s in steps]
    return sorted(values) if ordered else values


@st.composite
def static_term(draw, kind, low, high):
    span = high - low
    height = draw(st.sampled_from([None, None, None, 0.5, 1.5, -0.5]))
    if kind in ('Triangle', 'Trapezoid', 'PiShape'):
        params = draw(points_in(low, high, {'Triangle': 3, 'Trapezoid': 4, 'PiShape': 4}[kind]))
    elif kind in ('Rectangle', 'Ramp', 'SShape', 'ZShape', 'Concave'):
        params = draw(points_in(low, high, 2, ordered=kind == 'Rectangle'))
    elif kind in ('Gaussian', 'Spike', 'Cosine'):
        params = draw(points_in(low, high, 1)) + [span * draw(st.sampled_from([0.0, 0.05, 0.2, 0.5, 1.0]))]
    elif kind == 'GaussianProduct':
        a, b = draw(points_in(low, high, 2))
        params = [a, span * draw(st.sampled_from([0.1, 0.3])), b, span * draw(st.sampled_from([0.0, 0.2]))]
    elif kind == 'Bell':
        params = draw(points_in(low, high, 1)) + [span * draw(st.sampled_from([0.1, 0.25])),
                                                  draw(st.sampled_from([0.5, 2.0, 3.0, -1.0]))]
    elif kind == 'Sigmoid':
        params = draw(points_in(low, high, 1)) + [draw(st.sampled_from([-20.0, -2.0, 0.5, 4.0, 40.0])) / span]
    elif kind in ('SigmoidDifference', 'SigmoidProduct'):
        a, b = draw(points_in(low, high, 2))
        params = [a, draw(st.sampled_from([2.0, 10.0])) / span, draw(st.sampled_from([-10.0, -2.0, 3.0])) / span, b]
    else:   # Discrete
        xs = draw(points_in(low, high, draw(st.integers(2, 4))))
        ys = draw(st.lists(st.sampled_from([0.0, 0.25, 0.5, 1.0]), min_size=len(xs), max_size=len(xs)))
        params = [v for pair in zip(xs, ys) for v in pair]
    if height is not None:
        params = params + [height]
    return ' '.join(number(p) for p in params)


@st.composite
def formula(draw, names, depth=2):
    """A Function formula over ``names`` in fuzzylite's grammar."""
    if depth == 0 or draw(st.integers(0, 2)) == 0:
        return draw(st.sampled_from(sorted(names) + ['0.5', '2', '0', '1.25']))
    kind = draw(st.integers(0, 3))
    if kind == 0:
        op = draw(st.sampled_from(['+', '-', '*', '/', '^', '%']))
        return '(%s %s %s)' % (draw(formula(names, depth - 1)), op, draw(formula(names, depth - 1)))
    if kind == 1:
        function = draw(st.sampled_from(['sin', 'cos', 'fabs', 'sqrt', 'log', 'exp', 'tanh', 'floor', 'round']))
        return '%s(%s)' % (function, draw(formula(names, depth - 1)))
    if kind == 2:
        function = draw(st.sampled_from(['max', 'min', 'pow', 'atan2', 'fmod', 'lt', 'ge', 'eq']))
        return '%s(%s, %s)' % (function, draw(formula(names, depth - 1)), draw(formula(names, depth - 1)))
    return '~%s' % draw(formula(names, depth - 1))


@st.composite
def variable(draw, name, output, earlier, classic):
    low = draw(st.sampled_from([-10.0, -1.0, 0.0, 2.5]))
    high = low + draw(st.sampled_from([1.0, 4.0, 14.0]))
    lines = ['%s: %s' % ('OutputVariable' if output else 'InputVariable', name),
             '  enabled: %s' % ('true' if classic or draw(st.integers(0, 9)) else 'false'),
             '  range: %s %s' % (number(low), number(high)),
             '  lock-range: %s' % ('false' if classic and output else draw(st.sampled_from(['false', 'true'])))]
    weighted = False
    if output:
        if classic:
            defuzzifier = 'Centroid %d' % draw(st.sampled_from([10, 100, 200]))
        elif draw(st.integers(0, 2)):
            defuzzifier = '%s %d' % (draw(st.sampled_from(INTEGRAL)), draw(st.sampled_from([10, 37, 100])))
        else:
            weighted = True
            defuzzifier = '%s %s' % (draw(st.sampled_from(['WeightedAverage', 'WeightedSum'])),
                                     draw(st.sampled_from(['TakagiSugeno', 'Tsukamoto', 'Automatic'])))
        aggregation = 'Maximum' if classic else draw(st.sampled_from(SNORM_NAMES + (['none'] if weighted else [])))
        lines += ['  aggregation: %s' % aggregation, '  defuzzifier: %s' % defuzzifier,
                  '  default: %s' % draw(st.sampled_from(['nan', '0.0', number(low + 0.25 * (high - low))])),
                  '  lock-previous: %s' % ('false' if classic else draw(st.sampled_from(['false', 'true'])))]
    count = draw(st.integers(2, 4)) if classic else draw(st.integers(1, 4))
    terms = []
    for index in range(count):
        term = 't%d' % index
        if classic:
            kind = draw(st.sampled_from(['Triangle', 'Trapezoid']))
            params = draw(points_in(low, high, 3 if kind == 'Triangle' else 4))
            text = ' '.join(number(p) for p in params)
        elif weighted:
            kind = draw(st.sampled_from(['Constant', 'Linear', 'Function'] + list(MONOTONIC) + ['Triangle']))
            if kind == 'Constant':
                text = number(draw(points_in(low, high, 1))[0])
            elif kind == 'Linear':
                text = ' '.join(number(c) for c in draw(st.lists(st.sampled_from([-1.0, 0.5, 2.0]), min_size=1,
                                                                max_size=4)))
            elif kind == 'Function':
                text = draw(formula(earlier | {'x'}))
            else:
                text = draw(static_term(kind, low, high))
        else:
            kind = draw(st.sampled_from(STATIC + (() if output else ('Linear', 'Function'))))
            if kind == 'Linear':
                text = ' '.join(number(c) for c in draw(st.lists(st.sampled_from([-0.25, 0.1, 0.5]), min_size=1,
                                                                max_size=3)))
            elif kind == 'Function':
                text = draw(formula(earlier | {'x'}, depth=1))
            else:
                text = draw(static_term(kind, low, high))
        terms.append(term)
        lines.append('  term: %s %s %s' % (term, kind, text))
    return lines, terms


@st.composite
def proposition(draw, name, terms, allow_any=True):
    hedges = draw(st.lists(st.sampled_from(HEDGE_NAMES), max_size=2))
    if allow_any and not draw(st.integers(0, 12)):
        return '%s is %s' % (name, ' '.join(hedges + ['any']))
    return '%s is %s' % (name, ' '.join(hedges + [draw(st.sampled_from(terms))]))


@st.composite
def antecedent(draw, inputs, outputs, depth=1):
    if depth == 0 or not draw(st.integers(0, 2)):
        pool = inputs + (outputs if draw(st.integers(0, 5)) == 0 else [])
        name, terms = draw(st.sampled_from(pool))
        return draw(proposition(name, terms))
    left, right = draw(antecedent(inputs, outputs, depth - 1)), draw(antecedent(inputs, outputs, depth - 1))
    text = '%s %s %s' % (left, draw(st.sampled_from(['and', 'or'])), right)
    return '(%s)' % text if draw(st.booleans()) else text


@st.composite
def engine(draw):
    """(FLL text, whether it has the fast path's shape)."""
    classic = draw(st.integers(0, 3)) == 0
    input_count = draw(st.integers(1, 3))
    output_count = 1 if classic else draw(st.integers(1, 3))
    lines = ['Engine: generated']
    inputs, outputs, earlier = [], [], set()
    for index in range(input_count):
        name = draw(st.sampled_from(['i%d' % index, '%di' % index]))
        block, terms = draw(variable(name, False, set(earlier), classic))
        lines += block
        inputs.append((name, terms))
        earlier.add(name)
    for index in range(output_count):
        name = 'o%d' % index
        block, terms = draw(variable(name, True, set(earlier), classic))
        lines += block
        outputs.append((name, terms))
        earlier.add(name)
    for number_ in range(1 if classic else draw(st.integers(1, 2))):
        lines += ['RuleBlock: b%d' % number_,
                  '  enabled: %s' % ('true' if classic or draw(st.integers(0, 9)) else 'false'),
                  '  conjunction: %s' % (draw(st.sampled_from(['Minimum', 'AlgebraicProduct'])) if classic
                                         else draw(st.sampled_from(TNORM_NAMES))),
                  '  disjunction: %s' % draw(st.sampled_from(SNORM_NAMES)),
                  '  implication: %s' % ('Minimum' if classic else draw(st.sampled_from(TNORM_NAMES))),
                  '  activation: General']
        if classic:
            import itertools
            for row in itertools.product(*[terms for _, terms in inputs]):
                conditions = ' and '.join('%s is %s' % (name, term) for (name, _), term in zip(inputs, row))
                lines.append('  rule: if %s then %s is %s' % (conditions, outputs[0][0],
                                                              draw(st.sampled_from(outputs[0][1]))))
            continue
        for _ in range(draw(st.integers(1, 6))):
            concluded = draw(st.lists(st.sampled_from(outputs), min_size=1, max_size=2, unique_by=lambda o: o[0]))
            conclusions = ' and '.join(draw(proposition(name, terms, allow_any=False)) for name, terms in concluded)
            weight = draw(st.sampled_from(['', '', '', ' with 0.5', ' with 1.5', ' with 0.0']))
            lines.append('  rule: if %s then %s%s' % (draw(antecedent(inputs, outputs)), conclusions, weight))
    return '\n'.join(lines) + '\n', classic
