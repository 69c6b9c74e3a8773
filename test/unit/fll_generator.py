"""Random valid fuzzylite engines (hypothesis strategies) for the differential test.

``engine()``: FLL text with every term class (with and without a height), hedge, norm in every role,
activation method and its parameters, defuzzifier and resolution, weights, or, parentheses, several
blocks and outputs, propositions on outputs, lock-range, lock-previous, disabled variables and blocks,
Linear and Function terms, fuzzylite 5's names (accumulation, lock-valid, a T-norm as activation); a
quarter of the engines have the fast path's shape (Triangle/Trapezoid partitions, complete rule tables,
Minimum or AlgebraicProduct, Centroid).

``foreign_engine()``: the same engines as far as FIS or FCL express them, written in that format
(``fis_writer``, ``fcl_writer``) with the keywords varied (an FCL norm by its code or its class name,
lock-previous as LOCK : PREVIOUS or DEFAULT ... | NC): every FIS method, membership function and hedge
code, every FCL METHOD, ACCU, AND, OR and ACT keyword.
"""
import itertools
import re

from hypothesis import strategies as st

from tutorial_controller.fuzzy import read_fll
from tutorial_controller.fuzzy.formats.fcl_writer import to_fcl
from tutorial_controller.fuzzy.formats.fis_writer import to_fis
from tutorial_controller.fuzzy.hedges import HEDGES
from tutorial_controller.fuzzy.norms import SNORMS, TNORMS

