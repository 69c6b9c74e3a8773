"""Command export_fll: writes a fuzzy definition (YAML) as fuzzylite FLL, the format QtFuzzyLite opens.

    rosrun tutorial_controller export_fll [definition.yaml] [-o servo.fll] [--out-of-range zero|clamp] [--verify]

Without a definition it exports the package's config/fuzzy/servo.yaml; without -o it prints the FLL.
``--verify`` evaluates the export with the fuzzylite CLI on a 41x41 grid over 8/7 of each input's range
and prints the largest difference from the package's own evaluation (exit 1 above 1e-3).
"""
import argparse
import sys

import numpy as np

from tutorial_controller.fuzzy import (OUT_OF_RANGE_MODES, compile_definition, load_definition,
                                       package_definition_path, to_fll)
from tutorial_controller.lab.fuzzylite_cli import run_fuzzylite

TOLERANCE = 1e-3


def verification_grid(definition, count=41):
    """count^N points spanning each input's range widened by 1/7 on each side (both sides of the edge)."""
    axes = []
    for variable in definition.inputs:
        middle, half = (variable.low + variable.high) / 2.0, (variable.high - variable.low) / 2.0 * 8.0 / 7.0
        axes.append(np.linspace(middle - half, middle + half, count))
    mesh = np.meshgrid(*axes, indexing='ij')
    return [tuple(float(v) for v in point) for point in zip(*(m.ravel() for m in mesh))]


def verify(definition):
    points = verification_grid(definition)
    theirs = run_fuzzylite(definition, points)
    controller = compile_definition(definition)
    return max(abs(controller.evaluate(*point) - value) for point, value in zip(points, theirs)), len(points)


def run(argv=None):
    """The command; returns its exit status."""
    parser = argparse.ArgumentParser(prog='export_fll', description=__doc__.splitlines()[0])
    parser.add_argument('definition', nargs='?', help='fuzzy definition YAML (default: config/fuzzy/servo.yaml)')
    parser.add_argument('-o', '--output', help='FLL file to write (default: standard output)')
    parser.add_argument('--out-of-range', choices=OUT_OF_RANGE_MODES, help="override the definition's mode")
    parser.add_argument('--verify', action='store_true', help='cross-check the export with the fuzzylite CLI')
    args = parser.parse_args(argv)
    path = args.definition or package_definition_path('servo')
    try:
        definition = load_definition(path)
    except (OSError, ValueError) as error:
        parser.exit(2, 'export_fll: %s\n' % error)
    if args.out_of_range:
        definition = definition.with_out_of_range(args.out_of_range)
    text = to_fll(definition)
    if args.output:
        with open(args.output, 'w') as stream:
            stream.write(text)
    else:
        sys.stdout.write(text)
    if args.verify:
        worst, count = verify(definition)
        sys.stderr.write('export_fll: fuzzylite vs package evaluation on %d points: max |difference| %.3g '
                         '(tolerance %g)\n' % (count, worst, TOLERANCE))
        return 0 if worst <= TOLERANCE else 1
    return 0


def main():
    sys.exit(run())
