"""The ``fuzzylite`` program (Debian package fuzzylite, 6.0) as the independent reference: evaluate a
definition or a file at points, and its ``benchmark`` command. Used by tests, benches and export_fll.
"""
import math
import os
import shutil
import subprocess
import tempfile

from tutorial_controller.fuzzy.formats.fll_writer import to_fll


def program():
    found = shutil.which('fuzzylite')
    if found is None:
        raise RuntimeError('the fuzzylite command is not installed (Debian package fuzzylite)')
    return found


def run_fuzzylite(definition, points, decimals=12):
    """The (first) output's values at ``points`` (tuples of input values) by the fuzzylite program,
    evaluating the FLL export of ``definition``."""
    with tempfile.TemporaryDirectory(prefix='fll_') as folder:
        fll = os.path.join(folder, 'x.fll')
        with open(fll, 'w') as stream:
            stream.write(to_fll(definition))
        rows = run_fuzzylite_file(fll, [v.name for v in definition.inputs], [v.name for v in definition.outputs],
                                  points, decimals=decimals)
    return [row[0] for row in rows]


def run_fuzzylite_file(path, input_names, output_names, points, decimals=12, file_format=None):
    """The program's outputs (one list per point, ``output_names`` order) for the file ``path`` (FLL, or
    ``file_format`` 'fis'/'fcl': the program's own import) at ``points``, evaluated in that order by one
    engine (so lock-previous carries from point to point)."""
    file_format = file_format or os.path.splitext(path)[1].lstrip('.').lower() or 'fll'
    with tempfile.TemporaryDirectory(prefix='fll_') as folder:
        inputs, outputs = (os.path.join(folder, name) for name in ('inputs.fld', 'out.fld'))
        with open(inputs, 'w') as stream:
            stream.write(' '.join(input_names) + '\n')
            stream.writelines(' '.join(repr(float(v)) for v in point) + '\n' for point in points)
        run = subprocess.run([program(), '-i', path, '-if', file_format, '-of', 'fld', '-d', inputs, '-o', outputs,
                              '-decimals', str(decimals)], capture_output=True, timeout=300)
        rows = []
        if os.path.exists(outputs):
            with open(outputs) as stream:
                rows = [line.split() for line in stream if line.strip()]
    if not rows:   # the program reports its errors on stdout and may still exit 0
        raise RuntimeError('fuzzylite wrote nothing for %s: %s' % (path, (run.stdout + run.stderr).decode().strip()))
    if rows[0] != list(input_names) + list(output_names) or len(rows) != len(points) + 1:
        raise RuntimeError('unexpected fuzzylite output: header %r, %d rows for %d points'
                           % (rows[0], len(rows) - 1, len(points)))
    return [[float(v) for v in row[len(input_names):]] for row in rows[1:]]


def largest_difference(controller, points, rows):
    """The largest |difference| between ``controller``'s outputs at ``points`` (evaluated in order) and
    the program's ``rows`` there: NaN against NaN is no difference, NaN against a number an infinite one."""
    worst = 0.0
    for point, row in zip(points, rows):
        ours = controller.evaluate(*point)
        for mine, reference in zip(ours if isinstance(ours, tuple) else (ours,), row):
            if mine != mine or reference != reference:
                gap = 0.0 if mine != mine and reference != reference else math.inf
            else:
                gap = abs(mine - reference)
            worst = max(worst, gap)
    return worst


def benchmark(fll_path, input_names, points, runs=5):
    """``fuzzylite benchmark``: the program's times (ns) per evaluation of the FLL file at ``points``
    (tuples of input values), one figure per run over all the points."""
    with tempfile.TemporaryDirectory(prefix='flb_') as folder:
        data = os.path.join(folder, 'points.fld')
        with open(data, 'w') as stream:
            stream.write(' '.join(input_names) + '\n')
            stream.writelines(' '.join(repr(float(v)) for v in point) + '\n' for point in points)
        run = subprocess.run([program(), 'benchmark', fll_path, data, str(runs)], capture_output=True, timeout=600)
    rows = [line.split('\t') for line in run.stdout.decode().splitlines() if line.strip()]
    fields = rows[-1] if len(rows) >= 2 else []
    if 'nanoseconds' not in fields:
        raise RuntimeError('fuzzylite benchmark gave no times for %s: %s' % (fll_path, (run.stdout + run.stderr).decode()))
    units = fields.index('nanoseconds')
    evaluations = int(fields[units - 1])
    return [float(t) / evaluations for t in fields[units + 4:units + 4 + runs]]
