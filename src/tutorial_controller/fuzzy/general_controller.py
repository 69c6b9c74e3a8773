"""The general controller: fuzzylite 6.0's ``Engine::process`` over any engine the model takes (pure, no rospy).

``GeneralController(definition)`` evaluates ``definition.engine`` as fuzzylite does:

1. inputs take their values (bounded to the range with ``lock-range``; NaN is a value like any other);
2. every enabled rule block fires its rules as its activation method says (``activation``): degree =
   weight * antecedent (conjunction for ``and``, disjunction for ``or``, hedges from the term outwards, a
   disabled variable's proposition 0; a proposition on an output reads that output's activation so far);
   a rule fired with a degree > 0 by fuzzylite's tolerant comparison (so at least 1e-6) adds (term,
   degree, implication) to each enabled output it concludes, after the conclusion's hedges;
3. every enabled output is defuzzified in order (``defuzzifiers``); with nothing fired it takes its
   previous value (``lock-previous``) or its default; ``lock-range`` bounds it.

The engine runs as one generated Python function (``codegen.EngineProgram``). Python raises where C
gives NaN or inf: an evaluation that raised runs again through the same translation on numpy float64
(``EngineProgram(engine, ieee=True)``), so ``evaluate`` never raises and returns what fuzzylite returns.

A controller keeps the outputs' previous values, as fuzzylite's engine does: one per user (``fresh()``;
``reset()`` forgets them). ``evaluate(*inputs)`` returns the output (or the tuple of outputs).
"""
import numpy as np

from tutorial_controller.fuzzy.codegen import EngineProgram
from tutorial_controller.fuzzy.numeric import ARITHMETIC_ERRORS, IEEE, NAN


class GeneralController(object):
    """fuzzylite's Engine::process over a definition's engine; ``evaluate(*inputs)``; keeps the outputs'
    previous values."""

    stateful = True   # previous outputs (lock-previous, Function terms reading outputs): one per user

    def __init__(self, definition, programs=None):
        self.definition = definition
        engine = self.engine = definition.engine
        self.input_count = len(engine.inputs)
        self.output_count = len(engine.outputs)
        self.programs = programs if programs is not None else {}   # {ieee: EngineProgram}, shared by fresh()
        if False not in self.programs:
            self.programs[False] = EngineProgram(engine)
        self._process = self.programs[False].process
        self.reset()

    def fresh(self):
        """A new controller of the same definition, without this one's previous outputs."""
        return GeneralController(self.definition, self.programs)

    def reset(self):
        self.values = [NAN] * self.output_count
        self.previous = [NAN] * self.output_count

    def evaluate(self, *inputs):
        if len(inputs) != self.input_count:
            raise TypeError('%s takes %d inputs, got %d' % (self.engine.name, self.input_count, len(inputs)))
        try:   # _run's body written out: evaluate is the controllers' per-step call
            self.values, self.previous = self._process(tuple(map(float, inputs)), self.values, self.previous)
        except ARITHMETIC_ERRORS:
            self._rerun(inputs)
        values = self.values
        return values[0] if self.output_count == 1 else tuple(values)

    def process(self, inputs):
        """The outputs' values for ``inputs`` (one per input variable), fuzzylite's way; never raises
        for a number of inputs that fits."""
        return list(self._run(inputs))

    def _run(self, inputs):
        if len(inputs) != self.input_count:
            raise TypeError('%s takes %d inputs, got %d' % (self.engine.name, self.input_count, len(inputs)))
        try:
            self.values, self.previous = self._process(tuple(map(float, inputs)), self.values, self.previous)
        except ARITHMETIC_ERRORS:
            self._rerun(inputs)
        return self.values

    def _rerun(self, inputs):
        """The evaluation that raised, again on the IEEE twins (C's NaN and inf where Python raised)."""
        with IEEE():
            program = self.programs.get(True)
            if program is None:
                program = self.programs[True] = EngineProgram(self.engine, ieee=True)
            values, previous = program.process([np.float64(v) for v in inputs], self.values, self.previous)
        self.values, self.previous = [float(v) for v in values], [float(v) for v in previous]