TNORM_NAMES, SNORM_NAMES = sorted(TNORMS), sorted(SNORMS)
HEDGE_NAMES = sorted(h for h in HEDGES if h != 'any')
FIS_HEDGES = ([], ['seldom'], ['somewhat'], ['very'], ['extremely'], ['very', 'very'])   # FIS's codes
ACTIVATIONS = ('General', 'Highest', 'First', 'Lowest', 'Last', 'Proportional', 'Threshold', 'none', 'General')
INTEGRAL = ('Centroid', 'Bisector', 'MeanOfMaximum', 'SmallestOfMaximum', 'LargestOfMaximum')
STATIC = ('Binary', 'Triangle', 'Trapezoid', 'Rectangle', 'Ramp', 'Gaussian', 'GaussianProduct', 'Bell', 'Sigmoid',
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
    elif kind in ('Binary', 'Rectangle', 'Ramp', 'SShape', 'ZShape', 'Concave'):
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
def formula(draw, names, depth=2, commas=True):
    """A Function formula over ``names`` in fuzzylite's grammar (``commas``: two-argument calls too)."""
    if depth == 0 or draw(st.integers(0, 2)) == 0:
        return draw(st.sampled_from(sorted(names) + ['0.5', '2', '0', '1.25']))
    kind = draw(st.integers(0, 3 if commas else 2))
    if kind == 0:
        op = draw(st.sampled_from(['+', '-', '*', '/', '^', '%']))
        return '(%s %s %s)' % (draw(formula(names, depth - 1, commas)), op, draw(formula(names, depth - 1, commas)))
    if kind == 1:
        function = draw(st.sampled_from(['sin', 'cos', 'fabs', 'sqrt', 'log', 'exp', 'tanh', 'floor', 'round']))
        return '%s(%s)' % (function, draw(formula(names, depth - 1, commas)))
    if kind == 3:
        function = draw(st.sampled_from(['max', 'min', 'pow', 'atan2', 'fmod', 'lt', 'ge', 'eq']))
        return '%s(%s, %s)' % (function, draw(formula(names, depth - 1)), draw(formula(names, depth - 1)))
    return '~%s' % draw(formula(names, depth - 1, commas))


@st.composite
def variable(draw, name, output, earlier, classic, dialect='fll', methods=None):
    """(FLL lines, term names) of one variable; ``methods``: an output's (aggregation, defuzzifier) when
    the dialect gives every output the same (FIS)."""
    foreign = dialect != 'fll'
    low = draw(st.sampled_from([-10.0, -1.0, 0.0, 2.5]))
    high = low + draw(st.sampled_from([1.0, 4.0, 14.0]))
    lock_range = 'false' if (classic and output) or (foreign and not output) else \
        draw(st.sampled_from(['false', 'true']))
    lines = ['%s: %s' % ('OutputVariable' if output else 'InputVariable', name),
             '  enabled: %s' % ('true' if classic or draw(st.integers(0, 9)) else 'false'),
             '  range: %s %s' % (number(low), number(high)),
             '  lock-range: %s' % lock_range]
    weighted = False
    if output:
        if methods is not None:
            aggregation, defuzzifier = methods
            weighted = not defuzzifier.split()[0] in INTEGRAL
        else:
            if classic:
                defuzzifier = 'Centroid %d' % draw(st.sampled_from([10, 100, 200]))
            elif draw(st.integers(0, 2)):
                resolution = 100 if foreign else draw(st.sampled_from([10, 37, 100]))
                defuzzifier = '%s %d' % (draw(st.sampled_from(INTEGRAL)), resolution)
            else:
                weighted = True
                types = ['Tsukamoto', 'Automatic'] + ([] if foreign else ['TakagiSugeno'])
                defuzzifier = '%s %s' % (draw(st.sampled_from(['WeightedAverage', 'WeightedSum'])),
                                         draw(st.sampled_from(types)))
            aggregation = 'Maximum' if classic else draw(st.sampled_from(SNORM_NAMES + (['none'] if weighted else [])))
        old_names = dialect == 'fll' and not classic and not draw(st.integers(0, 5))   # fuzzylite 5's keys
        lines += ['  %s: %s' % ('accumulation' if old_names else 'aggregation', aggregation),
                  '  defuzzifier: %s' % defuzzifier,
                  '  default: %s' % draw(st.sampled_from(['nan', '0.0', number(low + 0.25 * (high - low))])),
                  '  %s: %s' % ('lock-valid' if old_names else 'lock-previous',
                                'false' if classic else draw(st.sampled_from(['false', 'true'])))]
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
                text = draw(formula(earlier | {'x'}, commas=dialect != 'fis'))
            else:
                text = draw(static_term(kind, low, high))
        else:
            kind = draw(st.sampled_from(STATIC + (() if output else ('Linear', 'Function'))))
            if kind == 'Linear':
                text = ' '.join(number(c) for c in draw(st.lists(st.sampled_from([-0.25, 0.1, 0.5]), min_size=1,
                                                                max_size=3)))
            elif kind == 'Function':
                text = draw(formula(earlier | {'x'}, depth=1, commas=dialect != 'fis'))
            else:
                text = draw(static_term(kind, low, high))
        terms.append(term)
        lines.append('  term: %s %s %s' % (term, kind, text))
    return lines, terms


@st.composite
def proposition(draw, name, terms, allow_any=True, fis=False):
    if fis:   # the hedges FIS codes: not first, then one of FIS_HEDGES (or any)
        hedges = (['not'] if draw(st.booleans()) else []) + draw(st.sampled_from(FIS_HEDGES))
    else:
        hedges = draw(st.lists(st.sampled_from(HEDGE_NAMES), max_size=2))
    if allow_any and not draw(st.integers(0, 12)):
        if fis:   # FIS codes any with not alone
            hedges = ['not'] if hedges[:1] == ['not'] else []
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
def fis_antecedent(draw, inputs):
    """Propositions on distinct inputs, in input order, joined by one connective (what a FIS row says)."""
    chosen = [variable for variable in inputs if draw(st.booleans())] or [draw(st.sampled_from(inputs))]
    parts = [draw(proposition(name, terms, fis=True)) for name, terms in chosen]
    return (' %s ' % draw(st.sampled_from(['and', 'or']))).join(parts)


@st.composite
def activation(draw):
    """An FLL activation value: a method and its parameters as fuzzylite reads them."""
    name = draw(st.sampled_from(ACTIVATIONS))
    if name in ('First', 'Last') and draw(st.booleans()):
        return '%s %d %s' % (name, draw(st.integers(0, 3)), draw(st.sampled_from(['0.0', '0.25', '0.6'])))
    if name in ('Highest', 'Lowest'):
        return '%s %s' % (name, draw(st.sampled_from(['0', '1', '2', '3', '2.5'])))
    if name == 'Threshold' and draw(st.booleans()):
        return 'Threshold %s %s' % (draw(st.sampled_from(['<', '<=', '==', '!=', '>=', '>'])),
                                    draw(st.sampled_from(['0.0', '0.3', '0.5', '1.0'])))
    return name


@st.composite
def engine(draw, dialect='fll'):
    """(FLL text, whether it has the fast path's shape); ``dialect`` 'fis' or 'fcl': an engine that format
    expresses (see foreign_engine)."""
    fis = dialect == 'fis'
    classic = dialect == 'fll' and draw(st.integers(0, 3)) == 0
    input_count = draw(st.integers(1, 3))
    output_count = 1 if classic else draw(st.integers(1, 3))
    lines = ['Engine: generated']
    inputs, outputs, earlier = [], [], set()
    methods = None
    if fis:   # FIS: one aggregation and one defuzzifier for every output
        if draw(st.integers(0, 2)):
            methods = (draw(st.sampled_from(SNORM_NAMES)), '%s 100' % draw(st.sampled_from(INTEGRAL)))
        else:
            methods = (draw(st.sampled_from(SNORM_NAMES)), '%s Automatic' % draw(st.sampled_from(['WeightedAverage',
                                                                                                 'WeightedSum'])))
    for index in range(input_count):
        name = draw(st.sampled_from(['i%d' % index, '%di' % index]))
        block, terms = draw(variable(name, False, set(earlier), classic, dialect))
        lines += block
        inputs.append((name, terms))
        earlier.add(name)
    outputs_weighted = {}
    for index in range(output_count):
        name = 'o%d' % index
        block, terms = draw(variable(name, True, set(earlier), classic, dialect, methods))
        outputs_weighted[name] = any(line.startswith('  defuzzifier: Weighted') for line in block)
        lines += block
        outputs.append((name, terms))
        earlier.add(name)
    for number_ in range(1 if classic or fis else draw(st.integers(1, 2))):
        implication = 'Minimum' if classic else draw(st.sampled_from(TNORM_NAMES))
        if classic or dialect != 'fll':
            method = 'General'
        else:
            method = draw(activation())
        rules = []
        if classic:
            for row in itertools.product(*[terms for _, terms in inputs]):
                conditions = ' and '.join('%s is %s' % (name, term) for (name, _), term in zip(inputs, row))
                rules.append('  rule: if %s then %s is %s' % (conditions, outputs[0][0],
                                                              draw(st.sampled_from(outputs[0][1]))))
        for _ in range(0 if classic else draw(st.integers(1, 6))):
            concluded = draw(st.lists(st.sampled_from(outputs), min_size=1, max_size=2, unique_by=lambda o: o[0]))
            conclusions = ' and '.join(draw(proposition(name, terms, allow_any=False, fis=fis))
                                       for name, terms in concluded)
            weight = draw(st.sampled_from(['', '', '', ' with 0.5', ' with 1.5', ' with 0.0']))
            condition = draw(fis_antecedent(inputs)) if fis else draw(antecedent(inputs, outputs))
            rules.append('  rule: if %s then %s%s' % (condition, conclusions, weight))
        antecedents = ' '.join(rule.split(' then ')[0] for rule in rules)
        conjunction = draw(st.sampled_from(['Minimum', 'AlgebraicProduct'])) if classic else \
            draw(st.sampled_from(TNORM_NAMES + (['none'] if ' and ' not in antecedents else [])))
        disjunction = draw(st.sampled_from(SNORM_NAMES + (['none'] if ' or ' not in antecedents else [])))
        if not classic and all(outputs_weighted.get(o) for o in re.findall(r'\b(o\d) is', ' '.join(rules))):
            implication = draw(st.sampled_from([implication, 'none']))   # no integral output: none is valid
        lines += ['RuleBlock: b%d' % number_,
                  '  enabled: %s' % ('true' if classic or fis or draw(st.integers(0, 9)) else 'false'),
                  '  conjunction: %s' % conjunction, '  disjunction: %s' % disjunction]
        if method == 'General' and dialect == 'fll' and implication != 'none' and not classic \
                and not draw(st.integers(0, 7)):
            lines.append('  activation: %s' % implication)   # fuzzylite 5: the implication under this name
        else:
            lines += ['  implication: %s' % implication, '  activation: %s' % method]
        lines += rules
    return '\n'.join(lines) + '\n', classic


_FCL_CODES = re.compile(r'^(  (?:AND|OR|ACT|ACCU|METHOD) : )([A-Z]+);$', re.M)
_FCL_NAMES = {'MIN': 'Minimum', 'PROD': 'AlgebraicProduct', 'BDIF': 'BoundedDifference', 'DPROD': 'DrasticProduct',
              'EPROD': 'EinsteinProduct', 'HPROD': 'HamacherProduct', 'NMIN': 'NilpotentMinimum', 'MAX': 'Maximum',
              'ASUM': 'AlgebraicSum', 'BSUM': 'BoundedSum', 'NSUM': 'NormalizedSum', 'DSUM': 'DrasticSum',
              'ESUM': 'EinsteinSum', 'HSUM': 'HamacherSum', 'NMAX': 'NilpotentMaximum'}


@st.composite
def foreign_engine(draw, dialect):
    """(``dialect``: 'fis' or 'fcl', its text): an engine drawn for that format, written by its writer;
    FCL's keywords varied as its readers take them."""
    text, _ = draw(engine(dialect))
    definition = read_fll(text)
    if dialect == 'fis':
        return 'fis', to_fis(definition)
    written = to_fcl(definition)

    def by_name(match):   # a norm or a defuzzifier by its class name, which fuzzylite's importer takes too
        code = match.group(2)
        named = code in _FCL_NAMES and draw(st.integers(0, 3)) == 0
        return '%s%s;' % (match.group(1), _FCL_NAMES[code] if named else code)
    written = _FCL_CODES.sub(by_name, written)

    def no_change(match):   # lock-previous as DEFAULT's NC
        if draw(st.booleans()):
            return match.group(0)
        rest = match.group(3)
        return '  DEFAULT := %s | NC;%s' % (match.group(1), ('\n  LOCK : RANGE;' if rest else ''))
    return 'fcl', re.sub(r'  DEFAULT := (\S+);\n  LOCK : PREVIOUS( \| (RANGE))?;', no_change, written)
