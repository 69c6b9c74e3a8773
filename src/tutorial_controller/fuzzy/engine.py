"""The general evaluator: fuzzylite 6.0's ``Engine::process`` over the engine model (pure, no rospy).

``GeneralController(definition)`` evaluates ``definition.engine`` as fuzzylite does:

1. inputs take their values (bounded to the range with ``lock-range``; NaN is a value like any other);
2. every enabled rule block fires its rules in order (activation General): degree = weight * antecedent
   (conjunction for ``and``, disjunction for ``or``, hedges from the term outwards, a disabled variable's
   proposition 0; a proposition on an output reads that output's activation so far); a rule whose degree
   is > 0 by fuzzylite's tolerant comparison (so at least 1e-6) adds (term, degree, implication) to each
   enabled output it concludes, after the conclusion's hedges;
3. every enabled output is defuzzified in order (``defuzzifiers``); with nothing fired it takes its
   previous value (``lock-previous``) or its default; ``lock-range`` bounds it.

Python raises where C gives NaN or inf; an evaluation that raised runs again on numpy float64 (the terms'
``ieee()`` twins, ``numeric.IEEE``), so ``evaluate`` never raises and returns what fuzzylite returns.

A controller keeps the outputs' previous values, as fuzzylite's engine does: one per user (``fresh()``;
``reset()`` forgets them). ``evaluate(*inputs)`` returns the output (or the tuple of outputs).
"""
import math

import numpy as np

from tutorial_controller.fuzzy.defuzzifiers import ClipCentroid, clip_fits, integral, midpoints, weighted
from tutorial_controller.fuzzy.hedges import HEDGES
from tutorial_controller.fuzzy.model import INTEGRAL_DEFUZZIFIERS
from tutorial_controller.fuzzy.norms import ARRAY_NORMS, SNORMS, TNORMS
from tutorial_controller.fuzzy.numeric import ARITHMETIC_ERRORS, IEEE, MACHEPS, NAN, bound, fl_max
from tutorial_controller.fuzzy.rules import Proposition


def clip_outputs(engine):
    """Indices of the outputs ClipCentroid defuzzifies: Centroid, Maximum, Triangle/Trapezoid terms of
    height 1, concluded only by rules without hedges in blocks whose implication is Minimum."""
    fit = {i for i, output in enumerate(engine.outputs) if clip_fits(output)}
    for block in engine.blocks:
        for rule in block.rules:
            for proposition in rule.conclusions:
                if block.implication != 'Minimum' or proposition.hedges:
                    fit.discard(proposition.index)
    return fit


class _Plan(object):
    """One way of evaluating an engine: closures over its terms (the Python or the IEEE twins)."""

    def __init__(self, engine, ieee, clip):
        self.ieee = ieee
        term = (lambda t: t.ieee()) if ieee else (lambda t: t)
        self.input_terms = [[(term(t), t.static) for t in v.terms.values()] if v.enabled else None
                            for v in engine.inputs]
        self.term_index = [{name: i for i, name in enumerate(v.terms)} for v in engine.inputs + engine.outputs]
        self.output_terms = [{name: term(t) for name, t in v.terms.items()} for v in engine.outputs]
        self.blocks = []
        for block in engine.blocks:
            if not block.enabled:
                continue
            conjunction, disjunction = TNORMS.get(block.conjunction), SNORMS.get(block.disjunction)
            rules = []
            for rule in block.rules:
                antecedent = self._antecedent(rule.antecedent, engine, conjunction, disjunction)
                conclusions = [(p.index, self.output_terms[p.index][p.term], tuple(HEDGES[h] for h in reversed(p.hedges)))
                               for p in rule.conclusions if engine.outputs[p.index].enabled]
                rules.append((rule.weight, antecedent, conclusions))
            self.blocks.append((block.implication, rules))
        self.samples = [self._sampling(index, output, clip) for index, output in enumerate(engine.outputs)]

    def _antecedent(self, node, engine, conjunction, disjunction):
        """closure(mu, fired) -> degree, with mu[i][t] the membership of input i's term t."""
        if not isinstance(node, Proposition):
            norm = conjunction if node[0] == 'and' else disjunction
            left, right = (self._antecedent(n, engine, conjunction, disjunction) for n in node[1:])
            return lambda mu, fired: norm(left(mu, fired), right(mu, fired))
        hedges = tuple(HEDGES[h] for h in reversed(node.hedges))
        variable = (engine.outputs if node.output else engine.inputs)[node.index]
        if not variable.enabled:
            return lambda mu, fired: 0.0
        if node.term is None:   # "is [hedges] any": the hedges applied to any's 1
            degree = 1.0
            for hedge in hedges[1:]:
                degree = hedge(degree)
            return lambda mu, fired: degree
        if node.output:
            index, term = node.index, self.output_terms[node.index][node.term]
            aggregation = SNORMS.get(variable.aggregation)

            def base(mu, fired):
                result = 0.0
                for activated, degree, _ in fired[index]:
                    if activated is term:
                        result = aggregation(result, degree) if aggregation else result + degree
                return result
        else:
            index, position = node.index, self.term_index[node.index][node.term]
            if not hedges:
                return lambda mu, fired: mu[index][position]

            def base(mu, fired):
                return mu[index][position]
        if not hedges:
            return base

        def hedged(mu, fired):
            result = base(mu, fired)
            for hedge in hedges:
                result = hedge(result)
            return result
        return hedged

    def _sampling(self, index, output, clip):
        """('clip', ClipCentroid) | ('samples', xs, static curves, right xs, right curves) | None."""
        if output.defuzzifier[0] not in INTEGRAL_DEFUZZIFIERS:
            return None
        if index in clip:
            return ('clip', ClipCentroid(output))
        low, high, resolution = output.low, output.high, output.defuzzifier[1]
        grids = [np.array(midpoints(low, high, resolution))]
        if output.defuzzifier[0] == 'Bisector':
            dx = (high - low) / resolution
            grids.append(np.array([high - (i + 0.5) * dx for i in range(resolution)]))
        curves = {}
        for term in self.output_terms[index].values():
            if term.static:
                curves[id(term)] = [np.array([_safe_membership(term, x) for x in grid.tolist()]) for grid in grids]
        return ('samples', grids, curves)


