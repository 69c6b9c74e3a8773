"""Each way the package once disagreed with fuzzylite 6.0 has a file under fll_regressions/ (its first line
says which): the package loads it and gives, at every breakpoint, next to each and beyond the ranges,
what the fuzzylite program gives (NaN and inf included), from the fast path and the general engine alike,
without raising; a file named refused_* is one the package refuses, naming the file line."""
import glob
import os

import pytest

from fll_points import points, same
from tutorial_controller.fuzzy import compile_definition, load_definition
from tutorial_controller.fuzzy.general_controller import GeneralController
from tutorial_controller.lab.fuzzylite_cli import run_fuzzylite_file

FOLDER = os.path.join(os.path.dirname(__file__), 'fll_regressions')
FILES = sorted(glob.glob(os.path.join(FOLDER, '*.fll')))
ACCEPTED = [f for f in FILES if not os.path.basename(f).startswith('refused_')]
REFUSED = [f for f in FILES if os.path.basename(f).startswith('refused_')]
# The classes the fast path answers: these files must take it.
FAST = {'fast_path_zero_area_term.fll', 'fast_path_activation_tolerance.fll'}


def outputs(value):
    return value if isinstance(value, tuple) else (value,)


def test_every_class_has_its_file():
    assert len(ACCEPTED) >= 20 and len(REFUSED) >= 3


@pytest.mark.parametrize('path', ACCEPTED, ids=os.path.basename)
def test_the_package_gives_what_fuzzylite_gives(path):
    definition = load_definition(path)
    at = points(definition, 1500)
    theirs = run_fuzzylite_file(path, [v.name for v in definition.inputs], [v.name for v in definition.outputs], at)
    controller, general = compile_definition(definition), GeneralController(definition)
    assert (type(controller).__name__ == 'CompiledController') == (os.path.basename(path) in FAST)
    wrong = []
    for point, row in zip(at, theirs):
        ours = outputs(controller.evaluate(*point))
        assert repr(ours) == repr(outputs(general.evaluate(*point))), point
        wrong += [(point, o, t) for o, t in zip(ours, row) if not same(o, t)]
    assert not wrong, '%d of %d differ, e.g. %r' % (len(wrong), len(at), wrong[:3])


@pytest.mark.parametrize('path', REFUSED, ids=os.path.basename)
def test_refused_with_the_file_line(path):
    with pytest.raises(ValueError) as error:
        load_definition(path)
    assert str(error.value).startswith(path + ':'), error.value
