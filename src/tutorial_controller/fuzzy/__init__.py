"""Fuzzy controllers: one engine model evaluated as fuzzylite 6.0 does, read from YAML, FLL, FIS or FCL
(pure Python, no rospy).

Typical use (one compiled controller per definition; a fast-path one is stateless and shared)::

    from tutorial_controller.fuzzy import load_definition, compile_definition
    definition = load_definition('config/fuzzy/servo.yaml')       # .yaml .yml .fll .fis .fcl
    controller = compile_definition(definition)                    # cached by definition.digest
    out = controller.evaluate(e, ce)                              # one float, a few microseconds
    law = IncrementalFuzzyLaw(controller)                          # the chapter's u += out/90 servo law

Modules: ``model`` (the engine: variables, rule blocks; ``build_engine``), ``terms`` (the term library,
a package: ``basic``, ``extended``, ``edge``, ``takagi_sugeno``), ``norms``, ``hedges``, ``activation``
(the rule blocks' activation methods), ``function`` (Function formulas), ``rules`` (rule text),
``numeric`` (fuzzylite's tolerant comparisons, C's arithmetic), ``defuzzifiers``, ``codegen`` (the one
module that generates and compiles Python: the engines' programs, the terms' methods),
``general_controller`` (any engine), ``compiled`` (the fast path, an optimiser of the model),
``definition`` (an engine with the law's defaults), ``formats`` (a reader and a writer per format:
``yaml_reader``/``yaml_writer``, ``fll_*``, ``fis_*``, ``fcl_*``), ``law``.
"""
from tutorial_controller.fuzzy.compiled import CompiledController, compile_definition
from tutorial_controller.fuzzy.definition import OUT_OF_RANGE_MODES, FuzzyDefinition, package_definition_path
from tutorial_controller.fuzzy.formats import load_definition
from tutorial_controller.fuzzy.formats.fll_reader import read_fll
from tutorial_controller.fuzzy.formats.fll_writer import to_fll
from tutorial_controller.fuzzy.law import IncrementalFuzzyLaw

__all__ = ['CompiledController', 'FuzzyDefinition', 'IncrementalFuzzyLaw', 'OUT_OF_RANGE_MODES',
           'compile_definition', 'load_definition', 'package_definition_path', 'read_fll', 'to_fll']
