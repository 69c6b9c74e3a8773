"""Every example file of Debian's fuzzylite package (31 FLL, 29 MATLAB FIS, 18 IEC 61131-7 FCL), read by
the package's readers and evaluated by its engine, against the fuzzylite 6.0 program itself (its own
import of the same file) on >= 1000 input points per file.

A file either loads and matches on every output at every point (within 1e-6; the program prints 12
decimals) or is refused at load with the file line and its reason. The table is printed (pytest -s, or
the captured output of a failure); at least 27 of the 31 FLL files and 90 % of the FIS and of the FCL
files must load and match. The points span each input's range widened by
5 % on each side and run in order through one engine, as the program runs them (lock-previous carries).
"""
import concurrent.futures
import glob
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

from tutorial_controller.fuzzy import compile_definition, load_definition
from tutorial_controller.lab.fuzzylite_cli import run_fuzzylite_file

TOLERANCE = 1e-6
MIN_POINTS = 1000
EXPECTED = {'fll': 31, 'fis': 29, 'fcl': 18}
REQUIRED = {'fll': 27, 'fis': 27, 'fcl': 17}   # 27 of 31, then 90 % of 29 and of 18
assert shutil.which('fuzzylite'), 'the fuzzylite command is missing: run bash tools/setup.sh'


def example_files(extension):
    """The files of ``extension`` the fuzzylite Debian package installs (dpkg -L), else its documented folder."""
    try:
        listed = subprocess.run(['dpkg', '-L', 'fuzzylite'], capture_output=True, text=True, check=True).stdout
        files = sorted(line for line in listed.splitlines() if line.endswith('.' + extension) and os.path.isfile(line))
    except (OSError, subprocess.CalledProcessError):
        files = []
    return files or sorted(glob.glob('/usr/share/doc/fuzzylite/examples/**/*.' + extension, recursive=True))


def grid(definition, total=MIN_POINTS):
    count = len(definition.inputs)
    per_axis = int(math.ceil(total ** (1.0 / count) - 1e-9))
    while per_axis ** count < total:
        per_axis += 1
    axes = []
    for variable in definition.inputs:
        margin = 0.05 * (variable.high - variable.low)
        axes.append(np.linspace(variable.low - margin, variable.high + margin, per_axis))
    mesh = np.meshgrid(*axes, indexing='ij')
    return [tuple(float(v) for v in point) for point in zip(*(m.ravel() for m in mesh))]


def difference(ours, theirs):
    if math.isnan(ours) and math.isnan(theirs):
        return 0.0
    if math.isnan(ours) or math.isnan(theirs):
        return math.inf
    return abs(ours - theirs)


def compare(path, fuzzylite_rows, points):
    definition = load_definition(path)
    controller = compile_definition(definition)
    worst, where = 0.0, None
    for point, theirs in zip(points, fuzzylite_rows):
        ours = controller.evaluate(*point)
        ours = list(ours) if isinstance(ours, tuple) else [ours]
        for name, mine, reference in zip([v.name for v in definition.outputs], ours, theirs):
            gap = difference(mine, reference)
            if gap > worst:
                worst, where = gap, '%s at %s: %r vs fuzzylite %r' % (name, point, mine, reference)
    finite = sum(1 for row in fuzzylite_rows for v in row if math.isfinite(v))
    return worst, where, finite


@pytest.mark.parametrize('extension', sorted(EXPECTED))
def test_every_fuzzylite_example_loads_and_matches_or_is_refused_with_a_reason(extension):
    files = example_files(extension)
    assert len(files) == EXPECTED[extension], 'the fuzzylite package lists %d .%s files: %s' % (
        len(files), extension, files)
    table, jobs = [], {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:   # the program runs while we evaluate
        for path in files:
            try:
                definition = load_definition(path)
            except ValueError as error:
                assert str(error).startswith(path + ':'), 'a refusal names the file line: %s' % error
                table.append((path, False, 0, None, str(error)[len(path) + 1:]))
                continue
            points = grid(definition)
            jobs[path] = (points, pool.submit(run_fuzzylite_file, path, [v.name for v in definition.inputs],
                                              [v.name for v in definition.outputs], points))
        for path, (points, job) in jobs.items():
            worst, where, finite = compare(path, job.result(), points)
            assert finite > len(points) // 2, '%s: fuzzylite gave mostly NaN: not a comparison' % path
            table.append((path, True, len(points), worst, where if worst > TOLERANCE else ''))
    table.sort()
    root = os.path.commonpath([row[0] for row in table])
    print('\n%-52s %-6s %6s %10s  %s' % ('file (under %s)' % root, 'loaded', 'points', 'max |diff|', 'reason'))
    for path, loaded, points, worst, reason in table:
        print('%-52s %-6s %6d %10s  %s' % (os.path.relpath(path, root), 'yes' if loaded else 'no', points,
                                           '-' if worst is None else '%.1e' % worst, reason))
    matched = [row for row in table if row[1] and row[3] <= TOLERANCE]
    print('loaded and matched: %d of %d (tolerance %g)' % (len(matched), len(table), TOLERANCE))
    mismatched = [row for row in table if row[1] and row[3] > TOLERANCE]
    assert not mismatched, 'loaded but not matching fuzzylite: %s' % mismatched
    assert all(row[3] >= 0 and row[2] >= MIN_POINTS for row in matched)
    assert len(matched) >= REQUIRED[extension], 'only %d of %d match' % (len(matched), len(table))
