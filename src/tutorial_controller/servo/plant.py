"""The simulated servo: PyBullet physics for one revolute joint, with no rospy (unit-tested without a master).

The servo stands in for the chapter's V-REP servo scene. Two ways to drive it, as a V-REP joint offers:

``command_mode='position'``
    The command is the target angle (rad), like a V-REP joint with its position loop on, or a hobby servo's
    pulse width. PyBullet's POSITION_CONTROL motor with the joint's torque limit and speed limit, its gains
    set so that the loop is a first-order servo: speed = ``position_bandwidth`` x error, clipped to the
    speed limit (90 % rise for a 1 rad step about 0.3 s with the default 8 /s), the torque limit bounding
    the acceleration.
``command_mode='velocity'``
    The command is the target joint speed (rad/s), clipped to the speed limit: PyBullet's VELOCITY_CONTROL
    motor with the torque limit (the horn reaches 6 rad/s from rest in about 15 ms).

``command_bias`` (default 0) is added to every command before it is clipped: a constant disturbance, like
a drive's offset or a load that turns the horn back (in velocity mode the servo turns at ``command_bias``
on a 0 command). A proportional law leaves a steady error of bias / kp against it; only an integral term
removes it. Tests use it to need the integral.

Torque, speed and travel limits come from the URDF's ``<limit>`` on the joint, so the URDF is the one place
that states them. PyBullet's own defaults that would fight the command are switched off: link and joint
damping are zeroed, the URDF inertia is used (PyBullet otherwise recomputes it from the collision box), and
the joint's default motor is replaced by the commanded one at once.

Each plant has its own physics client (``physicsClientId`` on every call, never the global default), so
several can run side by side, in tests or in one process.

    plant = ServoPlant(urdf_path, command_mode='velocity', time_step=1e-3)
    plant.set_command(1.0)        # True: accepted; False: not finite, the last safe command stays
    plant.step()                  # one fixed time step
    plant.position, plant.velocity, plant.applied_torque
    plant.reset(0.0)              # back to an angle at rest, holding it
    plant.close()
"""
import math
import os

from tutorial_controller.resources import package_file


COMMAND_MODES = ('position', 'velocity')
DEFAULT_JOINT = 'servo_joint'


def default_urdf_path():
    """The package's urdf/servo.urdf."""
    return package_file('urdf', 'servo.urdf')