def _safe_membership(term, x):
    try:
        return float(term.membership(x))
    except ARITHMETIC_ERRORS:
        with IEEE():
            return float(term.ieee().membership(np.float64(x)))


def _safe_value(term, x, state):
    try:
        return float(term.value(x, state))
    except ARITHMETIC_ERRORS:
        with IEEE():
            return float(term.ieee().value(np.float64(x), state))


class GeneralController(object):
    """fuzzylite's Engine::process over a definition's engine; ``evaluate(*inputs)``; keeps the outputs'
    previous values."""

    stateful = True   # previous outputs (lock-previous, Function terms reading outputs): one per user

    def __init__(self, definition, _plans=None):
        self.definition = definition
        engine = self.engine = definition.engine
        self.input_count = len(engine.inputs)
        self.output_count = len(engine.outputs)
        self._clip = clip_outputs(engine)
        self._plans = _plans if _plans is not None else {}
        if False not in self._plans:
            self._plans[False] = _Plan(engine, False, self._clip)
        self.reset()

    def fresh(self):
        """A new controller of the same definition, without this one's previous outputs."""
        return GeneralController(self.definition, self._plans)

    def reset(self):
        self.values = [NAN] * self.output_count
        self.previous = [NAN] * self.output_count

    def evaluate(self, *inputs):
        values = self.process(inputs)
        return values[0] if self.output_count == 1 else tuple(values)

    def process(self, inputs):
        """The outputs' values for ``inputs`` (one per input variable), fuzzylite's way; never raises
        for a number of inputs that fits."""
        if len(inputs) != self.input_count:
            raise TypeError('%s takes %d inputs, got %d' % (self.engine.name, self.input_count, len(inputs)))
        try:
            values, previous = self._process([float(v) for v in inputs], self._plans[False])
        except ARITHMETIC_ERRORS:
            with IEEE():
                plan = self._plans.get(True)
                if plan is None:
                    plan = self._plans[True] = _Plan(self.engine, True, self._clip)
                values, previous = self._process([np.float64(v) for v in inputs], plan)
            values, previous = [float(v) for v in values], [float(v) for v in previous]
        self.values, self.previous = values, previous
        return list(values)

    def _process(self, inputs, plan):
        engine = self.engine
        crisp = [bound(value, variable.low, variable.high) if variable.lock_range else value
                 for variable, value in zip(engine.inputs, inputs)]
        values, previous = list(self.values), list(self.previous)
        named = {v.name: x for v, x in zip(engine.inputs, crisp)}
        named.update((v.name, x) for v, x in zip(engine.outputs, values))
        state = (crisp, named)
        mu = []
        for terms, x in zip(plan.input_terms, crisp):
            if terms is None:
                mu.append(None)
            else:
                mu.append([t.membership(x) if static else t.value(x, state) for t, static in terms])
        fired = [[] for _ in engine.outputs]
        for implication, rules in plan.blocks:
            for weight, antecedent, conclusions in rules:
                degree = weight * antecedent(mu, fired)
                if not (degree >= MACHEPS and degree > 0.0):   # fuzzylite's isGt(degree, 0)
                    continue
                for index, term, hedges in conclusions:
                    for hedge in hedges:   # fuzzylite modifies the degree in place, conclusion after conclusion
                        degree = hedge(degree)
                    fired[index].append((term, degree, implication))
        for index, output in enumerate(engine.outputs):
            if not output.enabled:
                continue
            if math.isfinite(values[index]):
                previous[index] = values[index]
            if fired[index]:
                result = self._defuzzify(index, output, fired[index], state, plan)
            else:
                result = previous[index] if output.lock_previous and previous[index] == previous[index] \
                    else output.default
            if output.lock_range:
                result = bound(result, output.low, output.high)
            values[index] = result
            named[output.name] = result
        return values, previous

    def _defuzzify(self, index, output, fired, state, plan):
        kind, parameter = output.defuzzifier
        sampling = plan.samples[index]
        if sampling is None:
            return weighted(kind, parameter, output, fired, state)
        if sampling[0] == 'clip':
            positions = plan.term_index[self.input_count + index]
            levels = [0.0] * len(positions)
            for term, degree, _ in fired:
                position = positions[term.name]
                levels[position] = fl_max(levels[position], degree)
            return sampling[1].defuzzify(levels)
        _, grids, curves = sampling
        aggregation = ARRAY_NORMS[output.aggregation]
        aggregated = []
        with IEEE():
            for grid_index, grid in enumerate(grids):
                mu = np.zeros(len(grid))
                for term, degree, implication in fired:
                    curve = curves.get(id(term))
                    values = curve[grid_index] if curve is not None else \
                        np.array([_safe_value(term, x, state) for x in grid.tolist()])
                    mu = aggregation(mu, ARRAY_NORMS[implication](values, np.float64(degree)))
                aggregated.append(mu)
        right = (grids[1], aggregated[1]) if len(grids) > 1 else (None, None)
        return integral(kind, output.low, output.high, grids[0], aggregated[0], *right)
