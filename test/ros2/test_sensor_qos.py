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
from tutorial_controller.ros2.goal_client import send_goal

BEST_EFFORT = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
READING_PERIOD_S = 0.01
RUN_S = 1.0


def stamp_now(header):
    ns = time.time_ns()
    header.stamp.sec, header.stamp.nanosec = divmod(ns, 1000000000)


def publish_while(probe, publish, seconds):
    timer = probe.node.create_timer(READING_PERIOD_S, publish)
    deadline = time.monotonic() + seconds
    probe.wait_for(lambda: time.monotonic() >= deadline, seconds + 5, 'the readings')
    timer.cancel()


def test_the_servo_server_runs_a_goal_on_a_best_effort_encoder(nodes, probe):
    errors = probe.listen(Vector3, '/control/error')
    encoder = probe.node.create_publisher(JointState, '/sensor/encoder/servo', BEST_EFFORT)
    nodes('tutorial_controller.ros2.servo.server', [('sensor_timeout', 0.5)], args=['pid'])
    client = ActionClient(probe.node, Tutorial, 'pid_control')
    probe.wait_for(client.server_is_ready, 60, 'the PID server')

    def reading():
        msg = JointState(name=['servo_joint'], position=[0.25])
        stamp_now(msg.header)
        encoder.publish(msg)
    publish_while(probe, reading, 1.0)   # the reader matched before the goal
    handle = send_goal(client, Tutorial.Goal(position=1.0))
    assert handle is not None and handle.accepted
    publish_while(probe, reading, RUN_S)
    heard = [m for _, _, m in probe.messages('/control/error') if m.x == 1.0]
    assert len(heard) >= 0.5 * RUN_S * 100, len(heard)   # a 100 Hz server, stepping on the probe's readings
    assert all(m.y == 0.25 for m in heard)
    assert handle.status == GoalStatus.STATUS_EXECUTING, handle.status
    handle.cancel_goal_async()


def test_the_air2_server_runs_a_goal_on_best_effort_odometry_imu_and_joint_states(nodes, probe):
    ns = '/air2'
    probe.listen(Float64, ns + '/' + STEER_COMMAND % 'front')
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
    publish_while(probe, readings, 1.0)
    handle = send_goal(client, MotionControl.Goal(x_dot=0.05, y_dot=0.0, theta_dot=0.0))
    assert handle is not None and handle.accepted
    publish_while(probe, readings, RUN_S)
    assert probe.messages(ns + '/' + STEER_COMMAND % 'front'), 'no steering command'
    assert all(math.isfinite(m.data) for _, _, m in probe.messages(ns + '/' + STEER_COMMAND % 'front'))
    assert handle.status == GoalStatus.STATUS_EXECUTING, handle.status
    handle.cancel_goal_async()
