"""The fast path: an optimiser of the engine model for the controllers the YAML format describes.

``compile_definition(definition)`` gives a ``CompiledController`` when the engine fits (below), else a
``general_controller.GeneralController``. A compiled controller returns, bit for bit, what the general
engine returns at every point: it is the general engine's translation of the engine into Python
(``codegen.FastPathProgram``, a variant of ``codegen.EngineProgram``: the same membership expressions,
rule degrees, firing test (degree >= 1e-6) and ``defuzzifiers.ClipCentroid``), without the outputs'
memory (nothing it fits needs it) and with each rule behind the tests its inputs' memberships must pass
for it to fire, so only the rules the inputs activate are computed. A NaN input goes to the general
engine.

It fits an engine of one enabled rule block (conjunction Minimum or AlgebraicProduct, implication
Minimum, activation General) whose rules are all "if in1 is A and in2 is B ... then out is C" in input
order, weight 1, no hedges; enabled inputs with Triangle and Trapezoid terms; one enabled output that
``ClipCentroid`` takes (Centroid, Maximum, Triangles and Trapezoids of height 1) without lock-previous
or lock-range.

Compiled controllers are immutable and cached by the definition's digest; ``evaluate`` keeps no state,
so one is safe to share between threads.
"""
import threading

from tutorial_controller.fuzzy.codegen import FastPathProgram, clip_outputs, memberships_function
from tutorial_controller.fuzzy.general_controller import GeneralController
from tutorial_controller.fuzzy.numeric import bound
from tutorial_controller.fuzzy.rules import and_chain
from tutorial_controller.fuzzy.terms import Trapezoid, Triangle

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
    if not block.enabled or block.implication != 'Minimum' or block.activation.name != 'General':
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
        propositions = and_chain(rule.antecedent)
        if propositions is None or len(propositions) != len(engine.inputs):
            return None
        row = []
        for index, proposition in enumerate(propositions):
            if proposition.output or proposition.index != index or proposition.hedges or proposition.term is None:
                return None
            row.append(engine.inputs[index].term_names.index(proposition.term))
        table.setdefault(tuple(row), []).append(output.term_names.index(rule.conclusions[0].term))
    return table


class CompiledController(object):
    """``evaluate(*inputs) -> output`` for one definition; immutable after construction."""

    stateful = False

    def __init__(self, definition):
        engine = definition.engine
        self.definition = definition
        self.input_count = len(engine.inputs)
        general = GeneralController(definition)
        self.evaluate = FastPathProgram(engine, 'value', lambda *inputs: general.fresh().evaluate(*inputs)).process
        self.levels = FastPathProgram(engine, 'levels', lambda *inputs: None).process
        self._memberships = [(v.low, v.high, v.lock_range, memberships_function(list(v.terms.values())))
                             for v in engine.inputs]
        self._output_terms = len(engine.outputs[0].terms)

    def fresh(self):
        return self

    def reset(self):
        pass

    def memberships(self, index, value):
        """Memberships of input ``index``'s terms at ``value`` (bounded with lock-range)."""
        low, high, lock, memberships = self._memberships[index]
        if lock:
            value = bound(value, low, high)
        return memberships(value)

    def firing_strengths(self, *inputs):
        """Activation level of each output term, 0 for those no rule fired."""
        return self.levels(*inputs) or [0.0] * self._output_terms
