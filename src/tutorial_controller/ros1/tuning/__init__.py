"""The rospy transport tuning: every use of rospy's and actionlib's private internals, behind one door.

Nothing outside this folder touches a private attribute of rospy or actionlib; ``internals.REQUIRED`` lists
every one used here, and a unit test checks them against the installed versions. A node reads
``~transport_tuning`` (``TUNING_PARAM``, default true) once into a ``Tuning``, which every function here
takes first. With it off, only public rospy/actionlib API is used and the package behaves the same
(every goal, fault and restart rule holds), at more CPU and latency; a feature whose internals are
missing at run time runs its plain path the same way, after one error line naming it (``switch.feature``).

What the tuning does, each in one module (what it buys is measured in docs/benchmarks.md):

- ``publishers``: synchronous publishers with TCP_NODELAY and a stall guard (plain: rospy's queued ones);
- ``clock``: one wake-up per control step on /clock (``SO_RCVLOWAT``), the simulator's own clock;
- ``readers``: batched reads of a fast topic, raw bytes;
- ``actions``: actionlib's results synchronous, its status list bounded and its status timer replaced by
  the control thread's (the timer dies when ROS time jumps back), a pre-jump cancel-all forgotten; an
  action client without feedback.
"""
from tutorial_controller.ros1.tuning.switch import TUNING_PARAM, Tuning, feature
from tutorial_controller.ros1.tuning.publishers import (CONTROLLER_STALL_GUARD, SIMULATOR_STALL_GUARD, StallGuard,
                                                        make_synchronous, publisher)


__all__ = ['CONTROLLER_STALL_GUARD', 'SIMULATOR_STALL_GUARD', 'StallGuard', 'TUNING_PARAM', 'Tuning',
           'feature', 'make_synchronous', 'publisher']