class ServoPlant(object):
    """One servo in its own PyBullet world, stepped at a fixed time step.

    ``position_bandwidth`` (1/s) is the position loop's gain in position mode: the speed it asks per radian
    of error. PyBullet's motor takes it as ``positionGain = bandwidth * time_step`` (its position term is
    gain * error / time_step) with ``velocityGain = 1``, which makes the loop independent of the time step.
    """

    def __init__(self, urdf_path=None, command_mode='velocity', time_step=1e-3, joint_name=DEFAULT_JOINT,
                 initial_position=0.0, position_bandwidth=8.0, gui=False, command_bias=0.0):
        import pybullet
        if command_mode not in COMMAND_MODES:
            raise ValueError('command_mode must be one of %s, got %r' % (', '.join(COMMAND_MODES), command_mode))
        if not (time_step > 0 and math.isfinite(time_step)):
            raise ValueError('time_step must be finite and > 0, got %r' % (time_step,))
        if not (position_bandwidth > 0 and math.isfinite(position_bandwidth)):
            raise ValueError('position_bandwidth must be finite and > 0, got %r' % (position_bandwidth,))
        self._pb = pybullet
        self.command_mode = command_mode
        self.time_step = float(time_step)
        self.position_bandwidth = float(position_bandwidth)
        if not math.isfinite(command_bias):
            raise ValueError('command_bias must be finite, got %r' % (command_bias,))
        self.command_bias = float(command_bias)
        self.urdf_path = urdf_path or default_urdf_path()
        if not os.path.isfile(self.urdf_path):
            raise ValueError('no URDF at %s' % self.urdf_path)
        self._cid = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        if self._cid < 0:
            raise RuntimeError('PyBullet could not connect (%s)' % ('GUI' if gui else 'DIRECT'))
        try:
            self._load(joint_name)
            self.reset(initial_position)
            if gui:
                pybullet.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0, physicsClientId=self._cid)
                pybullet.resetDebugVisualizerCamera(cameraDistance=0.12, cameraYaw=35.0, cameraPitch=-35.0,
                                                    cameraTargetPosition=[0.0, 0.0, 0.03], physicsClientId=self._cid)
        except Exception:
            self.close()
            raise

    # --- set-up -------------------------------------------------------------------------------------
    def _load(self, joint_name):
        pb, cid = self._pb, self._cid
        pb.setTimeStep(self.time_step, physicsClientId=cid)
        pb.setGravity(0, 0, -9.81, physicsClientId=cid)
        self._body = pb.loadURDF(self.urdf_path, useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE,
                                 physicsClientId=cid)
        names = {}
        for j in range(pb.getNumJoints(self._body, physicsClientId=cid)):
            info = pb.getJointInfo(self._body, j, physicsClientId=cid)
            names[info[1].decode()] = (j, info)
        if joint_name not in names:
            raise ValueError('joint %r is not in %s (it has: %s)'
                             % (joint_name, self.urdf_path, ', '.join(sorted(names)) or 'none'))
        self._joint, info = names[joint_name]
        if info[2] != pb.JOINT_REVOLUTE:
            raise ValueError('joint %r in %s is not revolute' % (joint_name, self.urdf_path))
        self.joint_name = joint_name
        self.lower_limit, self.upper_limit = float(info[8]), float(info[9])
        self.max_torque, self.max_velocity = float(info[10]), float(info[11])
        if not (self.max_torque > 0 and self.max_velocity > 0):
            raise ValueError('joint %r in %s needs <limit effort> and <limit velocity> > 0'
                             % (joint_name, self.urdf_path))
        self.limited = self.lower_limit < self.upper_limit
        # PyBullet's defaults: 0.04 linear/angular damping on every link and the URDF's joint damping.
        pb.changeDynamics(self._body, self._joint, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                          physicsClientId=cid)
        self.inertia = float(pb.getDynamicsInfo(self._body, self._joint, physicsClientId=cid)[2][2])

    # --- commands -----------------------------------------------------------------------------------
    def set_command(self, value):
        """Sets the command (rad in position mode, rad/s in velocity mode); returns whether it was taken.

        A non-finite or non-numeric value is refused: the last accepted command stays in force. A target
        angle beyond the travel is clipped to it, a target speed to the speed limit (``command`` shows what
        is applied).
        """
        try:
            value = float(value)
        except (TypeError, ValueError):
            return False
        if not math.isfinite(value):
            return False
        value += self.command_bias
        if self.command_mode == 'position':
            if self.limited:
                value = min(max(value, self.lower_limit), self.upper_limit)
        else:
            value = min(max(value, -self.max_velocity), self.max_velocity)
        self._apply(value)
        return True

    def _apply(self, value):
        pb = self._pb
        if self.command_mode == 'position':
            pb.setJointMotorControl2(self._body, self._joint, pb.POSITION_CONTROL, targetPosition=value,
                                     targetVelocity=0.0, force=self.max_torque, maxVelocity=self.max_velocity,
                                     positionGain=self.position_bandwidth * self.time_step, velocityGain=1.0,
                                     physicsClientId=self._cid)
        else:
            pb.setJointMotorControl2(self._body, self._joint, pb.VELOCITY_CONTROL, targetVelocity=value,
                                     force=self.max_torque, physicsClientId=self._cid)
        self.command = value

    def hold(self):
        """The safe command: stop (velocity 0) or hold the present angle (position mode)."""
        self._apply(self.position if self.command_mode == 'position' else 0.0)

    # --- stepping and reading -----------------------------------------------------------------------
    def step(self, n=1):
        """Advances the physics by ``n`` fixed time steps."""
        for _ in range(n):
            self._pb.stepSimulation(physicsClientId=self._cid)
        self._state = None

    def _read(self):
        if self._state is None:
            self._state = self._pb.getJointState(self._body, self._joint, physicsClientId=self._cid)
        return self._state

    @property
    def position(self):
        """Joint angle, rad."""
        return self._read()[0]

    @property
    def velocity(self):
        """Joint speed, rad/s."""
        return self._read()[1]

    @property
    def applied_torque(self):
        """Torque the motor applied in the last step, N m."""
        return self._read()[3]

    def reset(self, position=0.0):
        """Puts the joint at ``position`` (rad) at rest, and the command to hold it (or speed 0)."""
        position = float(position)
        if not math.isfinite(position):
            raise ValueError('initial position must be finite, got %r' % (position,))
        if self.limited and not (self.lower_limit <= position <= self.upper_limit):
            raise ValueError('initial position %r is outside the joint travel [%g, %g]'
                             % (position, self.lower_limit, self.upper_limit))
        self._pb.resetJointState(self._body, self._joint, targetValue=position, targetVelocity=0.0,
                                 physicsClientId=self._cid)
        self._state = None
        self.hold()

    def close(self):
        """Disconnects its physics client (idempotent)."""
        cid, self._cid = getattr(self, '_cid', -1), -1
        if cid >= 0:
            try:
                self._pb.disconnect(physicsClientId=cid)
            except Exception:  # already gone (e.g. the GUI window was closed)
                pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()
