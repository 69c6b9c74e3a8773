"""Fuzzy controllers defined with scikit-fuzzy from YAML and evaluated fast (pure Python, no rospy).

Typical use (one compiled controller per definition; share it freely, it is stateless)::

    from tutorial_controller.fuzzy import load_definition, compile_definition
    definition = load_definition('config/fuzzy/servo.yaml')       # or FuzzyDefinition.from_dict(d)
    controller = compile_definition(definition)                    # cached by definition.digest
    out = controller.evaluate(e, ce)                              # one float, a few microseconds
    law = IncrementalFuzzyLaw(controller)                          # the chapter's u += out/90 servo law

Modules: ``definition`` (YAML format, validation, ``build_skfuzzy``), ``membership`` (shapes),
``compiled`` (exact fast evaluation, ``evaluate_reference``), ``fll`` (``to_fll`` export), ``law``;
``files`` (``load_definition`` dispatches on the extension), ``fll_reader`` (``.fll`` files, what QtFuzzyLite saves) and
the general engine for FLL beyond the YAML format: ``engine`` (fuzzylite 6.0's inference), ``fl_terms``,
``fl_ops`` (tolerant comparisons, norms, hedges), ``fl_expression`` (safe Function formulas).
"""
from tutorial_controller.fuzzy.compiled import CompiledController, compile_definition, evaluate_reference
from tutorial_controller.fuzzy.definition import OUT_OF_RANGE_MODES, FuzzyDefinition, build_skfuzzy, package_definition_path
from tutorial_controller.fuzzy.files import load_definition
from tutorial_controller.fuzzy.fll import to_fll
from tutorial_controller.fuzzy.law import IncrementalFuzzyLaw

__all__ = ['CompiledController', 'FuzzyDefinition', 'IncrementalFuzzyLaw', 'OUT_OF_RANGE_MODES',
           'build_skfuzzy', 'compile_definition', 'evaluate_reference', 'load_definition',
           'package_definition_path', 'to_fll']
