"""scikit-fuzzy is a lab tool: only lab/ (benches, comparisons) and the tests import it; the runtime
fuzzy engine and everything the nodes import do not (checked on the sources' imports)."""
import ast
import os

SRC = os.path.join(os.path.dirname(__file__), '..', '..', 'src', 'tutorial_controller')


def imported_modules(path):
    with open(path) as stream:
        tree = ast.parse(stream.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.module


def runtime_sources():
    for folder, _, names in os.walk(SRC):
        if os.path.relpath(folder, SRC).split(os.sep)[0] == 'lab':
            continue
        yield from (os.path.join(folder, n) for n in names if n.endswith('.py'))


def test_no_runtime_module_imports_scikit_fuzzy():
    sources = list(runtime_sources())
    assert any(path.endswith(os.path.join('fuzzy', 'codegen.py')) for path in sources)
    offenders = [path for path in sources if any(m.split('.')[0] == 'skfuzzy' for m in imported_modules(path))]
    assert not offenders, offenders


def test_the_check_sees_a_lab_import():
    lab = os.path.join(SRC, 'lab', 'skfuzzy_model.py')
    assert any(m.split('.')[0] == 'skfuzzy' for m in imported_modules(lab))
