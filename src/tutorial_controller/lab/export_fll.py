"""Command export_fll: writes a fuzzy definition (YAML, FLL, FIS or FCL) as fuzzylite FLL, the format
QtFuzzyLite opens, or as MATLAB FIS.

    rosrun tutorial_controller export_fll [definition] [-o servo.fll] [--format fll|fis]
                                          [--out-of-range zero|clamp] [--verify]

Without a definition it exports the package's config/fuzzy/servo.yaml; without -o it prints the text.
A FIS file carries no resolution and no law defaults: what it loses is printed on standard error.
``--verify`` evaluates the written text with the fuzzylite program (its own import of the format) on a
41x41 grid over 8/7 of each input's range and prints the largest difference from the package's
evaluation of the same text (exit 1 above 1e-3).
"""
import argparse
import os
import sys
import tempfile

import numpy as np

from tutorial_controller.fuzzy import OUT_OF_RANGE_MODES, compile_definition, load_definition, package_definition_path
from tutorial_controller.fuzzy.formats.fis_reader import read_fis
from tutorial_controller.fuzzy.formats.fis_writer import fis_losses, to_fis
from tutorial_controller.fuzzy.formats.fll_reader import read_fll
from tutorial_controller.fuzzy.formats.fll_writer import to_fll
from tutorial_controller.lab.fuzzylite_cli import largest_difference, run_fuzzylite_file

TOLERANCE = 1e-3
WRITERS = {'fll': (to_fll, read_fll), 'fis': (to_fis, read_fis)}


def verification_grid(definition, count=41):
    """count^N points spanning each input's range widened by 1/7 on each side (both sides of the edge)."""
    axes = []
    for variable in definition.inputs:
        middle, half = (variable.low + variable.high) / 2.0, (variable.high - variable.low) / 2.0 * 8.0 / 7.0
        axes.append(np.linspace(middle - half, middle + half, count))
    mesh = np.meshgrid(*axes, indexing='ij')
    return [tuple(float(v) for v in point) for point in zip(*(m.ravel() for m in mesh))]


def verify(text, file_format):
    """(max |difference|, points): the package's and the fuzzylite program's evaluation of ``text``."""
    definition = WRITERS[file_format][1](text)
    points = verification_grid(definition)
    with tempfile.TemporaryDirectory(prefix='export_') as folder:
        path = os.path.join(folder, 'export.' + file_format)
        with open(path, 'w') as stream:
            stream.write(text)
        theirs = run_fuzzylite_file(path, [v.name for v in definition.inputs], [v.name for v in definition.outputs],
                                    points)
    return largest_difference(compile_definition(definition), points, theirs), len(points)


def run(argv=None):
    """The command; returns its exit status."""
    parser = argparse.ArgumentParser(prog='export_fll', description=__doc__.splitlines()[0])
    parser.add_argument('definition', nargs='?', help='fuzzy definition (default: config/fuzzy/servo.yaml)')
    parser.add_argument('-o', '--output', help='file to write (default: standard output)')
    parser.add_argument('--format', choices=sorted(WRITERS), default='fll', help='fll (default) or fis')
    parser.add_argument('--out-of-range', choices=OUT_OF_RANGE_MODES, help="override the definition's mode")
    parser.add_argument('--verify', action='store_true', help='cross-check the export with the fuzzylite program')
    args = parser.parse_args(argv)
    path = args.definition or package_definition_path('servo')
    try:
        definition = load_definition(path)
        if args.out_of_range:
            definition = definition.with_out_of_range(args.out_of_range)
        text = WRITERS[args.format][0](definition)
    except (OSError, ValueError) as error:
        parser.exit(2, 'export_fll: %s\n' % error)
    if args.format == 'fis':
        for loss in fis_losses(definition):
            sys.stderr.write('export_fll: not in FIS: %s\n' % loss)
    if args.output:
        with open(args.output, 'w') as stream:
            stream.write(text)
    else:
        sys.stdout.write(text)
    if args.verify:
        worst, count = verify(text, args.format)
        sys.stderr.write('export_fll: fuzzylite vs package evaluation of the %s on %d points: max |difference| '
                         '%.3g (tolerance %g)\n' % (args.format.upper(), count, worst, TOLERANCE))
        return 0 if worst <= TOLERANCE else 1
    return 0


def main():
    sys.exit(run())
