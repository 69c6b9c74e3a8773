"""The PyBullet world of AIR-2: a fixed spherical tank, the robot, and magnetic adhesion (pure; no rospy).

World frame ``world``: origin at the tank's centre, z up against gravity. The robot starts at latitude
``start_latitude`` (0 = the equator, where the wall is vertical and gravity pulls straight along the
surface) and longitude 0, its body x pointing ``start_heading`` from "up the tank" (north) about the
outward normal.

Every ``step``: the magnetic pull of each wheel (``adhesion.MagneticAdhesion``, toward the tank's centre,
applied at the wheel's centre so it makes no torque about the axle) and one physics step.

Actuators, as on the robot: a servo per steering joint (position control, capped speed and torque) and a
brushless motor per wheel (velocity control, capped torque). A wheel commanded to speed 0 is held
(``wheel_hold``): by default by a brake, velocity control at 0 with the motor's full torque, with enough
solver iterations (150) that it does not creep (with fewer, a velocity hold creeps; docs/air2_sim.md).
The alternative, ``position``, holds the angle the wheel had when the command came by PyBullet position
control; it creeps least with the front wheel pointing straight up or across the slope, but at other
headings the four stiff holds and the contacts' friction build internal forces until a contact slips and
the robot slides and turns (docs/air2_sim.md; the figures: docs/benchmarks.md).
"""
import math

import numpy as np
import pybullet

from tutorial_controller import params as P
from tutorial_controller.resources import package_file

from .adhesion import MagneticAdhesion
from .kinematics import GEOMETRY_PARAMS, JOINT_NAMES, STEER_JOINTS, WHEEL_JOINTS


WHEEL_HOLDS = ('brake', 'position')

# The physical values the URDF does not hold (the URDF holds masses, geometry, joint limits, torques and
# speeds). Their reasons are in config/air2.yaml; these defaults are the same values (a unit test checks).
PHYSICAL_PARAMS = [
    P.Param('tank_radius', 7.5, float, P.positive, 'radius of the spherical tank, m'),
    P.Param('ground_clearance', 1.5, float, P.positive, 'ground plane below the tank\'s bottom, m'),
    P.Param('gravity', 9.81, float, P.non_negative, 'm/s^2'),
    P.Param('friction', 0.5, float, P.positive, 'wheel-steel friction coefficient mu'),
    P.Param('adhesion', True, bool, None, 'magnetic adhesion on (false: only to show it matters)'),
    P.Param('adhesion_peak_force', 150.0, float, P.non_negative, 'F0: pull of one wheel in contact, N'),
    P.Param('adhesion_characteristic_gap', 0.005, float, P.positive, 'g0: air gap of half the pull, m'),
    P.Param('adhesion_max_gap', 0.03, float, P.positive, 'no pull beyond this air gap, m'),
    P.Param('wheel_hold', 'brake', str, P.one_of(*WHEEL_HOLDS),
            'how a wheel at speed 0 is held: brake (velocity 0 at full torque) or position (its angle)'),
    P.Param('hold_position_gain', 0.1, float, P.positive, 'PyBullet position gain of a wheel held by position'),
    P.Param('solver_iterations', 150, int, P.positive, 'PyBullet constraint solver iterations per step (at '
            'most: it stops once converged)'),
    P.Param('start_latitude', 0.0, float, P.within(-80, 80),
            'start latitude, degrees (0: the equator, a vertical wall)'),
    P.Param('start_heading', 0.0, float, None, 'start heading, degrees from up-the-tank about the normal'),
] + GEOMETRY_PARAMS
# How far the URDF may differ from wheel_radius and half_span, m.
GEOMETRY_TOLERANCE = 1e-6


def default_urdf_path():
    """The package's urdf/air2.urdf."""
    return package_file('urdf', 'air2.urdf')


def tangent_frame(latitude, heading):
    """Rotation matrix (columns: body x, y, z in the world) at this latitude (rad), longitude 0."""
    normal = np.array([math.cos(latitude), 0.0, math.sin(latitude)])
    north = np.array([-math.sin(latitude), 0.0, math.cos(latitude)])
    east_left = np.cross(normal, north)           # y when heading north
    x_axis = math.cos(heading) * north + math.sin(heading) * east_left
    y_axis = np.cross(normal, x_axis)
    return np.column_stack((x_axis, y_axis, normal))


