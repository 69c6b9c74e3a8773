"""The servers' sensor subscriptions accept best-effort writers (the sensor-data profile of most ROS 2
drivers): a goal runs on readings the probe publishes best effort, with no simulator (the servers on wall
time). A reliable reader would never match such a writer: the goal would end ABORTED for want of readings."""
import math
import time

from action_msgs.msg import GoalStatus
from geometry_msgs.msg import Vector3
from nav_msgs.msg import Odometry
from rclpy.action import ActionClient
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64
from tutorial_controller_interfaces.action import MotionControl, Tutorial

from tutorial_controller.air2.kinematics import JOINT_NAMES, STEER_COMMAND
from tutorial_controller.ros2.goal_client import cancel_async, result_async, send_goal, wait_for_answers

BEST_EFFORT = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
READING_PERIOD_S = 0.01
RUN_S = 1.0
PATIENCE_S = 60.0


def stamp_now(header):
    ns = time.time_ns()
    header.stamp.sec, header.stamp.nanosec = divmod(ns, 1000000000)


def run_until_stepped(probe, client, goal, stepped, patience=PATIENCE_S):
    """Sends ``goal`` until the server steps it (``stepped()``): a goal before the server's sensor readers
    have matched the probe's writers ends ABORTED for want of readings, the next one runs. The handle."""
    deadline = time.monotonic() + patience
    assert wait_for_answers(client, probe.node.executor), 'the server never answered the probe'   # its answers reach the probe
    while time.monotonic() < deadline:
        handle = send_goal(client, goal, probe.node.executor)
        assert handle is not None and handle.accepted
        ended = result_async(probe.node.executor, handle)
        probe.wait_for(lambda: ended.done() or stepped(), 10, 'the goal to step or end')
        if not ended.done():
            return handle
        time.sleep(0.2)
    raise AssertionError('no step on the best-effort readings in %g s' % patience)


def test_the_servo_server_runs_a_goal_on_a_best_effort_encoder(nodes, probe):
    probe.listen(Vector3, '/control/error')
    encoder = probe.node.create_publisher(JointState, '/sensor/encoder/servo', BEST_EFFORT)
    nodes('tutorial_controller.ros2.servo.server', [('sensor_timeout', 0.5)], args=['pid'])
    client = ActionClient(probe.node, Tutorial, 'pid_control')
    probe.wait_for(client.server_is_ready, 60, 'the PID server')

    def reading():
        msg = JointState(name=['servo_joint'], position=[0.25])
        stamp_now(msg.header)
        encoder.publish(msg)
    timer = probe.node.create_timer(READING_PERIOD_S, reading)
    try:
        def stepped():
            return [m for _, _, m in probe.messages('/control/error') if m.x == 1.0]
        handle = run_until_stepped(probe, client, Tutorial.Goal(position=1.0), stepped)
        start = len(stepped())
        probe.wait_for(lambda: len(stepped()) - start >= 0.5 * RUN_S * 100, RUN_S * 10, 'the steps')
        assert all(m.y == 0.25 for m in stepped())   # on the probe's readings
        assert handle.status == GoalStatus.STATUS_EXECUTING, handle.status
        cancel_async(probe.node.executor, handle)
    finally:
        probe.cancel(timer)


def test_the_air2_server_runs_a_goal_on_best_effort_odometry_imu_and_joint_states(nodes, probe):
    ns = '/air2'
    steering = ns + '/' + STEER_COMMAND % 'front'
    probe.listen(Float64, steering)
    odom = probe.node.create_publisher(Odometry, ns + '/odom', BEST_EFFORT)
    imu = probe.node.create_publisher(Imu, ns + '/imu', BEST_EFFORT)
    joints = probe.node.create_publisher(JointState, ns + '/joint_states', BEST_EFFORT)
    nodes('tutorial_controller.ros2.air2.server', [], ns)
    client = ActionClient(probe.node, MotionControl, ns + '/air2_control')
    probe.wait_for(client.server_is_ready, 60, "AIR-2's server")

    def readings():
        o = Odometry()
        stamp_now(o.header)
        odom.publish(o)
        i = Imu()
        stamp_now(i.header)
        i.orientation.w = 1.0
        imu.publish(i)
        j = JointState(name=list(JOINT_NAMES), position=[0.0] * len(JOINT_NAMES), velocity=[0.0] * len(JOINT_NAMES))
        stamp_now(j.header)
        joints.publish(j)
    timer = probe.node.create_timer(READING_PERIOD_S, readings)
    try:
        handle = run_until_stepped(probe, client, MotionControl.Goal(x_dot=0.05, y_dot=0.0, theta_dot=0.0),
                                   lambda: probe.messages(steering))
        start = len(probe.messages(steering))
        probe.wait_for(lambda: len(probe.messages(steering)) - start >= 10, RUN_S * 10, 'the steering commands')
        assert all(math.isfinite(m.data) for _, _, m in probe.messages(steering))
        assert handle.status == GoalStatus.STATUS_EXECUTING, handle.status
        cancel_async(probe.node.executor, handle)
    finally:
        probe.cancel(timer)
