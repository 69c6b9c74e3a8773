"""A fuzzy controller definition: an engine (``model``) and the incremental law's defaults (pure).

Every format gives one (``formats.load_definition`` by extension: YAML, FLL, FIS, FCL). Attributes:
``engine`` (``model.Engine``), ``name``, ``inputs``, ``outputs``, ``output`` (the first), ``default`` (its
default), ``law_gain``/``law_limits`` (the law's defaults: gain 1 and no limits unless the file sets them),
``out_of_range`` ('zero' when no input has lock-range, 'clamp' when all have, else 'per input'),
``digest`` (SHA-256 of the canonical FLL text, which carries the law: the compile cache key) and
``is_general`` (False when the compiled fast path takes it), ``notes`` (what a reader knowingly left out,
as 'file:line: reason'). ``with_out_of_range(mode)`` gives the same
controller with every input's lock-range set (zero: off, clamp: on).
"""
import hashlib
import json
import math

from tutorial_controller.fuzzy.model import build_engine

OUT_OF_RANGE_MODES = ('zero', 'clamp')


class FuzzyDefinition(object):
    """A validated engine description with the law's defaults. Immutable by convention."""

    def __init__(self, spec, law=None):
        law = dict(law or {})
        if set(law) - {'gain', 'limits'}:
            raise ValueError('law: expected gain and/or limits, got %r' % (law,))
        self.spec = json.loads(json.dumps(spec))
        self.law = json.loads(json.dumps(law))
        self.engine = build_engine(self.spec)
        self.name = self.engine.name
        self.inputs, self.outputs = self.engine.inputs, self.engine.outputs
        self.output = self.outputs[0]
        self.default = self.output.default
        self.law_gain = float(law.get('gain', 1.0))
        self.law_limits = tuple(float(v) for v in law.get('limits', (-math.inf, math.inf)))
        locks = {v.lock_range for v in self.inputs}
        self.out_of_range = 'per input' if len(locks) > 1 else ('clamp' if locks == {True} else 'zero')
        from tutorial_controller.fuzzy.formats.fll_writer import to_fll
        self.digest = hashlib.sha256(to_fll(self).encode()).hexdigest()
        self.notes = []   # what a reader left out and why (file:line: reason)

    @property
    def is_general(self):
        from tutorial_controller.fuzzy.compiled import rule_table
        return rule_table(self.engine) is None

    def with_out_of_range(self, mode):
        """The same controller with every input's lock-range for ``mode`` (clamp: true, zero: false)."""
        if mode not in OUT_OF_RANGE_MODES:
            raise ValueError('out_of_range: must be one of %s, got %r' % (', '.join(OUT_OF_RANGE_MODES), mode))
        spec = json.loads(json.dumps(self.spec))
        for variable in spec['inputs']:
            variable['lock_range'] = mode == 'clamp'
        return FuzzyDefinition(spec, self.law)

    def __repr__(self):
        return 'FuzzyDefinition(%r, %d inputs, %d outputs, %d rules, out_of_range=%s)' % (
            self.name, len(self.inputs), len(self.outputs), sum(len(b.rules) for b in self.engine.blocks),
            self.out_of_range)


def package_definition_path(name='servo'):
    """Path of config/fuzzy/<name>.yaml in this package."""
    from tutorial_controller.resources import package_file
    return package_file('config', 'fuzzy', name + '.yaml')
