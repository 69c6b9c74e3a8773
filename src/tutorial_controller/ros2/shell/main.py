"""``tutorial_ros2``: the package's stand-in for ``ros2 topic|action|param`` where ros2cli is not installed
(it has no wheel on PyPI; where it is, ``ros2 ...`` works unchanged on the same names). The verbs, their
arguments and output follow ros2cli's::

    tutorial_ros2 topic pub --once /cmd_pos std_msgs/msg/Float64 "{data: 1.0}"
    tutorial_ros2 topic pub -r 0.2 /cmd_pos std_msgs/msg/Float64 "{data: 1.0}"
    tutorial_ros2 topic echo /control/error       tutorial_ros2 topic hz /sensor/encoder/servo
    tutorial_ros2 action send_goal --feedback /pid_control tutorial_controller_interfaces/action/Tutorial "{position: 1.0}"
    tutorial_ros2 action cancel /pid_control
    tutorial_ros2 param list /TutorialServer      tutorial_ros2 param get /TutorialServer kp
    tutorial_ros2 param set /TutorialServer kp 2.0   tutorial_ros2 param dump /TutorialServer > gains.yaml

``--ros-args ...`` after the verb's arguments go to the command's own node (e.g. ``-p use_sim_time:=true``:
``hz`` and ``pub -r`` then run on /clock). Exit status: 0 done, 1 a node, server or goal said no (or was not
found), 2 bad input (a type, field or value it cannot use; the usage), 130 interrupted.
"""
import argparse
import os
import signal
import sys
import threading

import rclpy
from rclpy.signals import SignalHandlerOptions

from tutorial_controller.ros2.node import Spinner
from tutorial_controller.ros2.shell import action, param, topic
from tutorial_controller.ros2.shell.fields import FieldError


USAGE_EXIT = 2


def parser():
    p = argparse.ArgumentParser(prog='tutorial_ros2', description='ros2 topic|action|param, for this package')
    commands = p.add_subparsers(dest='command', required=True)
    for module in (topic, action, param):
        module.add_commands(commands)
    return p


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args = argv[argv.index('--ros-args'):] if '--ros-args' in argv else []
    args = parser().parse_args(argv[:len(argv) - len(ros_args)])   # a usage error exits 2
    stop = threading.Event()
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
    rclpy.init(args=['tutorial_ros2'] + ros_args, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('tutorial_ros2_%d' % os.getpid())
    spinner = Spinner(node)
    try:
        status = args.run(node, args, stop)
    except FieldError as error:
        print('tutorial_ros2: %s' % error, file=sys.stderr)
        status = USAGE_EXIT
    except (LookupError, param.Unreachable) as error:
        print('tutorial_ros2: %s' % error, file=sys.stderr)
        status = 1
    finally:
        spinner.stop()
        node.destroy_node()
        rclpy.try_shutdown()
    return 130 if stop.is_set() and status else status


if __name__ == '__main__':
    sys.exit(main())
