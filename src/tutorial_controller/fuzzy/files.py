"""Definition files, by extension: YAML (.yaml, .yml) through ``definition``, fuzzylite FLL (.fll, what
QtFuzzyLite saves) through ``fll_reader``. Both give a ``definition.FuzzyDefinition``. Pure (no rospy).
"""
import os

from tutorial_controller.fuzzy.definition import load_yaml_definition
from tutorial_controller.fuzzy.fll_reader import load_fll

DEFINITION_EXTENSIONS = ('.yaml', '.yml', '.fll')


def load_definition(path):
    """Reads and validates a definition file; ValueError naming the file (and the line, for FLL)."""
    extension = os.path.splitext(str(path))[1].lower()
    if extension == '.fll':
        return load_fll(path)
    if extension not in DEFINITION_EXTENSIONS:
        raise ValueError('%s: unknown definition format %r (expected %s)'
                         % (path, extension, ', '.join(DEFINITION_EXTENSIONS)))
    return load_yaml_definition(path)
