"""The fast path: an optimiser of the engine model for the controllers the YAML format describes.

``compile_definition(definition)`` gives a ``CompiledController`` when the engine fits (below), else an
``engine.GeneralController``. A compiled controller returns, bit for bit, what the general engine returns
at every point: the same term objects give the memberships, the same tolerant firing test
(degree >= 1e-6) and the same ``defuzzifiers.ClipCentroid`` give the output; it only skips the rule tree
and the generic loops: the rules are a table from (term of input 1, term of input 2, ...) to output
terms, and only the terms an input activates are combined. A NaN input goes to the general engine.

The memberships are the terms' expressions inlined (``terms.memberships_function``), as the general
engine inlines them. It fits an engine of one enabled rule block (conjunction Minimum or AlgebraicProduct, implication
Minimum) whose rules are all "if in1 is A and in2 is B ... then out is C" in input order, weight 1, no
hedges; enabled inputs with Triangle and Trapezoid terms; one enabled output that ``ClipCentroid`` takes
(Centroid, Maximum, Triangles and Trapezoids of height 1) without lock-previous or lock-range.

Compiled controllers are immutable and cached by the definition's digest; ``evaluate`` keeps no state,
so one is safe to share between threads.
"""
import itertools
import threading

from tutorial_controller.fuzzy.defuzzifiers import ClipCentroid
from tutorial_controller.fuzzy.engine import GeneralController, clip_outputs
from tutorial_controller.fuzzy.numeric import MACHEPS, bound
from tutorial_controller.fuzzy.rules import Proposition
from tutorial_controller.fuzzy.terms import Trapezoid, Triangle, memberships_function

_CACHE = {}
_CACHE_LOCK = threading.Lock()


def compile_definition(definition):
    """The CompiledController for ``definition`` (built once per digest) when its engine fits, else a
    new ``GeneralController`` (stateful: never shared)."""
    if rule_table(definition.engine) is None:
        return GeneralController(definition)
    with _CACHE_LOCK:
        compiled = _CACHE.get(definition.digest)
        if compiled is None:
            compiled = _CACHE[definition.digest] = CompiledController(definition)
        return compiled


def rule_table(engine):
    """{(term index per input): [output term index, ...]} when the fast path fits ``engine``, else None."""
    if len(engine.outputs) != 1 or len(engine.blocks) != 1 or not engine.inputs:
        return None
    block, output = engine.blocks[0], engine.outputs[0]
    if not block.enabled or block.implication != 'Minimum':
        return None
    if len(engine.inputs) > 1 and block.conjunction not in ('Minimum', 'AlgebraicProduct'):
        return None
    if not output.enabled or output.lock_previous or output.lock_range or 0 not in clip_outputs(engine):
        return None
    if not all(v.enabled and v.terms and all(type(t) in (Triangle, Trapezoid) for t in v.terms.values())
               for v in engine.inputs):
        return None
    table = {}
    for rule in block.rules:
        if rule.weight != 1.0 or len(rule.conclusions) != 1 or rule.conclusions[0].hedges:
            return None
        propositions = _and_chain(rule.antecedent)
        if propositions is None or len(propositions) != len(engine.inputs):
            return None
        row = []
        for index, proposition in enumerate(propositions):
            if proposition.output or proposition.index != index or proposition.hedges or proposition.term is None:
                return None
            row.append(engine.inputs[index].term_names.index(proposition.term))
        table.setdefault(tuple(row), []).append(output.term_names.index(rule.conclusions[0].term))
    return table


def _and_chain(node):
    propositions = []
    while not isinstance(node, Proposition):
        if node[0] != 'and' or not isinstance(node[2], Proposition):
            return None
        propositions.append(node[2])
        node = node[1]
    propositions.append(node)
    return propositions[::-1]


class CompiledController(object):
    """``evaluate(*inputs) -> output`` for one definition; immutable after construction."""

    stateful = False

    def __init__(self, definition):
        engine = definition.engine
        self.definition = definition
        self.input_count = len(engine.inputs)
        self._general = GeneralController(definition)
        self._inputs = [(v.low, v.high, v.lock_range, memberships_function(list(v.terms.values())))
                        for v in engine.inputs]
        self._table = {row: tuple(terms) for row, terms in rule_table(engine).items()}
        self._product = engine.blocks[0].conjunction == 'AlgebraicProduct'
        output = engine.outputs[0]
        self._default = output.default
        self._output_terms = len(output.terms)
        self._centroid = ClipCentroid(output)
        if self.input_count == 2 and not self._product:
            self.evaluate = self._evaluate_two_min

    def fresh(self):
        return self

    def reset(self):
        pass

    def memberships(self, index, value):
        """Memberships of input ``index``'s terms at ``value`` (bounded with lock-range)."""
        low, high, lock, memberships = self._inputs[index]
        if lock:
            value = bound(value, low, high)
        return memberships(value)

    def _active(self, index, value):
        """(term, membership) of the terms that can fire a rule: > 0 for Minimum, != 0 for the product."""
        if self._product:
            return [(t, mu) for t, mu in enumerate(self.memberships(index, value)) if mu != 0.0]
        return [(t, mu) for t, mu in enumerate(self.memberships(index, value)) if mu > 0.0]

    def levels(self, *inputs):
        """Activation level of each output term (0 when none fired), or None when no rule fired."""
        active = [self._active(index, value) for index, value in enumerate(inputs)]
        levels = [0.0] * self._output_terms
        fired = False
        table = self._table
        for combination in itertools.product(*active):
            consequents = table.get(tuple(term for term, _ in combination))
            if consequents is None:
                continue
            if self._product:
                degree = combination[0][1]
                for _, mu in combination[1:]:
                    degree = degree * mu
            else:
                degree = min([mu for _, mu in combination])
            if degree >= MACHEPS:
                fired = True
                for consequent in consequents:
                    if degree > levels[consequent]:
                        levels[consequent] = degree
        return levels if fired else None

    def firing_strengths(self, *inputs):
        """Activation level of each output term, 0 for those no rule fired."""
        return self.levels(*inputs) or [0.0] * self._output_terms

    def evaluate(self, *inputs):
        """The crisp output for one value per input (a specialised path for two min-AND inputs)."""
        if len(inputs) != self.input_count:
            raise TypeError('%s takes %d inputs, got %d' % (self.definition.name, self.input_count, len(inputs)))
        if any(value != value for value in inputs):
            return self._general.fresh().evaluate(*inputs)
        levels = self.levels(*inputs)
        return self._default if levels is None else self._centroid.defuzzify(levels)

    def _evaluate_two_min(self, first, second):
        if first != first or second != second:
            return self._general.fresh().evaluate(first, second)
        low, high, lock, memberships = self._inputs[0]
        if lock:
            first = bound(first, low, high)
        active_first = [(t, mu) for t, mu in enumerate(memberships(first)) if mu > 0.0]
        low, high, lock, memberships = self._inputs[1]
        if lock:
            second = bound(second, low, high)
        active_second = [(t, mu) for t, mu in enumerate(memberships(second)) if mu > 0.0]
        levels = [0.0] * self._output_terms
        fired = False
        table = self._table
        for i, mu_i in active_first:
            for j, mu_j in active_second:
                consequents = table.get((i, j))
                if consequents is not None:
                    degree = mu_i if mu_i < mu_j else mu_j
                    if degree >= MACHEPS:
                        fired = True
                        for consequent in consequents:
                            if degree > levels[consequent]:
                                levels[consequent] = degree
        return self._centroid.defuzzify(levels) if fired else self._default
