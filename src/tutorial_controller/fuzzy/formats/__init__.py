"""Definition files, by extension: YAML (.yaml, .yml), fuzzylite FLL (.fll, what QtFuzzyLite saves),
MATLAB FIS (.fis) and IEC 61131-7 FCL (.fcl). Each format has a reader (``<format>_reader``: text to a
``definition.FuzzyDefinition``; a file it cannot take raises ValueError naming the file and line) and a
writer (``<format>_writer``: a definition to text, ValueError for what the format cannot express);
``common`` has what the readers share. Pure (no rospy).
"""
import os

DEFINITION_EXTENSIONS = ('.yaml', '.yml', '.fll', '.fis', '.fcl')


def load_definition(path):
    """Reads and validates a definition file; ValueError naming the file (and the line)."""
    extension = os.path.splitext(str(path))[1].lower()
    if extension in ('.yaml', '.yml'):
        from tutorial_controller.fuzzy.formats.yaml_reader import load_yaml
        return load_yaml(path)
    if extension == '.fll':
        from tutorial_controller.fuzzy.formats.fll_reader import load_fll
        return load_fll(path)
    if extension == '.fis':
        from tutorial_controller.fuzzy.formats.fis_reader import load_fis
        return load_fis(path)
    if extension == '.fcl':
        from tutorial_controller.fuzzy.formats.fcl_reader import load_fcl
        return load_fcl(path)
    raise ValueError('%s: unknown definition format %r (expected %s)'
                     % (path, extension, ', '.join(DEFINITION_EXTENSIONS)))
