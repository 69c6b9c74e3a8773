"""One bench, side by side: the same ``bench NAME`` run at the same time in several checkouts or with the
transport tuning off, each on a ROS master of its own, and its figures with their ratios to the first run's.

    tools/env.sh python -m tutorial_controller.lab.compare BENCH NAME=[CHECKOUT][:plain] ...

BENCH is a bench of ``bench`` (``lab/bench.py``) or one of ``MEASURES``: a measurement written only with
what older checkouts have too (``goal_switches``: 60 goal switches through TutorialClient on tutorial.launch
with its nodes' output to log files, ``servo_bench.measure_goal_switches``).

A CHECKOUT (default: this one) must be built (another commit is one worktree away: ``git worktree add
--detach /tmp/old COMMIT``, then ``VENV=... bash /tmp/old/tools/build.sh``). ``:plain`` runs its nodes with
every feature of the transport tuning off (``ros1.tuning.switch.FEATURES_OFF_ENV``: the public rospy API only, as
``~transport_tuning`` false). Running them at once puts every variant under the same load, so the ratios hold
on a busy machine where the absolute figures do not. JSON on stdout: each variant's figures, and for every
number the first variant has, the others' as a ratio to it.
"""
import json
import os
import subprocess
import sys
import tempfile

from tutorial_controller.ros1.tuning.switch import FEATURES, FEATURES_OFF_ENV


def parse(spec):
    name, _, rest = spec.partition('=')
    checkout, _, mode = rest.partition(':')
    if mode not in ('', 'plain'):
        raise SystemExit('compare: %r: the only mode is :plain' % spec)
    return name, checkout or None, mode == 'plain'


MEASURES = {'goal_switches': """
import json
from tutorial_controller.lab import servo_bench
from tutorial_controller.lab.processes import RosSession, Running, start_launch
master = RosSession('compare', use_sim_time=False)
try:
    with Running(start_launch('tutorial.launch', real_time_factor='1')):
        figures = servo_bench.measure_goal_switches()
finally:
    master.stop()
print(json.dumps({'goal_switches': figures}))
"""}


def start(bench, checkout, plain, out):
    env = dict(os.environ)
    if plain:
        env[FEATURES_OFF_ENV] = ','.join(sorted(FEATURES))
    if bench in MEASURES:
        command = ['python', '-c', MEASURES[bench]]
    else:
        command = ['rosrun', 'tutorial_controller', 'bench', bench]
    if checkout:
        command = [os.path.join(checkout, 'tools', 'env.sh')] + command
    return subprocess.Popen(command, env=env, stdout=out, stderr=subprocess.DEVNULL, start_new_session=True)


def ratios(first, other):
    """``other``'s numbers over ``first``'s, where both have a number at the same place."""
    if isinstance(first, dict) and isinstance(other, dict):
        found = {key: ratios(first[key], other[key]) for key in first if key in other}
        return {key: value for key, value in found.items() if value not in (None, {})}
    if isinstance(first, (int, float)) and isinstance(other, (int, float)) and not isinstance(first, bool) \
            and first:
        return round(other / first, 3)
    return None


def run(bench, variants):
    outputs, processes = {}, {}
    for name, checkout, plain in variants:
        outputs[name] = tempfile.TemporaryFile(mode='w+')
        processes[name] = start(bench, checkout, plain, outputs[name])
    figures = {}
    for name, process in processes.items():
        process.wait()
        outputs[name].seek(0)
        text = outputs[name].read()
        try:
            figures[name] = json.loads(text[text.index('{'):])[bench]
        except ValueError:
            figures[name] = {'error': 'no figures (exit status %s)' % process.returncode}
    first = variants[0][0]
    return {'bench': bench, 'figures': figures,
            'ratio_to_%s' % first: {name: ratios(figures[first], figures[name]) for name in figures if name != first}}


def main(argv=None):
    args = sys.argv[1:] if argv is None else argv
    if len(args) < 2:
        raise SystemExit(__doc__)
    print(json.dumps(run(args[0], [parse(spec) for spec in args[1:]]), indent=2))


if __name__ == '__main__':
    main()
