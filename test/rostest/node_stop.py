#!/usr/bin/env python3
"""SIGTERM or SIGINT (``~signal``) stops every node of tutorial.launch within 2 s of wall time, mid-goal,
with the master frozen (SIGSTOP): rospy's shutdown then hangs unregistering from it, as it does from a
master across a cut link, and each node must still exit (ros1.node.bound_shutdown).

The stop is judged on the node processes themselves: each one is gone (or a zombie awaiting roslaunch)
within the bound of the signal sent to it."""
import os
import signal
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest

from rostest_support import node_pid
from servo_test_support import ServoProbe, wait_until

NODES = ('/servo_sim', '/TutorialServer', '/TutorialClient')
BOUND = 2.0          # wall s


def master_pid():
    code, _, pid = xmlrpc.client.ServerProxy(rosgraph.get_master_uri()).getPid(rospy.get_name())
    assert code == 1
    return pid


def gone(pid):
    try:
        with open('/proc/%d/stat' % pid) as stat:
            return stat.read().rsplit(')', 1)[1].split()[0] in ('Z', 'X')
    except FileNotFoundError:
        return True


class NodeStop(unittest.TestCase):
    def test_every_node_stops_within_the_bound(self):
        signum = getattr(signal, rospy.get_param('~signal'))
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        pids = {name: node_pid(name) for name in NODES}
        handle = probe.send(2.0)
        self.assertTrue(probe.wait_active(handle))
        master = master_pid()
        os.kill(master, signal.SIGSTOP)
        try:
            took = {}
            for name, pid in pids.items():
                sent = time.monotonic()
                os.kill(pid, signum)
                wait_until(lambda: gone(pid), 10.0, poll=0.01)
                took[name] = time.monotonic() - sent if gone(pid) else None
        finally:
            os.kill(master, signal.SIGCONT)
        print('%s, master frozen: %s' % (signal.Signals(signum).name, ', '.join(
            '%s %s' % (name, 'still running after 10 s' if t is None else '%.2f s' % t) for name, t in took.items())))
        for name, t in took.items():
            self.assertIsNotNone(t, '%s ignored %s' % (name, signal.Signals(signum).name))
            self.assertLessEqual(t, BOUND, name)


if __name__ == '__main__':
    rospy.init_node('node_stop_test')
    rostest.rosrun('tutorial_controller', 'node_stop', NodeStop)
