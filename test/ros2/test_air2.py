"""AIR-2's simulator and odometry on rclpy (``ros2.air2.sim_node``, ``ros2.air2.odometry_node``) on real Fast DDS,
judged on their own stamps: the readings on their grids, the latched tank marker, open-loop driving that
the odometry sees as the ground truth does, and the wheel command timeout stopping the robot."""
import time

import numpy as np
import pytest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64
from visualization_msgs.msg import Marker

from conftest import ns
from tutorial_controller.air2.kinematics import JOINT_NAMES, STEER_COMMAND, WHEEL_COMMAND, WHEELS, CrossKinematics
from tutorial_controller.air2.odometry import PARAMS as ODOMETRY_PARAMS
from tutorial_controller.air2.simulation import NODE_PARAMS
from tutorial_controller.params import validate
from tutorial_controller.ros2 import qos

NS = '/air2'
XI = (0.08, 0.0, 0.0)     # m/s up the wall
STEER_S, DRIVE_S, SPIN_UP_S = 1.0, 3.0, 1.0


def test_sim_and_odometry(nodes, probe):
    defaults = validate(NODE_PARAMS, {})
    geometry = validate(ODOMETRY_PARAMS, {})
    kin = CrossKinematics(geometry['half_span'], geometry['wheel_radius'])
    joints = probe.listen(JointState, NS + '/joint_states')
    imu = probe.listen(Imu, NS + '/imu')
    odom = probe.listen(Odometry, NS + '/odom')
    truth = probe.listen(Odometry, NS + '/ground_truth/odom')
    wheels = [probe.publisher(Float64, NS + '/' + WHEEL_COMMAND % w) for w in WHEELS]
    steers = [probe.publisher(Float64, NS + '/' + STEER_COMMAND % w) for w in WHEELS]
    nodes('tutorial_controller.ros2.air2.sim_node', [('use_sim_time', 'true'), ('real_time_factor', 2.0)], NS)
    nodes('tutorial_controller.ros2.air2.odometry_node', [], NS)
    probe.wait_for(lambda: len(odom) > 5 and joints and all(p.get_subscription_count() for p in wheels + steers), 60,
                   'odometry and the command subscriptions')
    # the tank marker is latched: a subscriber that comes later still gets it
    marker = probe.listen(Marker, NS + '/tank_marker', qos.latched())
    probe.wait_for(lambda: marker, 10, 'the latched tank marker')
    assert marker[0][2].scale.x == pytest.approx(15.0)

    # the probe's sim time: its latest reading's stamp (a 50 Hz topic; /clock's backlog would lag behind)
    now = lambda: ns(joints[-1][2].header.stamp) * 1e-9     # noqa: E731

    def hold(steering, speeds, seconds):
        start = now()
        while now() < start + seconds:
            for pub, value in zip(steers, steering):
                pub.publish(Float64(data=float(value)))
            for pub, value in zip(wheels, speeds):
                pub.publish(Float64(data=float(value)))
            sent = time.time_ns()     # the system clock, as DDS's source timestamps
            time.sleep(0.02)
        return start, sent

    steering, speeds = kin.inverse(*XI)
    hold(steering, [0.0] * 4, STEER_S)
    start, sent = hold(steering, speeds, DRIVE_S)
    timeout = defaults['command_timeout']
    # the sim time of the last command: the stamp of the first reading the simulator sent after it
    probe.wait_for(lambda: joints[-1][0] > sent, 30, 'a reading after the last command')
    last = next(ns(m.header.stamp) * 1e-9 for source, _, m in probe.messages(NS + '/joint_states') if source > sent)
    probe.wait_for(lambda: now() > last + timeout + 1.0, 30, 'the command timeout to pass')

    readings = [m for _, _, m in probe.messages(NS + '/joint_states')]
    stamps = [ns(m.header.stamp) for m in readings]
    assert all(list(m.name) == list(JOINT_NAMES) for m in readings)
    assert all(b - a == 20000000 for a, b in zip(stamps, stamps[1:])), 'joint_states off its 50 Hz grid'
    imu_stamps = [ns(m.header.stamp) for _, _, m in probe.messages(NS + '/imu')]
    assert all(b - a == 10000000 for a, b in zip(imu_stamps, imu_stamps[1:])), 'imu off its 100 Hz grid'
    # one odometry per reading, with its stamp, from its first on (it started after the simulator; the
    # latest readings' may still be on their way)
    odom_by_stamp = {ns(m.header.stamp): m for _, _, m in probe.messages(NS + '/odom')}
    assert {s for s in stamps[:-10] if s >= min(odom_by_stamp)} <= set(odom_by_stamp)

    # driving: the odometry's twist agrees with the ground truth's, paired by stamp (ROS 1's tolerances)
    truth_by_stamp = {ns(m.header.stamp): m for _, _, m in probe.messages(NS + '/ground_truth/odom')}
    window = [s for s in stamps if start + SPIN_UP_S <= s * 1e-9 <= last and s in truth_by_stamp]
    assert len(window) >= 0.9 * 50 * (last - start - SPIN_UP_S)
    twist = lambda m: (m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.angular.z)   # noqa: E731
    measured = np.array([twist(odom_by_stamp[s]) for s in window]).mean(axis=0)
    true = np.array([twist(truth_by_stamp[s]) for s in window]).mean(axis=0)
    print('odometry %s, ground truth %s (m/s, m/s, rad/s)' % (measured, true))
    assert abs(measured[0] - true[0]) <= 0.02 * XI[0] + 0.001
    assert abs(measured[1] - true[1]) <= 0.02 * XI[0] + 0.001
    assert abs(measured[2] - true[2]) <= 0.005
    assert true[0] >= 0.8 * XI[0], 'the robot hardly moved'
    moved = odom_by_stamp[window[-1]].pose.pose.position.x - odom_by_stamp[window[0]].pose.pose.position.x
    assert moved >= 0.8 * XI[0] * (window[-1] - window[0]) * 1e-9

    # the wheel command timeout: driving on until it passed since the last command, then held (the command
    # reaches the simulator a little after the reading that dates it: up to 0.3 s of sim time allowed)
    wheel_speed = lambda m: max(abs(v) for v in m.velocity[4:])     # noqa: E731
    before = [m for m in readings if last < ns(m.header.stamp) * 1e-9 <= last + timeout - 0.05]
    after = [m for m in readings if ns(m.header.stamp) * 1e-9 >= last + timeout + 0.3]
    assert before and min(wheel_speed(m) for m in before) > 0.5 * min(abs(s) for s in speeds)
    assert after and max(wheel_speed(m) for m in after) < 0.01
