"""Run by tools/py38.sh under Python 3.8 (Noetic's), beside the pure unit tests: every module of the package
and its tests compiles, none uses a stdlib API newer than 3.8 (vermin reads the modules no 3.8 test can
import: the rospy side), and the list of unit tests left out names only tests that exist."""
import os
import re
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')
TREES = ('src', 'test', 'scripts')


def python_files():
    for tree in TREES:
        for folder, _, names in os.walk(os.path.join(ROOT, tree)):
            for name in sorted(names):
                path = os.path.join(folder, name)
                if name.endswith('.py') or (tree == 'scripts' and open(path, 'rb').read(2) == b'#!'):
                    yield path


def test_the_interpreter_is_3_8():
    assert sys.version_info[:2] == (3, 8), sys.version


def test_every_module_compiles():
    failures, count = [], 0
    for path in python_files():
        count += 1
        with open(path, 'rb') as source:
            try:
                compile(source.read(), path, 'exec', dont_inherit=True)
            except SyntaxError as error:
                failures.append('%s:%s: %s' % (os.path.relpath(path, ROOT), error.lineno, error.msg))
    assert count > 100, 'only %d files found under %s' % (count, ', '.join(TREES))
    assert not failures, '\n'.join(failures)


def test_no_stdlib_api_newer_than_3_8():
    found = subprocess.run([os.path.join(os.path.dirname(sys.executable), 'vermin'), '--target=3.8-',
                            '--violations', '--eval-annotations', '--no-tips']
                           + [os.path.join(ROOT, tree) for tree in TREES],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    assert found.returncode == 0, found.stdout


def test_the_tests_left_out_exist():
    stale = []
    with open(os.path.join(ROOT, 'tools', 'py38-deselect.txt')) as listed:
        for line in listed:
            entry = line.split('#')[0].strip()
            if not entry:
                continue
            path, _, test = entry.partition('::')
            full = os.path.join(ROOT, 'test', 'unit', path)
            if not os.path.isfile(full):
                stale.append(entry + ': no such file')
            elif test and not re.search(r'^def %s\(' % re.escape(test.split('[')[0]), open(full).read(), re.M):
                stale.append(entry + ': no such test')
    assert not stale, '\n'.join(stale)