def matrix_to_quaternion(matrix):
    """Rotation matrix -> quaternion (x, y, z, w)."""
    m = np.asarray(matrix, dtype=float)
    trace = np.trace(m)
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        return ((m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s)
    i = int(np.argmax(np.diag(m)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
    q = [0.0, 0.0, 0.0, 0.0]
    q[i] = 0.25 * s
    q[j] = (m[j, i] + m[i, j]) / s
    q[k] = (m[k, i] + m[i, k]) / s
    q[3] = (m[k, j] - m[j, k]) / s
    return tuple(q)


class Air2Plant(object):
    """The tank, the robot and its actuators in one PyBullet client.

    ``params``: the values of PHYSICAL_PARAMS (``tutorial_controller.params.validate(PHYSICAL_PARAMS, raw)``);
    ``time_step``: s per physics step. Joint limits, torques and speeds come from the URDF:
    ``steer_limits`` (low, high), ``steer_torque``, ``steer_max_speed``, ``wheel_torque``,
    ``wheel_max_speed`` are attributes read from it. Raises ValueError when the URDF lacks a joint or
    its geometry differs from ``wheel_radius``/``half_span``.
    """

    def __init__(self, urdf_path, params, time_step, gui=False):
        self.p = dict(params)
        self.time_step = float(time_step)
        self.adhesion = (MagneticAdhesion(params['adhesion_peak_force'], params['adhesion_characteristic_gap'],
                                          params['adhesion_max_gap']) if params['adhesion'] else None)
        self.client = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        c = self.client
        pybullet.setGravity(0, 0, -params['gravity'], physicsClientId=c)
        pybullet.setPhysicsEngineParameter(fixedTimeStep=self.time_step,
                                           numSolverIterations=int(params['solver_iterations']),
                                           physicsClientId=c)
        radius = params['tank_radius']
        self.tank = pybullet.createMultiBody(
            baseMass=0,
            baseCollisionShapeIndex=pybullet.createCollisionShape(pybullet.GEOM_SPHERE, radius=radius,
                                                                  physicsClientId=c),
            baseVisualShapeIndex=pybullet.createVisualShape(pybullet.GEOM_SPHERE, radius=radius,
                                                            rgbaColor=(0.85, 0.85, 0.8, 1), physicsClientId=c),
            basePosition=(0, 0, 0), physicsClientId=c)
        # Bullet multiplies the two bodies' friction coefficients: the tank's 1 leaves the wheel's mu.
        pybullet.changeDynamics(self.tank, -1, lateralFriction=1.0, spinningFriction=0.0, rollingFriction=0.0,
                                physicsClientId=c)
        ground_z = -radius - params['ground_clearance']
        self.ground = pybullet.createMultiBody(
            baseMass=0,
            baseCollisionShapeIndex=pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=c),
            basePosition=(0, 0, ground_z), physicsClientId=c)
        self.robot = pybullet.loadURDF(urdf_path, useFixedBase=False, physicsClientId=c)
        index = {pybullet.getJointInfo(self.robot, j, physicsClientId=c)[1].decode(): j
                 for j in range(pybullet.getNumJoints(self.robot, physicsClientId=c))}
        missing = [n for n in JOINT_NAMES if n not in index]
        if missing:
            raise ValueError('%s lacks the joints %s' % (urdf_path, ', '.join(missing)))
        self.steer_ids = [index[n] for n in STEER_JOINTS]
        self.wheel_ids = [index[n] for n in WHEEL_JOINTS]
        self.joint_ids = self.steer_ids + self.wheel_ids
        self._read_urdf_limits_and_check_geometry(urdf_path)
        for j in self.wheel_ids:   # a wheel link shares its index with its joint
            # No spinning friction: in PyBullet any nonzero value locked the steering servos (5 N m) of
            # wheels pressed on by 150 N, so scrub torque is left out of the model.
            pybullet.changeDynamics(self.robot, j, lateralFriction=params['friction'], spinningFriction=0.0,
                                    rollingFriction=0.0, physicsClientId=c)
        self.step_count = 0
        self.reset()
        if gui:   # look at the robot from outside the tank, not at the tank's centre
            pybullet.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0, physicsClientId=c)
            pybullet.resetDebugVisualizerCamera(cameraDistance=1.5, cameraYaw=90, cameraPitch=-15,
                                                cameraTargetPosition=self.base_state()[0].tolist(),
                                                physicsClientId=c)

    # --- set-up -----------------------------------------------------------------------------------
    def _read_urdf_limits_and_check_geometry(self, urdf_path):
        c = self.client
        steer = [pybullet.getJointInfo(self.robot, j, physicsClientId=c) for j in self.steer_ids]
        wheel = [pybullet.getJointInfo(self.robot, j, physicsClientId=c) for j in self.wheel_ids]
        self.steer_limits = (max(i[8] for i in steer), min(i[9] for i in steer))
        self.steer_torque = min(i[10] for i in steer)
        self.steer_max_speed = min(i[11] for i in steer)
        self.wheel_torque = min(i[10] for i in wheel)
        self.wheel_max_speed = min(i[11] for i in wheel)
        spans = [float(np.linalg.norm(i[14][:2])) for i in steer]   # parentFramePos of each steering axis
        radii = []
        for j in self.wheel_ids:
            shapes = pybullet.getCollisionShapeData(self.robot, j, physicsClientId=c)
            radii += [s[3][0] for s in shapes if s[2] == pybullet.GEOM_SPHERE]
        problems = []
        if len(radii) != 4 or any(abs(r - self.p['wheel_radius']) > GEOMETRY_TOLERANCE for r in radii):
            problems.append('wheel collision spheres %s, wheel_radius %g' % (radii, self.p['wheel_radius']))
        if any(abs(a - self.p['half_span']) > GEOMETRY_TOLERANCE for a in spans):
            problems.append('steering axes at %s m, half_span %g' % (spans, self.p['half_span']))
        if problems:
            raise ValueError('%s disagrees with the parameters: %s' % (urdf_path, '; '.join(problems)))

    def reset(self):
        """Robot back at its start, wheels straight, every wheel held, adhesion as configured."""
        c, p = self.client, self.p
        frame = tangent_frame(math.radians(p['start_latitude']), math.radians(p['start_heading']))
        # base_link is at axle height: one wheel radius (plus 1 mm, no initial penetration) off the surface.
        position = frame[:, 2] * (p['tank_radius'] + p['wheel_radius'] + 0.001)
        pybullet.resetBasePositionAndOrientation(self.robot, position.tolist(), matrix_to_quaternion(frame),
                                                 physicsClientId=c)
        pybullet.resetBaseVelocity(self.robot, (0, 0, 0), (0, 0, 0), physicsClientId=c)
        for j in self.joint_ids:
            pybullet.resetJointState(self.robot, j, 0.0, 0.0, physicsClientId=c)
        self.steer_targets = [0.0] * 4
        self.wheel_speeds = [0.0] * 4
        for i in range(4):
            self.command_steering(i, 0.0)
            self.command_wheel_speed(i, 0.0, force=True)
        self.step_count = 0

    # --- actuators --------------------------------------------------------------------------------
    def command_steering(self, wheel, angle):
        """Servo ``wheel`` (0..3 in WHEELS order) to ``angle`` rad, clipped to the joint's limits."""
        low, high = self.steer_limits
        angle = min(max(float(angle), low), high)
        self.steer_targets[wheel] = angle
        pybullet.setJointMotorControl2(self.robot, self.steer_ids[wheel], pybullet.POSITION_CONTROL,
                                       targetPosition=angle, force=self.steer_torque,
                                       maxVelocity=self.steer_max_speed, physicsClientId=self.client)
        return angle

    def command_wheel_speed(self, wheel, speed, force=False):
        """Drive wheel ``wheel`` at ``speed`` rad/s (clipped); 0 holds it (``wheel_hold``)."""
        cap = self.wheel_max_speed
        speed = min(max(float(speed), -cap), cap)
        if speed == self.wheel_speeds[wheel] and not force:
            return speed          # unchanged (and a position hold keeps the angle it latched)
        self.wheel_speeds[wheel] = speed
        joint = self.wheel_ids[wheel]
        if speed == 0.0 and self.p['wheel_hold'] == 'position':
            angle = pybullet.getJointState(self.robot, joint, physicsClientId=self.client)[0]
            pybullet.setJointMotorControl2(self.robot, joint, pybullet.POSITION_CONTROL, targetPosition=angle,
                                           targetVelocity=0.0, force=self.wheel_torque,
                                           positionGain=self.p['hold_position_gain'], velocityGain=1.0,
                                           physicsClientId=self.client)
        else:   # driving, or the brake: velocity 0 at full torque
            pybullet.setJointMotorControl2(self.robot, joint, pybullet.VELOCITY_CONTROL, targetVelocity=speed,
                                           force=self.wheel_torque, physicsClientId=self.client)
        return speed

    # --- stepping ---------------------------------------------------------------------------------
    def wheel_centres(self):
        states = pybullet.getLinkStates(self.robot, self.wheel_ids, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def wheel_gaps(self):
        """Air gap (m) between each wheel's rim and the tank surface; negative when pressed in."""
        return np.linalg.norm(self.wheel_centres(), axis=1) - self.p['tank_radius'] - self.p['wheel_radius']

    def step(self):
        """Adhesion on every wheel, then one physics step (an external force lasts one step)."""
        if self.adhesion is not None:
            c = self.client
            surface = self.p['tank_radius'] + self.p['wheel_radius']
            # Plain floats, not numpy: four 3-vectors per step, where numpy's call overhead dominates.
            for link, state in zip(self.wheel_ids, pybullet.getLinkStates(self.robot, self.wheel_ids,
                                                                             physicsClientId=c)):
                x, y, z = state[0]
                distance = math.sqrt(x * x + y * y + z * z)
                pull = self.adhesion.force(distance - surface)
                if pull > 0.0:
                    k = -pull / distance
                    pybullet.applyExternalForce(self.robot, link, (k * x, k * y, k * z), (x, y, z),
                                                pybullet.WORLD_FRAME, physicsClientId=c)
        pybullet.stepSimulation(physicsClientId=self.client)
        self.step_count += 1

    # --- sensing ----------------------------------------------------------------------------------
    def joint_states(self):
        """(positions, velocities) of JOINT_NAMES."""
        states = pybullet.getJointStates(self.robot, self.joint_ids, physicsClientId=self.client)
        return [s[0] for s in states], [s[1] for s in states]

    def base_state(self):
        """(position, quaternion xyzw, linear velocity, angular velocity): base_link in the world."""
        position, orientation = pybullet.getBasePositionAndOrientation(self.robot, physicsClientId=self.client)
        linear, angular = pybullet.getBaseVelocity(self.robot, physicsClientId=self.client)
        return np.array(position), np.array(orientation), np.array(linear), np.array(angular)

    @staticmethod
    def rotation(quaternion):
        return np.array(pybullet.getMatrixFromQuaternion(list(quaternion))).reshape(3, 3)

    def close(self):
        if pybullet.isConnected(self.client):
            pybullet.disconnect(self.client)


def body_twist(rotation, linear, angular):
    """World velocities of a body -> the same in the body's frame (rotation: body-to-world matrix)."""
    rotation = np.asarray(rotation)
    return rotation.T @ np.asarray(linear), rotation.T @ np.asarray(angular)


def imu_reading(rotation, linear, previous_linear, period, angular, gravity):
    """What an ideal strapdown IMU on the body reads: (angular velocity, specific force), body frame.

    The acceleration is the change of the body's world velocity over the sampling ``period`` (an IMU's
    anti-alias filter averages it likewise); the accelerometer feels it minus gravity (so at rest it
    reads +g away from the ground).
    """
    acceleration = (np.asarray(linear) - np.asarray(previous_linear)) / period
    specific_force = acceleration - np.array([0.0, 0.0, -gravity])
    rotation = np.asarray(rotation)
    return rotation.T @ np.asarray(angular), rotation.T @ specific_force
